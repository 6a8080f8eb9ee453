// A scratch folder per test, and the iblab executable run in it, for the tests of commands.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace iblab::testing {

/// A fresh folder named after the running test, removed with everything in it at the end.
struct temp_dir {
    std::filesystem::path path;
    temp_dir();
    ~temp_dir();
    temp_dir(const temp_dir&) = delete;
    temp_dir& operator=(const temp_dir&) = delete;
    std::string file(const std::string& name) const { return (path / name).string(); }
};

struct run_result {
    int status;       // the exit code, or 128 + N when signal N ended it
    std::string err;  // what it printed on stderr
};

/// Runs `iblab ARGS...` (stdout to /dev/null, stderr kept in dir/stderr.txt).
run_result run_iblab(const std::vector<std::string>& args, const temp_dir& dir);

}  // namespace iblab::testing
