// The reference irradiance map (HDRShop's "diffuse convolution"): for each output texel's normal,
// E(n) = integral of L(w) max(0, w.n) dw, summed over every source texel with its exact solid
// angle. Brute force, and the oracle the 9-term approximation is held against.
#pragma once

#include "scene/envmap.h"

namespace iblab {

/// A lat-long map of width x height holding E at each texel centre's direction as the bilinear
/// lookup places it (CONVENTIONS.md section 2: theta = pi (j + 0.5) / H, phi = 2 pi ((i + 0.5) /
/// W - 0.5); world frame: the source's rotation applied, the result unrotated). Multi-threaded.
envmap convolve_irradiance(const envmap& source, int width, int height);

/// E(n) for one normal, by the same sum.
vec3 convolved_irradiance(const envmap& source, vec3 n);

/// The same sum as a plain loop over the source texels, one normal at a time: the oracle that
/// the fast version (row skipping, SIMD lanes) is held to.
vec3 convolved_irradiance_reference(const envmap& source, vec3 n);

}  // namespace iblab
