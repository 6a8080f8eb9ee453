// The farm for real: a plan of 3 small scenes x 4 shards through a one-node Slurm cluster on
// 127.0.0.1 (one shard requeued mid-run) and through the local engine; every merged half equals
// one render of all its samples.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "core/image.h"
#include "core/process.h"
#include "farm/completion.h"
#include "farm/local_engine.h"
#include "farm/plan.h"
#include "farm/slurm_engine.h"
#include "farm/status.h"
#include "tests/slurm_cluster.h"
#include "tests/temp_files.h"

namespace fs = std::filesystem;

namespace iblab {
namespace {

using testing::temp_dir;

constexpr int spp = 16, shards = 4;
const char* aovs = "albedo,variance";

// three scenes from the bundled one: other films, map rotations and intensities; the first one's
// film is larger, so that its shards run long enough to be requeued mid-run
std::vector<std::string> write_cards(const temp_dir& dir) {
    std::string glb = fs::absolute(fs::path(IBLAB_SCENES) / "default.glb").string();
    std::string env = fs::absolute(fs::path(IBLAB_SCENES) / "env" / "courtyard.exr").string();
    struct variant {
        const char* name;
        int w, h;
        double rotation, intensity;
    };
    std::vector<std::string> cards;
    for (variant v : {variant{"slow", 160, 120, 0, 1}, variant{"turned", 24, 16, 90, 1},
                      variant{"dim", 20, 20, 200, 0.5}}) {
        std::string path = dir.file(std::string(v.name) + ".json");
        std::ofstream(path) << fmt::format(
            "{{\"gltf\": \"{}\", \"environment\": {{\"file\": \"{}\", \"format\": \"latlong\", "
            "\"intensity\": {}, "
            "\"rotation_deg\": {}}}, \"film\": {{\"width\": {}, \"height\": {}}}}}\n",
            glb, env, v.intensity, v.rotation, v.w, v.h);
        cards.push_back(path);
    }
    return cards;
}

farm_plan make_test_plan(const std::vector<std::string>& cards, const std::string& dir) {
    plan_options o;
    o.cards = cards;
    o.spp = spp;
    o.shards = shards;
    o.output_dir = dir;
    o.iblab_binary = IBLAB_BINARY;
    o.aovs = aovs;
    farm_plan_command(o);
    return read_plan(dir);
}

// runs argv to its end, its stdout kept
process_result captured(const std::vector<std::string>& argv) {
    return run_process({.argv = argv, .out = to_pipe(), .err = to_parent()});
}

// what the iblab under test cannot do yet ("" if it has render --sample-range and merge)
std::string missing_merge() {
    process_result help = captured({IBLAB_BINARY, "--help"}),
                   render = captured({IBLAB_BINARY, "render", "--help"});
    bool ready = help.out.find("  merge ") != std::string::npos &&
                 render.out.find("--sample-range") != std::string::npos;
    return ready ? "" : "this iblab has no `merge` and `render --sample-range` yet (issue 11)";
}

// one render of all the samples of a half, the reference the merge must equal
std::string single_render(const farm_plan& plan, const farm_scene& s, const farm_half& h,
                          const temp_dir& dir) {
    std::string out = dir.file(fmt::format("single/{}-seed{}.exr", s.name, h.seed));
    std::vector<std::string> argv = {plan.iblab_binary,
                                     "render",
                                     s.card,
                                     "--spp",
                                     std::to_string(spp),
                                     "--seed",
                                     std::to_string(h.seed),
                                     "-q",
                                     "--aov",
                                     aovs,
                                     "-o",
                                     out};
    fs::create_directories(fs::path(out).parent_path());
    EXPECT_EQ(captured(argv).status, 0) << out;
    return out;
}

void expect_equal_images(const std::string& merged, const std::string& single) {
    for (const char* layer : {"", "albedo", "variance"}) {
        std::optional<image> a =
            *layer ? read_layer(merged, layer) : std::optional<image>(read_image(merged));
        std::optional<image> b =
            *layer ? read_layer(single, layer) : std::optional<image>(read_image(single));
        ASSERT_TRUE(a && b) << merged << " layer " << layer;
        ASSERT_EQ(a->data.size(), b->data.size()) << merged << " layer " << layer;
        size_t bad = 0;
        double worst = 0;
        for (size_t i = 0; i < a->data.size(); ++i) {
            double d = std::abs(double(a->data[i]) - double(b->data[i]));
            double tolerance = 1e-5 * std::max(1.0, std::abs(double(b->data[i])));
            if (!(d <= tolerance)) bad++;
            worst = std::max(worst, d);
        }
        EXPECT_EQ(bad, 0u) << merged << " layer '" << layer << "' differs from " << single << " (worst "
                           << worst << ")";
    }
}

void expect_all_merged_and_equal(const farm_plan& plan, const temp_dir& dir) {
    farm_status st = run_status(plan);
    for (const scene_status& s : st.scenes)
        for (const half_status& h : s.halves) {
            EXPECT_EQ(h.merge, task_state::done) << s.name << " seed " << h.seed;
            for (task_state t : h.shards) EXPECT_EQ(t, task_state::done) << s.name;
        }
    for (const farm_scene& s : plan.scenes)
        for (const farm_half& h : s.halves) {
            ASSERT_TRUE(merge_complete(plan, h)) << merge_incomplete_reason(plan, h) << "\n"
                                                 << file_tail(h.log, 10);
            expect_equal_images(h.output, single_render(plan, s, h, dir));
        }
}

std::map<std::string, std::string> queue_now() {
    return parse_squeue(captured({"squeue", "--array", "--noheader", "--format=%i|%T|%r"}).out);
}

TEST(farm_end_to_end, local_engine_merges_equal_one_render) {
    if (std::string why = missing_merge(); !why.empty()) GTEST_SKIP() << why;
    temp_dir dir;
    farm_plan plan = make_test_plan(write_cards(dir), dir.file("refs"));
    local_run_options o;
    o.jobs = 2;
    local_run_result r = run_local(plan, o);
    EXPECT_TRUE(r.failures.empty()) << (r.failures.empty() ? "" : r.failures[0].log_tail);
    EXPECT_EQ(r.shards_run, 3 * 2 * shards);
    EXPECT_EQ(r.merges_run, 3 * 2);
    expect_all_merged_and_equal(plan, dir);
    EXPECT_EQ(run_local(plan, o).shards_run, 0);
}

TEST(farm_end_to_end, slurm_cluster_merges_equal_one_render_and_a_requeued_shard_recovers) {
    if (std::string why = testing::slurm_cluster::missing_requirements(); !why.empty()) GTEST_SKIP() << why;
    if (std::string why = missing_merge(); !why.empty()) GTEST_SKIP() << why;
    temp_dir dir;
    testing::slurm_cluster cluster;
    ASSERT_TRUE(cluster.up()) << cluster.problem();
    farm_plan plan = make_test_plan(write_cards(dir), dir.file("refs"));
    slurm_options so;
    so.partition = "cpu";
    so.cpus_per_task = 1;
    slurm_run_result submitted = run_slurm(plan, so);
    ASSERT_EQ(submitted.submitted.size(), 6u);
    for (const slurm_submission& s : submitted.submitted) {
        EXPECT_FALSE(s.array_job.empty());
        EXPECT_FALSE(s.merge_job.empty());
        EXPECT_EQ(s.tasks.size(), size_t(shards));
        EXPECT_TRUE(fs::exists(s.shards_script));
        EXPECT_TRUE(fs::exists(s.merge_script));
    }
    EXPECT_TRUE(fs::exists(slurm_jobs_path(plan)));
    // a second submission while these are queued is refused
    EXPECT_THROW(run_slurm(plan, so), error);

    // requeue one shard of the slow scene while it runs: Slurm kills it and runs it again
    const slurm_submission& slow = submitted.submitted[0];
    std::string victim;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (victim.empty() && std::chrono::steady_clock::now() < deadline) {
        for (const auto& [id, state] : queue_now())
            if (id.rfind(slow.array_job + "_", 0) == 0 && state == "RUNNING") victim = id;
        if (victim.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_FALSE(victim.empty()) << "no shard of " << slow.array_job << " was seen running";
    // status tells: that shard runs
    farm_status during = run_status(plan);
    EXPECT_EQ(during.slurm, "squeue");
    int victim_task = std::stoi(victim.substr(victim.find('_') + 1));
    EXPECT_EQ(during.scenes[0].halves[0].shards[size_t(victim_task)], task_state::running);
    process_result requeue = captured({"scontrol", "requeue", victim});
    ASSERT_EQ(requeue.status, 0) << "scontrol requeue " << victim;

    // everything leaves the queue
    deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
    std::map<std::string, std::string> left;
    do {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        left = queue_now();
        for (auto it = left.begin(); it != left.end();) {
            bool ours = false;
            for (const slurm_submission& s : submitted.submitted)
                ours = ours || it->first == s.merge_job || it->first.rfind(s.array_job + "_", 0) == 0;
            it = ours ? std::next(it) : left.erase(it);
        }
    } while (!left.empty() && std::chrono::steady_clock::now() < deadline);
    ASSERT_TRUE(left.empty()) << left.size() << " jobs still queued, e.g. " << left.begin()->first << " "
                              << left.begin()->second;

    // the requeued shard ran twice: its log says so
    const farm_shard& shard = plan.scenes[0].halves[0].shards[size_t(victim_task)];
    std::string log = file_tail(shard.log, 100);
    EXPECT_NE(log.find("restart 1"), std::string::npos) << log;
    expect_all_merged_and_equal(plan, dir);
    // a second run has nothing to submit
    EXPECT_EQ(run_slurm(plan, so).submitted.size(), 0u);
}

}  // namespace
}  // namespace iblab
