#include "core/memory_limit.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace iblab {

size_t physical_memory_bytes() {
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? size_t(pages) * size_t(page) : size_t(1) << 34;
}

size_t memory_limit_bytes() {
    const char* limit = std::getenv("IBLAB_MEMORY_LIMIT_MB");
    if (!limit || !*limit) return physical_memory_bytes();
    char* end = nullptr;
    double mib = std::strtod(limit, &end);
    if (*end != '\0' || !(mib >= 1) || !std::isfinite(mib))
        throw error("IBLAB_MEMORY_LIMIT_MB",
                    fmt::format("must be a number of MiB of at least 1, not '{}'", limit));
    return std::min(physical_memory_bytes(), size_t(mib * double(1 << 20)));
}

namespace {

std::string memory_size(double bytes) {
    return bytes >= double(1 << 30) ? fmt::format("{:.1f} GiB", bytes / double(1 << 30))
                                    : fmt::format("{:.0f} MiB", bytes / double(1 << 20));
}

}  // namespace

void check_memory(const std::string& file, const std::string& what, double bytes) {
    double have = double(memory_limit_bytes());
    if (!(bytes <= have))
        throw error(file, fmt::format("{} would need {} of memory, more than {} {}", what, memory_size(bytes),
                                      have < double(physical_memory_bytes()) ? "IBLAB_MEMORY_LIMIT_MB's"
                                                                             : "the machine's",
                                      memory_size(have)));
}

}  // namespace iblab
