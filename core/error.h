// One error type for everything a user can get wrong (files, options), and a CHECK for
// invariants that only a bug can break.
#pragma once

#include <stdexcept>
#include <string>

namespace iblab {

/// A problem with the user's input: the CLI prints `what()` as one line and exits non-zero.
struct error : std::runtime_error {
    error(const std::string& file, const std::string& problem)
        : std::runtime_error(file.empty() ? problem : file + ": " + problem) {}
};

[[noreturn]] void check_failed(const char* condition, const char* file, int line);

}  // namespace iblab

#define IBLAB_CHECK(condition) ((condition) ? (void)0 : ::iblab::check_failed(#condition, __FILE__, __LINE__))

namespace iblab {
/// Prints one warning line on stderr ("iblab: warning: ...").
void warn(const std::string& message);
}  // namespace iblab
