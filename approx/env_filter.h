// Environment lookups as a GPU filters them: bilinear, seamless across cube faces and the
// lat-long u = 0/1 line, clamped at the lat-long poles and the angular map's edge. (The ground
// truth reads the nearest texel; the difference is part of an approximation's error.)
#pragma once

#include "renderer/envmap.h"

namespace iblab {

/// Radiance from a world direction, bilinearly filtered.
vec3 sample_bilinear(const envmap& env, vec3 world_dir);

}  // namespace iblab
