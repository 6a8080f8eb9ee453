// Long renders lose nothing: a render stopped after any whole pass and resumed, one killed with
// SIGKILL or SIGINT and resumed, and sample ranges rendered apart and merged, all equal the
// plain render (bit for bit where the sums add in the same order, within float rounding where
// merging regroups them); parts that do not belong together are refused, named.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/image.h"
#include "core/process.h"
#include "renderer/merge_command.h"
#include "renderer/render_command.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;

render_command_options small_render(int spp, int threads = 0) {
    render_command_options o;
    o.scene.path = std::string(IBLAB_SCENES) + "/default.json";
    o.scene.width = 24;
    o.scene.height = 16;
    o.render.spp = spp;
    o.render.seed = 7;
    o.render.threads = threads;
    o.render.quiet = true;
    o.render.aovs = {aov_kind::albedo, aov_kind::depth, aov_kind::variance, aov_kind::mesh_id};
    o.output = "unused.exr";
    return o;
}

bool same_bits(const image& a, const image& b) {
    return a.data.size() == b.data.size() &&
           std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

void expect_same_bits(const render_result& a, const render_result& b) {
    EXPECT_EQ(a.spp, b.spp);
    EXPECT_TRUE(same_bits(a.beauty, b.beauty));
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (size_t i = 0; i < a.layers.size(); ++i)
        EXPECT_TRUE(same_bits(a.layers[i].second, b.layers[i].second)) << to_string(a.layers[i].first);
    EXPECT_EQ(a.rays, b.rays);
}

// Within float rounding: a few ulps of the value (merging regroups the double sums).
void expect_close(const image& a, const image& b, const std::string& what) {
    ASSERT_EQ(a.data.size(), b.data.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.data.size(); ++i) {
        EXPECT_NEAR(a.data[i], b.data[i], 4e-7f * std::max(std::abs(a.data[i]), 1e-30f))
            << what << " at " << i;
        differ += a.data[i] != b.data[i];
    }
    EXPECT_LT(differ, a.data.size() / 10 + 1) << what;  // most values are bit-identical
}

TEST(checkpoint, stopped_after_any_pass_and_resumed_is_bit_identical) {
    render_command_options o = small_render(6);
    render_result plain = run_render(o).render;
    std::mt19937 rng(11);
    for (int stop_after : {1, 3, int(rng() % 5) + 1}) {
        std::atomic<bool> stop{false};
        render_hooks hooks;
        hooks.stop = &stop;
        hooks.after_pass = [&](const render_state& s) { stop = int(s.samples) >= stop_after; };
        render_command_result first = run_render(o, hooks);
        EXPECT_FALSE(first.complete);
        EXPECT_EQ(first.render.spp, stop_after);
        temp_dir dir;
        write_render_state(dir.file("ck"), first.render.state);
        render_command_options again = o;
        again.resume = dir.file("ck");
        render_command_result resumed = run_render(again);
        EXPECT_TRUE(resumed.complete);
        expect_same_bits(resumed.render, plain);
    }
}

TEST(checkpoint, one_and_two_threads_resumed_and_merged_equal_the_plain_render) {
    render_result plain = run_render(small_render(5, 1)).render;
    expect_same_bits(run_render(small_render(5, 2)).render, plain);

    temp_dir dir;
    std::vector<std::string> parts;
    for (auto [a, b] : {std::pair{3, 5}, std::pair{0, 1}, std::pair{1, 3}}) {  // any order
        render_command_options o = small_render(5, 2);
        o.render.sample_begin = a;
        o.render.sample_end = b;
        render_command_result part = run_render(o);
        EXPECT_EQ(part.render.spp, b - a);
        parts.push_back(dir.file(fmt::format("part{}.exr", a)));
        write_render_state(parts.back() + ".state", part.render.state);
    }
    merge_result merged = run_merge({parts, dir.file("merged.exr")});
    EXPECT_EQ(merged.render.spp, 5);
    EXPECT_EQ(merged.render.rays, plain.rays);
    expect_close(merged.render.beauty, plain.beauty, "beauty");
    ASSERT_EQ(merged.render.layers.size(), plain.layers.size());
    for (size_t i = 0; i < plain.layers.size(); ++i) {
        aov_kind k = plain.layers[i].first;
        if (k == aov_kind::mesh_id)
            EXPECT_TRUE(same_bits(merged.render.layers[i].second, plain.layers[i].second));
        else if (k == aov_kind::variance)  // M2 regrouped: relative error of a difference
            for (size_t p = 0; p < plain.layers[i].second.data.size(); ++p)
                EXPECT_NEAR(merged.render.layers[i].second.data[p], plain.layers[i].second.data[p],
                            1e-5f * plain.layers[i].second.data[p] + 1e-12f);
        else
            expect_close(merged.render.layers[i].second, plain.layers[i].second, to_string(k));
    }

    // a single part of everything merges to the very render
    render_command_options whole = small_render(5, 1);
    whole.render.sample_begin = 0;
    whole.render.sample_end = 5;
    render_command_result all = run_render(whole);
    write_render_state(dir.file("all.exr.state"), all.render.state);
    expect_same_bits(run_merge({{dir.file("all.exr")}, dir.file("m.exr")}).render, plain);
}

std::string merge_error(const std::vector<std::string>& parts) {
    try {
        run_merge({parts, "m.exr"});
    } catch (const error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(checkpoint, merge_refuses_parts_that_do_not_belong_together) {
    temp_dir dir;
    auto part = [&](const std::string& name, int a, int b, auto&& change) {
        render_command_options o = small_render(4, 2);
        o.render.sample_begin = a;
        o.render.sample_end = b;
        change(o);
        write_render_state(dir.file(name + ".state"), run_render(o).render.state);
        return dir.file(name);
    };
    auto same = [](render_command_options&) {};
    std::string a = part("a.exr", 0, 2, same), b = part("b.exr", 2, 4, same), c = part("c.exr", 1, 3, same);
    std::string seed = part("seed.exr", 2, 4, [](render_command_options& o) { o.render.seed = 8; });
    std::string depth = part("depth.exr", 2, 4, [](render_command_options& o) { o.render.max_depth = 3; });
    std::string film = part("film.exr", 2, 4, [](render_command_options& o) { o.scene.width = 20; });
    std::string spp = part("spp.exr", 2, 4, [](render_command_options& o) { o.render.spp = 8; });
    std::string env = part("env.exr", 2, 4, [](render_command_options& o) {
        o.scene.env_file = std::string(IBLAB_SCENES) + "/env/sunset.exr";
    });

    EXPECT_EQ(merge_error({a, b}), "(no error)");
    std::string m = merge_error({a, seed});
    EXPECT_NE(m.find("seed.exr"), std::string::npos) << m;
    EXPECT_NE(m.find("'seed'"), std::string::npos) << m;
    m = merge_error({a, depth});
    EXPECT_NE(m.find("'max_depth'"), std::string::npos) << m;
    m = merge_error({a, film});
    EXPECT_NE(m.find("'film'"), std::string::npos) << m;
    m = merge_error({a, spp});
    EXPECT_NE(m.find("'spp'"), std::string::npos) << m;
    m = merge_error({a, env});  // another map: another scene, though the card is the same
    EXPECT_NE(m.find("'fingerprint'"), std::string::npos) << m;
    m = merge_error({a, c, b});
    EXPECT_NE(m.find("overlap"), std::string::npos) << m;
    EXPECT_NE(m.find("c.exr"), std::string::npos) << m;
    m = merge_error({b});
    EXPECT_NE(m.find("samples 0..1 are missing"), std::string::npos) << m;
    m = merge_error({a});
    EXPECT_NE(m.find("samples 2..3 of the 4 are missing"), std::string::npos) << m;
    m = merge_error({dir.file("nowhere.exr")});
    EXPECT_NE(m.find("nowhere.exr.state"), std::string::npos) << m;

    // a damaged state file: one clear error, no crash
    fs::resize_file(dir.file("b.exr.state"), fs::file_size(dir.file("b.exr.state")) - 8);
    m = merge_error({a, b});
    EXPECT_NE(m.find("truncated"), std::string::npos) << m;
}

// ---- the real binary: SIGKILL and SIGINT at random moments, then --resume ----

std::vector<std::string> render_args(const std::string& output) {
    std::vector<std::string> args = {"render", std::string(IBLAB_SCENES) + "/default.json"};
    for (const char* a : {"--width", "48", "--height", "32", "--spp", "300", "--seed", "5", "--threads", "2",
                          "--aov", "albedo,variance,mesh_id", "-q", "-o"})
        args.push_back(a);
    args.push_back(output);
    return args;
}

// `iblab ARGS...` started, its stderr into `err`
pid_t start(const std::vector<std::string>& args, const output_to& err = to_null()) {
    std::vector<std::string> argv{IBLAB_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return start_process({.argv = argv, .out = to_null(), .err = err});
}

void expect_same_files(const std::string& a, const std::string& b) {
    for (const char* layer : {"", "albedo", "variance", "mesh_id"}) {
        std::optional<image> x = read_layer(a, layer), y = read_layer(b, layer);
        ASSERT_TRUE(x && y) << layer;
        EXPECT_TRUE(same_bits(*x, *y)) << "layer '" << layer << "' of " << a << " and " << b;
    }
}

bool wait_for(const std::string& file, pid_t pid) {
    for (int i = 0; i < 3000; ++i) {
        if (fs::exists(file)) return true;
        if (exit_status_if_ended(pid)) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

// Resumes the render of `out` from the checkpoint ck and compares it with dir's plain.exr.
void expect_resumed_equals_plain(const std::string& out, const std::string& ck, const temp_dir& dir) {
    std::vector<std::string> resume = render_args(out);
    resume.push_back("--resume");
    resume.push_back(ck);
    testing::run_result r = testing::run_iblab(resume, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    expect_same_files(out, dir.file("plain.exr"));
}

TEST(checkpoint, killed_at_random_moments_and_resumed_is_bit_identical) {
    temp_dir dir;
    std::vector<std::string> plain = render_args(dir.file("plain.exr"));
    ASSERT_EQ(testing::run_iblab(plain, dir).status, 0);
    std::mt19937 rng{uint32_t(getpid())};
    for (int trial = 0; trial < 2; ++trial) {
        std::string ck = dir.file(fmt::format("ck{}", trial)), out = dir.file(fmt::format("k{}.exr", trial));
        std::vector<std::string> args = render_args(out);
        for (const char* a : {"--checkpoint-every", "0", "--checkpoint"}) args.push_back(a);
        args.push_back(ck);
        pid_t pid = start(args);
        ASSERT_TRUE(wait_for(ck, pid)) << "no checkpoint appeared";
        std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 400));
        kill(pid, SIGKILL);
        int status = wait_for_exit(pid);
        // killed before its outputs were renamed into place: no image; killed later (between the
        // rename and its exit): the whole image, never a partial one
        if (status == 128 + SIGKILL && fs::exists(out)) expect_same_files(out, dir.file("plain.exr"));
        expect_resumed_equals_plain(out, ck, dir);
    }
}

TEST(checkpoint, sigint_writes_the_image_and_the_checkpoint_and_exits_0) {
    temp_dir dir;
    std::vector<std::string> plain = render_args(dir.file("plain.exr"));
    ASSERT_EQ(testing::run_iblab(plain, dir).status, 0);
    std::string ck = dir.file("ck"), out = dir.file("int.exr");
    std::vector<std::string> args = render_args(out);
    for (const char* a : {"--checkpoint-every", "0", "--checkpoint"}) args.push_back(a);
    args.push_back(ck);
    pid_t pid = start(args, to_file(dir.file("int.err")));
    ASSERT_TRUE(wait_for(ck, pid));
    kill(pid, SIGINT);
    EXPECT_EQ(wait_for_exit(pid), 0);  // exited, with 0
    EXPECT_TRUE(fs::exists(out));
    std::ifstream said(dir.file("int.err"));
    std::string line((std::istreambuf_iterator<char>(said)), std::istreambuf_iterator<char>());
    EXPECT_NE(line.find("interrupted after"), std::string::npos) << line;
    EXPECT_NE(line.find("of 300 samples per pixel"), std::string::npos) << line;
    render_state state = read_render_state(ck);
    EXPECT_GT(state.samples, 0u);
    EXPECT_LT(state.samples, 300u) << "finished before the signal: make the render longer";
    // the image holds the samples the checkpoint holds
    std::optional<image> beauty = read_layer(out, "");
    ASSERT_TRUE(beauty);
    EXPECT_TRUE(same_bits(*beauty, result_from_state(state).beauty));

    expect_resumed_equals_plain(out, ck, dir);
    testing::run_result r;

    // the message of an interrupted run, and a checkpoint of another render refused
    std::vector<std::string> other = render_args(dir.file("other.exr"));
    other[size_t(std::find(other.begin(), other.end(), "--seed") - other.begin()) + 1] = "6";
    other.push_back("--resume");
    other.push_back(ck);
    r = testing::run_iblab(other, dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("'seed' differs"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("other.exr")));
}

}  // namespace
}  // namespace iblab
