#include "core/python_script.h"

#include <fmt/core.h>

#include <fstream>

#include "core/error.h"
#include "core/process.h"

namespace iblab {

namespace {

std::string last_line(const std::string& file) {
    std::ifstream in(file);
    std::string line, last;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    return last;
}

}  // namespace

void run_python_script(const std::string& python, const std::vector<std::string>& args,
                       const std::string& stderr_file, const std::string& doing) {
    std::vector<std::string> argv{python};
    argv.insert(argv.end(), args.begin(), args.end());
    process_result r = run_process({.argv = argv, .out = to_null(), .err = to_file(stderr_file)});
    if (r.status != 0) {
        std::string why = last_line(stderr_file);
        throw error(args[0], fmt::format("{} with {} failed: {}", doing, python,
                                         why.empty() ? "exit status " + std::to_string(r.status) : why));
    }
}

}  // namespace iblab
