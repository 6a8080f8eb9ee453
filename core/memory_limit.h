// Refusing work that would need more memory than the machine has, before allocating it.
#pragma once

#include <cstddef>
#include <string>

namespace iblab {

/// The machine's physical memory in bytes.
size_t physical_memory_bytes();

/// The most memory an input may need: the machine's physical memory, or less where the
/// environment says IBLAB_MEMORY_LIMIT_MB (a shared node's share; the fuzzers' 256). Throws
/// iblab::error if that is not a number of at least 1.
size_t memory_limit_bytes();

/// Throws iblab::error naming `file` when `bytes` (an estimate of what `what` needs) exceed
/// memory_limit_bytes().
void check_memory(const std::string& file, const std::string& what, double bytes);

}  // namespace iblab
