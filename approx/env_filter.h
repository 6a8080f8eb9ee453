// Environment lookups as a GPU filters them: bilinear, seamless across cube faces and the
// lat-long u = 0/1 line, clamped at the lat-long poles and the angular map's edge; and over a
// pixel's footprint from a mip chain, trilinear or anisotropic, as a GPU's sampler does with the
// derivatives of the lookup direction. (The ground truth reads the nearest texel and averages
// the pixel's footprint by its samples; the difference is part of an approximation's error.)
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "core/enum_names.h"
#include "scene/envmap.h"

namespace iblab {

/// bilinear: one bilinear fetch of the full-size map; trilinear: the mip level of the footprint's
/// longer axis, between two levels; anisotropic: up to max_anisotropy trilinear probes along the
/// longer axis, the level of its length over their count (EXT_texture_filter_anisotropic).
enum class lookup_filter { bilinear, trilinear, anisotropic };
inline constexpr std::array lookup_filter_names = {"bilinear", "trilinear", "anisotropic"};
template <>
inline constexpr auto& enum_names<lookup_filter> = lookup_filter_names;

struct lookup_settings {
    lookup_filter filter = lookup_filter::bilinear;
    int max_anisotropy = 16;  // what GPUs offer
    // added to the level, as GL_TEXTURE_LOD_BIAS; 0 as GPUs default. A level's texel (a box of
    // 2^l) read bilinearly (a tent of 2^l either side) blurs with the variance of a box sqrt(3)
    // times the footprint: matched_lod_bias takes that back.
    float lod_bias = 0;
};
inline const float matched_lod_bias = -0.5f * std::log2(3.0f);

/// How a world direction changes across the film: its derivatives per step in x and in y.
struct direction_differential {
    vec3 dx, dy;
};

/// The world direction of a lat-long texel's centre, where the bilinear lookup places the
/// texel's value (CONVENTIONS.md section 2): theta = pi (j + 0.5) / H, phi = 2 pi ((i + 0.5) / W
/// - 0.5). Maps of precomputed values (irradiance, glossy prefiltered) are evaluated there.
vec3 latlong_texel_centre(const envmap& env, int texel);

/// Radiance from a world direction, bilinearly filtered.
vec3 sample_bilinear(const envmap& env, vec3 world_dir);

/// The map's mip chain below its full size: each level half the one above (sides of at least 1;
/// each cube face on its own), a texel the mean of the 2 x 2 above it, down to one texel.
std::vector<envmap> coarser_mip_levels(const envmap& env);

/// A change of a unit world direction as a vector in the full-size map's texels (x across, y down
/// the image or the cube face the direction falls in).
vec2 texel_footprint(const envmap& env, vec3 world_dir, vec3 world_change);

/// Radiance from a world direction filtered over the footprint its differentials span. `coarser`
/// is coarser_mip_levels(env) (unread for bilinear). `probes`, where given, gets the number of
/// trilinear probes taken (bilinear: 1).
vec3 sample_filtered(const envmap& env, const std::vector<envmap>& coarser, vec3 world_dir,
                     const direction_differential& d, const lookup_settings& lookup, int* probes = nullptr);

}  // namespace iblab
