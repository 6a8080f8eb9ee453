// "Blur the environment map less heavily": a map prefiltered with the glossy lobe of
// CONVENTIONS.md section 4 (GGX, alpha = roughness^2) at one roughness, looked up with the
// reflection vector. The split-sum assumption n = v = r makes the lobe a function of r alone:
// each direction l is weighted by D(h) (n.l), h halfway between r and l, normalized (Karis 2013).
#pragma once

#include "scene/envmap.h"

namespace iblab {

/// A lat-long map of width x height, each texel the lobe's weighted mean at the texel's centre
/// as the bilinear lookup places it (CONVENTIONS.md section 2); the source is first box-reduced
/// to at most 256 x 128 texels' worth of directions (the lobe of any alpha worth prefiltering is
/// wider than that).
envmap prefilter_glossy(const envmap& source, float alpha, int width = 128, int height = 64);

/// The source reduced as prefilter_glossy reduces it.
envmap glossy_prefilter_source(const envmap& source);

/// One texel's value, for reflection direction r, from a (reduced) source: a plain loop over its
/// texels with the lobe evaluated through ggx_d, the oracle the fast map is held to.
vec3 prefiltered_radiance_reference(const envmap& reduced, float alpha, vec3 r);

}  // namespace iblab
