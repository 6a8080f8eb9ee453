// The local engine, status and the study's reference lookup, run with a fake iblab (a bash script
// that writes what render --sample-range and merge write) so that failures can be staged.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "farm/completion.h"
#include "farm/farm_command.h"
#include "farm/local_engine.h"
#include "farm/plan.h"
#include "farm/references.h"
#include "farm/status.h"
#include "tests/temp_files.h"

namespace fs = std::filesystem;

namespace iblab {
namespace {

using testing::temp_dir;

// render: writes OUT, OUT.json (complete, its range, seed and spp) and OUT.state, unless the card
// says fails-once (the first attempt exits 4) or always-fails (exit 3); merge: the merged files.
// Every call is appended to calls.txt beside the script.
const char* fake_iblab = R"sh(#!/bin/bash
calls="$(dirname "$0")/calls.txt"
cmd=$1; shift
if [ "$cmd" = render ]; then
  card=$1; shift
  while [ $# -gt 0 ]; do
    case $1 in --spp) spp=$2; shift 2;; --seed) seed=$2; shift 2;; --sample-range) range=$2; shift 2;;
               -o) out=$2; shift 2;; *) shift;; esac
  done
  mkdir -p "$(dirname "$out")"
  if grep -q always-fails "$card"; then echo "fake: this shard always fails" >&2; exit 3; fi
  if grep -q fails-once "$card" && [ ! -e "$out.failed-once" ]; then
    touch "$out.failed-once"; echo "fake: the first attempt fails" >&2; exit 4
  fi
  a=${range%:*}; b=${range#*:}
  echo "{\"complete\": true, \"sample_range\": [$a, $b], \"identity\": {\"seed\": $seed, \"spp\": $spp}}" > "$out.json"
  echo state > "$out.state"; echo exr > "$out"
  echo "render $out" >> "$calls"
  exit 0
fi
if [ "$cmd" = merge ]; then
  parts=()
  while [ $# -gt 0 ]; do case $1 in -o) out=$2; shift 2;; *) parts+=("$1"); shift;; esac; done
  for p in "${parts[@]}"; do [ -e "$p.state" ] || { echo "fake merge: $p is missing" >&2; exit 1; }; done
  seed=$(grep -o '"seed": [0-9]*' "${parts[0]}.json" | grep -o '[0-9]*$')
  spp=$(grep -o '"spp": [0-9]*' "${parts[0]}.json" | grep -o '[0-9]*$')
  mkdir -p "$(dirname "$out")"
  echo "{\"program\": \"iblab merge\", \"spp\": $spp, \"identity\": {\"seed\": $seed, \"spp\": $spp}}" > "$out.json"
  echo state > "$out.state"; echo exr > "$out"
  echo "merge $out" >> "$calls"
  exit 0
fi
exit 9
)sh";

struct fake_farm {
    temp_dir dir;
    std::string binary;
    fake_farm() {
        binary = dir.file("fake_iblab");
        std::ofstream(binary) << fake_iblab;
        fs::permissions(binary, fs::perms::owner_all);
    }
    std::string card(const std::string& name, const std::string& words = "") {
        std::string path = dir.file(name);
        std::ofstream(path) << "{\"gltf\": \"x.glb\", \"note\": \"" << words << "\"}\n";
        return path;
    }
    farm_plan plan(const std::vector<std::string>& cards, int spp, int shards) {
        plan_options o;
        o.cards = cards;
        o.spp = spp;
        o.shards = shards;
        o.output_dir = dir.file("refs");
        o.iblab_binary = binary;
        farm_plan_command(o);
        return read_plan(dir.file("refs"));
    }
    std::vector<std::string> calls() const {
        std::ifstream in(dir.file("calls.txt"));
        std::vector<std::string> out;
        for (std::string l; std::getline(in, l);) out.push_back(l);
        return out;
    }
};

TEST(farm_local, runs_every_shard_then_each_merge_and_resumes) {
    fake_farm f;
    farm_plan plan = f.plan({f.card("a.json"), f.card("b.json")}, 8, 3);
    local_run_options o;
    o.jobs = 2;
    local_run_result r = run_local(plan, o);
    EXPECT_TRUE(r.failures.empty());
    EXPECT_EQ(r.shards_run, 12);
    EXPECT_EQ(r.merges_run, 4);
    EXPECT_EQ(r.retries, 0);
    std::vector<std::string> calls = f.calls();
    ASSERT_EQ(calls.size(), 16u);
    // each merge after its three shards
    for (const farm_scene& s : plan.scenes)
        for (const farm_half& h : s.halves) {
            EXPECT_TRUE(merge_complete(plan, h)) << merge_incomplete_reason(plan, h);
            auto merged = std::find(calls.begin(), calls.end(), "merge " + h.output);
            ASSERT_NE(merged, calls.end());
            for (const farm_shard& sh : h.shards) {
                auto rendered = std::find(calls.begin(), calls.end(), "render " + sh.output);
                EXPECT_LT(rendered, merged);
                EXPECT_FALSE(fs::exists(sh.log + ".pid"));
            }
        }
    // everything done: nothing runs
    r = run_local(plan, o);
    EXPECT_EQ(r.shards_run + r.merges_run, 0);
    EXPECT_EQ(r.merges_skipped, 4);
    EXPECT_EQ(f.calls().size(), 16u);
    // a lost shard and its half's merge, and a shard whose render was stopped: only those again
    const farm_half& h = plan.scenes[1].halves[0];
    fs::remove(h.shards[2].output + ".state");
    fs::remove(h.output);
    const farm_half& g = plan.scenes[0].halves[1];
    std::ofstream(g.shards[0].output + ".json") << "{\"complete\": false, \"sample_range\": [0, 2]}";
    fs::remove(g.output + ".json");
    r = run_local(plan, o);
    EXPECT_TRUE(r.failures.empty());
    EXPECT_EQ(r.shards_run, 2);
    EXPECT_EQ(r.merges_run, 2);
    EXPECT_EQ(r.shards_skipped, 10);
    EXPECT_EQ(r.merges_skipped, 2);
}

TEST(farm_local, retries_a_failed_shard_once_then_reports_its_log) {
    fake_farm f;
    farm_plan plan =
        f.plan({f.card("flaky.json", "fails-once"), f.card("broken.json", "always-fails")}, 4, 2);
    local_run_options o;
    o.jobs = 3;
    local_run_result r = run_local(plan, o);
    // flaky: 4 shards fail once each and succeed on the retry; broken: 4 shards fail twice
    EXPECT_EQ(r.retries, 8);
    EXPECT_EQ(r.shards_run, 4);
    EXPECT_EQ(r.merges_run, 2);
    ASSERT_EQ(r.failures.size(), 4u);
    for (const farm_failure& fail : r.failures) {
        EXPECT_NE(fail.task.find("broken seed"), std::string::npos) << fail.task;
        EXPECT_EQ(fail.status, 3);
        EXPECT_NE(fail.log_tail.find("fake: this shard always fails"), std::string::npos) << fail.log_tail;
        EXPECT_NE(fail.log_tail.find("exit status 3"), std::string::npos) << fail.log_tail;
    }
    for (const farm_half& h : plan.scenes[1].halves) EXPECT_FALSE(fs::exists(h.output));
    // the log keeps both attempts
    std::ifstream log(plan.scenes[1].halves[0].shards[0].log);
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("attempt 1"), std::string::npos);
    EXPECT_NE(text.find("attempt 2"), std::string::npos);

    farm_status s = run_status(plan);
    ASSERT_EQ(s.scenes.size(), 2u);
    EXPECT_EQ(s.slurm, "not used");
    for (const half_status& h : s.scenes[0].halves) {
        EXPECT_EQ(h.merge, task_state::done);
        for (task_state t : h.shards) EXPECT_EQ(t, task_state::done);
    }
    for (const half_status& h : s.scenes[1].halves) {
        EXPECT_EQ(h.merge, task_state::not_started);
        for (task_state t : h.shards) EXPECT_EQ(t, task_state::failed);
    }
    std::string table = status_table(s);
    EXPECT_NE(table.find("flaky"), std::string::npos);
    EXPECT_NE(table.find("broken  not yet  shards 0/4 done, 4 failed"), std::string::npos) << table;
    EXPECT_NE(table.find("1 of 2 scenes merged"), std::string::npos) << table;
    nlohmann::json j = to_json(s);
    EXPECT_EQ(j["scenes"][0]["merged"], true);
    EXPECT_EQ(j["scenes"][1]["merged"], false);
    EXPECT_EQ(j["scenes"][1]["halves"][0]["shards"][0], "failed");

    // the command: non-zero when anything failed
    farm_run_options ro;
    ro.plan = f.dir.file("refs/plan.json");
    ro.local.jobs = 2;
    EXPECT_EQ(farm_run_command(ro), 1);
}

