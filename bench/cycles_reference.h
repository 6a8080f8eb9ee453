// Running tools/cycles_reference.py in Blender, for bench_cycles and the script's own tests
// (tests/test_cycles_reference.cpp): where Blender is, and the command line that renders a card.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <string>

namespace iblab::bench {

/// s in single quotes for the shell.
inline std::string shell_quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// BLENDER, or the first executable `blender` on PATH; empty if neither.
inline std::string find_blender() {
    if (const char* b = getenv("BLENDER")) return access(b, X_OK) == 0 ? b : "";
    std::stringstream path(getenv("PATH") ? getenv("PATH") : "");
    for (std::string dir; std::getline(path, dir, ':');) {
        std::string candidate = dir + "/blender";
        if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return "";
}

/// The shell command that renders `card` with the script in Blender, headless: `arguments` are
/// the script's own (already quoted where they need it), its output and Blender's go to `log`.
inline std::string cycles_reference_command(const std::string& blender, const std::string& card,
                                            const std::string& arguments, const std::string& log) {
    return shell_quoted(blender) + " -b --factory-startup --python-exit-code 1 -P " +
           shell_quoted(std::string(IBLAB_SOURCE_DIR) + "/tools/cycles_reference.py") + " -- " +
           shell_quoted(card) + " " + arguments + " > " + shell_quoted(log) + " 2>&1";
}

}  // namespace iblab::bench
