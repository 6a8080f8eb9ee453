// The reference irradiance map (HDRShop's "diffuse convolution"): for each output texel's normal,
// E(n) = integral of L(w) max(0, w.n) dw, summed over every source texel with its exact solid
// angle. Brute force, and the oracle the 9-term approximation is held against.
#pragma once

#include "renderer/envmap.h"

namespace iblab {

/// A lat-long map of width x height holding E at each texel centre's direction (world frame:
/// the source's rotation applied, the result unrotated). Multi-threaded.
envmap convolve_irradiance(const envmap& source, int width, int height);

/// E(n) for one normal, by the same sum.
vec3 convolved_irradiance(const envmap& source, vec3 n);

}  // namespace iblab
