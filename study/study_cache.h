// Reading and writing the study's cached references (a folder per cache key).
#pragma once

#include <optional>
#include <string>

#include "study/study_reference.h"

namespace iblab {

/// The reference in `folder` (without its average and cache fields), or empty when there is none
/// of this program version and renderer build, or it is damaged (with a warning).
std::optional<study_reference> read_cached_reference(const std::string& folder);

/// Writes the reference to `folder` through a temporary folder renamed at the end; a failure is a
/// warning (the study goes on without a cache).
void write_cached_reference(const std::string& folder, const study_reference& reference);

}  // namespace iblab
