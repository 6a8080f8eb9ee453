// iblab farm plan: the shards' sample ranges, every command, the pass-through options, the file
// round trip, the batch scripts and the squeue parsing (no processes run here).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/process.h"
#include "farm/plan.h"
#include "farm/slurm_engine.h"
#include "farm/status.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

using testing::temp_dir;

std::string write_card(const temp_dir& dir, const std::string& name) {
    std::string path = dir.file(name);
    std::ofstream(path) << "{\"gltf\": \"x.glb\"}\n";
    return path;
}

// one card a.json, the given samples and shards, into dir/refs
plan_options one_card_plan(const temp_dir& dir, int spp, int shards) {
    plan_options o;
    o.cards = {write_card(dir, "a.json")};
    o.spp = spp;
    o.shards = shards;
    o.output_dir = dir.file("refs");
    o.iblab_binary = "/bin/true";
    return o;
}

TEST(farm_plan, shard_ranges_cover_the_stream_once_in_order) {
    for (int n : {1, 7, 64, 1000, 16384})
        for (int k = 1; k <= std::min(n, 17); ++k) {
            int next = 0;
            for (int i = 0; i < k; ++i) {
                auto [a, b] = shard_sample_range(n, k, i);
                EXPECT_EQ(a, next) << n << " " << k << " " << i;
                EXPECT_GT(b, a);
                EXPECT_LE(b - a, n / k + 1);
                next = b;
            }
            EXPECT_EQ(next, n);
        }
}

TEST(farm_plan, every_shard_command_and_merge) {
    temp_dir dir;
    plan_options o;
    o.cards = {write_card(dir, "a.json"), write_card(dir, "b.json")};
    o.spp = 10;
    o.shards = 3;
    o.output_dir = dir.file("refs");
    o.iblab_binary = "/opt/iblab/bin/iblab";
    o.width = 32;
    o.integrator = "direct";
    o.aovs = "albedo,normal";
    farm_plan plan = make_plan(o);
    ASSERT_EQ(plan.scenes.size(), 2u);
    EXPECT_EQ(plan.scenes[0].name, "a");
    EXPECT_EQ(plan.scenes[1].name, "b");
    const farm_scene& a = plan.scenes[0];
    ASSERT_EQ(a.halves.size(), 2u);
    EXPECT_EQ(a.halves[0].seed, 0u);
    EXPECT_EQ(a.halves[1].seed, 1u);
    EXPECT_TRUE(std::filesystem::path(a.card).is_absolute());
    const farm_half& h = a.halves[1];
    ASSERT_EQ(h.shards.size(), 3u);
    const farm_shard& s = h.shards[1];
    std::vector<std::string> expected = {
        "/opt/iblab/bin/iblab", "render", a.card,  "--spp",        "10",     "--seed",  "1",
        "--sample-range",       "3:6",    "-q",    "-o",           s.output, "--width", "32",
        "--integrator",         "direct", "--aov", "albedo,normal"};
    EXPECT_EQ(s.argv, expected);
    EXPECT_NE(s.output, h.shards[0].output);
    EXPECT_NE(s.log, h.shards[0].log);
    EXPECT_NE(a.halves[0].shards[1].output, s.output);
    std::vector<std::string> merge = {"/opt/iblab/bin/iblab",
                                      "merge",
                                      h.shards[0].output,
                                      h.shards[1].output,
                                      h.shards[2].output,
                                      "-o",
                                      h.output};
    EXPECT_EQ(h.merge_argv, merge);
    EXPECT_NE(a.halves[0].output, a.halves[1].output);
}

TEST(farm_plan, same_stems_get_distinct_names) {
    temp_dir dir;
    std::filesystem::create_directories(dir.path / "x");
    plan_options o;
    o.cards = {write_card(dir, "s c.json"), write_card(dir, "x/s c.json")};
    o.spp = 4;
    o.shards = 2;
    o.output_dir = dir.file("refs");
    o.iblab_binary = "/bin/true";
    farm_plan plan = make_plan(o);
    EXPECT_EQ(plan.scenes[0].name, "s_c");
    EXPECT_EQ(plan.scenes[1].name, "s_c-2");
}

