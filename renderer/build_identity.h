// What the ground truth was rendered by: a hash of the renderer's own sources (core/, scene/,
// renderer/) and of the compiler and flags they were built with, computed at build time. Two
// builds with the same identity render the same pixels for a seed; a cached reference of another
// identity is not reused (study/study_cache.cpp).
#pragma once

#include <string_view>

namespace iblab {

/// 16 hex digits.
std::string_view renderer_build_identity();

}  // namespace iblab