TEST(farm_status, running_and_not_started_from_pid_files_and_logs) {
    fake_farm f;
    farm_plan plan = f.plan({f.card("a.json")}, 4, 2);
    const farm_half& h = plan.scenes[0].halves[0];
    fs::create_directories(fs::path(h.shards[0].log).parent_path());
    std::ofstream(h.shards[0].log) << "== iblab farm (local engine): attempt 1\n";
    std::ofstream(h.shards[0].log + ".pid") << getpid() << "\n";  // a live process: this test
    std::ofstream(h.shards[1].log) << "== iblab farm (local engine): attempt 1\n";
    std::ofstream(h.shards[1].log + ".pid") << 999999999 << "\n";  // no such process: it died
    farm_status s = run_status(plan);
    EXPECT_EQ(s.scenes[0].halves[0].shards[0], task_state::running);
    EXPECT_EQ(s.scenes[0].halves[0].shards[1], task_state::failed);
    EXPECT_EQ(s.scenes[0].halves[1].shards[0], task_state::not_started);
    EXPECT_EQ(s.scenes[0].halves[1].merge, task_state::not_started);
}

TEST(farm_references, both_halves_once_merged_otherwise_why_not) {
    fake_farm f;
    std::string card = f.card("a.json");
    farm_plan plan = f.plan({card, f.card("b.json")}, 4, 2);
    farm_reference_lookup found = find_farm_reference(f.dir.file("refs"), card);
    EXPECT_FALSE(found.reference);
    EXPECT_NE(found.problem.find("is not ready"), std::string::npos) << found.problem;
    EXPECT_THROW(require_farm_reference(f.dir.file("refs"), card), error);

    run_local(plan, {});
    found = find_farm_reference(f.dir.file("refs"), card);
    ASSERT_TRUE(found.reference) << found.problem;
    EXPECT_EQ(found.reference->half_a, plan.scenes[0].halves[0].output);
    EXPECT_EQ(found.reference->half_b, plan.scenes[0].halves[1].output);
    EXPECT_EQ(found.reference->spp_per_half, 4);
    // a relative path to the same card is the same card
    std::string cwd = fs::current_path().string();
    fs::current_path(f.dir.path);
    found = find_farm_reference("refs", "a.json");
    fs::current_path(cwd);
    EXPECT_TRUE(found.reference) << found.problem;

    fs::remove(plan.scenes[0].halves[1].output + ".state");
    found = find_farm_reference(f.dir.file("refs"), card);
    EXPECT_FALSE(found.reference);
    EXPECT_NE(found.problem.find("seed 1"), std::string::npos) << found.problem;
    found = find_farm_reference(f.dir.file("refs"), f.card("c.json"));
    EXPECT_NE(found.problem.find("no scene of the plan"), std::string::npos) << found.problem;
    found = find_farm_reference(f.dir.file("nowhere"), card);
    EXPECT_NE(found.problem.find("cannot read the plan"), std::string::npos) << found.problem;
}

}  // namespace
}  // namespace iblab