TEST(farm_plan, bad_options_are_refused_by_name) {
    temp_dir dir;
    plan_options o = one_card_plan(dir, 4, 2);
    auto refused = [&](plan_options bad, const std::string& words) {
        try {
            make_plan(bad);
            ADD_FAILURE() << "accepted, expected: " << words;
        } catch (const error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    plan_options b = o;
    b.shards = 5;
    refused(b, "--shards");
    b = o;
    b.cards = {dir.file("missing.json")};
    refused(b, "missing.json: no such scene card");
    b = o;
    b.cards = {o.cards[0], o.cards[0]};
    refused(b, "twice");
    b = o;
    b.aovs = "albedo,glow";
    refused(b, "glow");
    b = o;
    b.integrator = "bidir";
    refused(b, "--integrator");
}

TEST(farm_plan, file_round_trip_and_bad_files) {
    temp_dir dir;
    plan_options o = one_card_plan(dir, 9, 4);
    farm_plan_command(o);
    farm_plan made = make_plan(o);
    farm_plan read = read_plan(dir.file("refs"));  // the folder or its plan.json
    EXPECT_EQ(to_json(read), to_json(made));
    EXPECT_EQ(to_json(read_plan(dir.file("refs/plan.json"))), to_json(made));
    nlohmann::json j = to_json(made);
    EXPECT_EQ(j["seeds"], nlohmann::json({0, 1}));

    std::ofstream(dir.file("bad.json")) << "{\"program\": \"iblab farm plan\", \"scenes\": 3}";
    EXPECT_THROW(read_plan(dir.file("bad.json")), error);
    std::ofstream(dir.file("other.json")) << "{\"gltf\": \"x.glb\"}";
    try {
        read_plan(dir.file("other.json"));
        ADD_FAILURE();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("other.json: is not a plan"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read_plan(dir.file("nothing")), error);
}

TEST(farm_slurm, array_lists_and_scripts) {
    EXPECT_EQ(slurm_array_list({0, 1, 2, 3}), "0-3");
    EXPECT_EQ(slurm_array_list({5, 0, 2, 3, 7, 6}), "0,2-3,5-7");
    EXPECT_EQ(slurm_array_list({4}), "4");

    temp_dir dir;
    plan_options o;
    o.cards = {write_card(dir, "it's.json")};
    o.spp = 8;
    o.shards = 2;
    o.output_dir = dir.file("refs");
    o.iblab_binary = "/bin/echo";
    farm_plan plan = make_plan(o);
    const farm_half& half = plan.scenes[0].halves[0];
    std::string script = slurm_shards_script(plan, plan.scenes[0], half);
    // every shard's argv, quoted, selected by the array task id
    EXPECT_NE(script.find("SLURM_ARRAY_TASK_ID"), std::string::npos);
    EXPECT_NE(script.find("'--sample-range' '4:8'"), std::string::npos) << script;
    EXPECT_NE(script.find("it'\\''s.json"), std::string::npos) << script;
    // run task 1 of it by hand: it appends the shard's command output to the shard's log
    std::string path = dir.file("shards.sh");
    std::ofstream(path) << script;
    ASSERT_EQ(run_process({.argv = {"env", "SLURM_ARRAY_TASK_ID=1", "SLURM_JOB_ID=7", "SLURM_ARRAY_JOB_ID=6",
                                    "bash", path}})
                  .status,
              0);
    std::ifstream log(half.shards[1].log);
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("render " + plan.scenes[0].card + " --spp 8 --seed 0 --sample-range 4:8"),
              std::string::npos)
        << text;
    std::string merge = slurm_merge_script(plan, plan.scenes[0], half);
    EXPECT_NE(merge.find("'merge'"), std::string::npos);
}

TEST(farm_status, squeue_lines) {
    auto q = parse_squeue(
        "12_0|RUNNING|None\n12_3|PENDING|Resources\n13|PENDING|Dependency\n"
        "14|PENDING|DependencyNeverSatisfied\n");
    EXPECT_EQ(q["12_0"], "RUNNING");
    EXPECT_EQ(q["12_3"], "PENDING");
    EXPECT_EQ(q["13"], "PENDING");
    EXPECT_EQ(q["14"], "PENDING/DependencyNeverSatisfied");
    EXPECT_EQ(q.count("12"), 0u);
}

}  // namespace
}  // namespace iblab
