#include "core/error.h"

#include <fmt/core.h>

#include <cstdlib>

namespace iblab {

void check_failed(const char* condition, const char* file, int line) {
    fmt::print(stderr, "iblab: internal error: CHECK({}) failed at {}:{}\n", condition, file, line);
    std::abort();
}

}  // namespace iblab

namespace iblab {
void warn(const std::string& message) {
    fmt::print(stderr, "iblab: warning: {}\n", message);
}
}  // namespace iblab
