// The bad-input corpus of tests/bad/ (written by tests/bad/make_cases.py) against the real iblab
// binary: every bad input ends with one clear line naming the problem, a non-zero exit, no crash
// and nothing written; the inputs that are accepted with a warning say so and render.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "cli/commands.h"
#include "core/process.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

struct outcome {
    std::string args;  // as a shell command line, for the messages
    int status = 0;    // the exit code, or 128 + N when signal N ended it
    std::string err;
    std::string left;  // files the run left in its output folder
};

// Runs `iblab ARGS...` with its outputs in `out` (made empty first) and its stderr kept.
outcome run_case(const std::vector<std::string>& args, const fs::path& out) {
    fs::remove_all(out);
    fs::create_directories(out);
    fs::path err_file = out.parent_path() / (out.filename().string() + ".stderr");
    outcome o;
    o.args = shell_command_line(args);
    std::vector<std::string> argv{IBLAB_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    o.status = run_process({.argv = argv, .out = to_null(), .err = to_file(err_file.string())}).status;
    std::ifstream in(err_file);
    o.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    for (const auto& entry : fs::directory_iterator(out)) o.left += " " + entry.path().filename().string();
    return o;
}

TEST(bad_inputs, every_case_of_the_corpus) {
    const fs::path bad = fs::path(IBLAB_TEST_DATA).parent_path() / "bad";
    std::ifstream in(bad / "cases.json");
    ASSERT_TRUE(in) << "no " << (bad / "cases.json");
    nlohmann::json cases = nlohmann::json::parse(in);
    ASSERT_GE(cases.size(), 40u);
    testing::temp_dir dir;

    // a few at a time: most of a case's time is the process starting
    std::vector<outcome> outcomes(cases.size());
    std::atomic<size_t> next{0};
    std::vector<std::thread> workers;
    for (int w = 0; w < 4; ++w)
        workers.emplace_back([&] {
            for (size_t i; (i = next++) < cases.size();) {
                const fs::path out = dir.path / fmt::format("out{}", i);
                // the command's words ("fit fresnel"), then its arguments
                std::vector<std::string> args;
                std::istringstream words(cases[i].at("command").get<std::string>());
                for (std::string word; words >> word;) args.push_back(word);
                for (const nlohmann::json& a : cases[i].at("args")) {
                    std::string arg = replace_all(a.get<std::string>(), "{bad}", bad.string());
                    arg = replace_all(arg, "{scenes}", IBLAB_SCENES);
                    args.push_back(replace_all(arg, "{out}", out.string()));
                }
                outcomes[i] = run_case(args, out);
            }
        });
    for (std::thread& t : workers) t.join();

    int failures_expected = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
        const nlohmann::json& c = cases[i];
        const outcome& r = outcomes[i];
        const std::string name = c.at("name"), status = c.at("status"), &args = r.args;
        SCOPED_TRACE(name);
        // a child killed by a signal: 128 + the signal
        int code = r.status;
        EXPECT_LT(code, 128) << "crashed: " << args << "\n" << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
        // under the sanitizer build (make test-sanitize) a report exits 1, like a refusal
        EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(r.err.find("runtime error:"), std::string::npos) << args << "\n" << r.err;
        // (a value the user gave, quoted back in a refusal, is no silent NaN)
        EXPECT_FALSE(std::regex_search(r.err, std::regex("(^|[^'\\w])-?(nan|inf)\\b")))
            << "a silent NaN: " << r.err;
        for (const nlohmann::json& words : c.at("expect"))
            EXPECT_NE(r.err.find(words.get<std::string>()), std::string::npos)
                << "expected '" << words.get<std::string>() << "' in: " << r.err << "from: " << args;
        if (status == "ok") {
            EXPECT_EQ(code, 0) << args << "\n" << r.err;
            EXPECT_FALSE(r.left.empty()) << args;
            continue;
        }
        ++failures_expected;
        // one exit status for every refusal, whatever layer refuses (README, "Exit status")
        EXPECT_EQ(code, cli::exit_refused) << args << "\n" << r.err;
        // one line, the last, for errors of the library and of CLI11 (options) alike
        size_t at = r.err.find("iblab: error: ");
        ASSERT_NE(at, std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin() + long(at), r.err.end(), '\n'), 1) << r.err;
        EXPECT_TRUE(r.left.empty()) << "left behind:" << r.left << " by " << args;
    }
    EXPECT_GE(failures_expected, 40);
}

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every command that reads a file refuses to write its output over it, however the output is
// spelled (the same name, another path, a link), before any work: the file is left as it was.
TEST(bad_inputs, no_output_is_written_over_an_input) {
    testing::temp_dir dir;
    const fs::path map = dir.path / "map.exr", glb = dir.path / "mesh.glb", link = dir.path / "link.exr";
    fs::copy_file(fs::path(IBLAB_TEST_DATA) / "sunrise.exr", map);
    fs::copy_file(fs::path(IBLAB_SCENES) / "meshes" / "suzanne.glb", glb);
    fs::create_symlink(map, link);
    const std::string card = dir.file("card.json"),
                      quad = fs::path(IBLAB_TEST_DATA).parent_path() / "bad" / "good_quad.gltf";
    fs::copy_file(quad, dir.path / "good_quad.gltf");
    std::ofstream(card)
        << R"({"gltf": "good_quad.gltf", "environment": {"file": "map.exr"}, "film": {"width": 8, "height": 8}})";
    ASSERT_EQ(
        testing::run_iblab(
            {"render", card, "-q", "-o", dir.file("part.exr"), "--spp", "2", "--sample-range", "0:1"}, dir)
            .status,
        0)
        << file_bytes(dir.path / "stderr.txt");
    const std::string before = file_bytes(map), part = file_bytes(dir.path / "part.exr");
    const std::vector<std::vector<std::string>> runs = {
        {"render", card, "--spp", "1", "-q", "-o", map.string()},
        {"render", card, "--spp", "1", "-q", "-o", (dir.path / "." / "map.exr").string()},
        {"approx", card, "-o", link.string()},
        {"irradiance", map.string(), "-o", map.string()},
        {"envconvert", link.string(), "--to", "cube", "-o", map.string()},
        {"bake-ao", glb.string(), "-o", glb.string()},
        {"compare", map.string(), map.string(), "-o", dir.file("c.json"), "--map", dir.file("c.png"),
         "--mask", "all"},
        {"merge", dir.file("part.exr"), "-o", dir.file("part.exr")},
    };
    for (size_t i = 0; i < runs.size(); ++i) {
        testing::run_result r = testing::run_iblab(runs[i], dir);
        if (runs[i][0] == "compare") {  // a report beside its inputs is fine
            EXPECT_EQ(r.status, 0) << r.err;
            continue;
        }
        EXPECT_EQ(r.status, cli::exit_refused) << shell_command_line(runs[i]) << "\n" << r.err;
        EXPECT_NE(r.err.find("is also an input of this command"), std::string::npos) << r.err;
    }
    EXPECT_TRUE(file_bytes(map) == before) << map << " was written over";
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_TRUE(file_bytes(dir.path / "part.exr") == part) << "part.exr was written over";
    EXPECT_TRUE(file_bytes(glb) == file_bytes(fs::path(IBLAB_SCENES) / "meshes" / "suzanne.glb"))
        << glb << " was written over";
    // the compare map over its own test image
    testing::run_result r = testing::run_iblab({"compare", dir.file("c.png"), dir.file("c.png"), "-o",
                                                dir.file("d.json"), "--map", dir.file("c.png")},
                                               dir);
    EXPECT_EQ(r.status, cli::exit_refused) << r.err;
}

}  // namespace
}  // namespace iblab
