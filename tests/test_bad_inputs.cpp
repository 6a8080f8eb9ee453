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
#include <thread>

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
                std::vector<std::string> args = {cases[i].at("command").get<std::string>()};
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
        EXPECT_NE(code, 0) << args << "\n" << r.err;
        // one line, the last, for errors of the library and of CLI11 (options) alike
        size_t at = r.err.find("iblab: error: ");
        ASSERT_NE(at, std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin() + long(at), r.err.end(), '\n'), 1) << r.err;
        EXPECT_TRUE(r.left.empty()) << "left behind:" << r.left << " by " << args;
    }
    EXPECT_GE(failures_expected, 40);
}

}  // namespace
}  // namespace iblab
