// Running tools/cycles_reference.py in Blender, for bench_cycles and the script's own tests
// (tests/test_cycles_reference.cpp): where Blender is, and the run that renders a card.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "core/process.h"

namespace iblab::bench {

/// BLENDER, or the first executable `blender` on PATH; empty if neither.
inline std::string find_blender() {
    if (const char* b = std::getenv("BLENDER")) return access(b, X_OK) == 0 ? b : "";
    return find_program("blender");
}

/// Renders `card` with the script in Blender, headless, to its end: `arguments` are the script's
/// own, its output and Blender's go to `log`. The exit status.
inline int run_cycles_reference(const std::string& blender, const std::string& card,
                                const std::vector<std::string>& arguments, const std::string& log) {
    std::vector<std::string> argv = {blender,
                                     "-b",
                                     "--factory-startup",
                                     "--python-exit-code",
                                     "1",
                                     "-P",
                                     std::string(IBLAB_SOURCE_DIR) + "/tools/cycles_reference.py",
                                     "--",
                                     card};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    return run_process({.argv = argv, .out = to_file(log), .err = to_stdout()}).status;
}

}  // namespace iblab::bench
