// Environment lookups as a GPU filters them: bilinear, seamless across cube faces and the
// lat-long u = 0/1 line, clamped at the lat-long poles and the angular map's edge. (The ground
// truth reads the nearest texel; the difference is part of an approximation's error.)
#pragma once

#include "scene/envmap.h"

namespace iblab {

/// The world direction of a lat-long texel's centre, where the bilinear lookup places the
/// texel's value (CONVENTIONS.md section 2): theta = pi (j + 0.5) / H, phi = 2 pi ((i + 0.5) / W
/// - 0.5). Maps of precomputed values (irradiance, glossy prefiltered) are evaluated there.
vec3 latlong_texel_centre(const envmap& env, int texel);

/// Radiance from a world direction, bilinearly filtered.
vec3 sample_bilinear(const envmap& env, vec3 world_dir);

}  // namespace iblab
