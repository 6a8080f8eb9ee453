#include "tests/temp_files.h"

#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/process.h"

namespace iblab::testing {

temp_dir::temp_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = std::filesystem::temp_directory_path() /
           fmt::format("iblab_{}_{}_{}", info->test_suite_name(), info->name(), getpid());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
}

temp_dir::~temp_dir() {
    std::filesystem::remove_all(path);
}

run_result run_iblab(const std::vector<std::string>& args, const temp_dir& dir) {
    std::string err_file = dir.file("stderr.txt");
    std::vector<std::string> argv{IBLAB_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    int status = run_process({.argv = argv, .out = to_null(), .err = to_file(err_file)}).status;
    std::ifstream in(err_file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return {status, text};
}

}  // namespace iblab::testing
