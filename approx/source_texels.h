// A source map's non-black texels as arrays that the brute-force filters (the irradiance
// convolution, the glossy prefilter) stream through in SIMD lanes: each texel's world direction
// (its centre in the map's own parametrization: for a lat-long map the midpoint in cos(theta),
// which halves its solid angle), radiance and exact solid angle, grouped by source row.
#pragma once

#include <vector>

#include "scene/envmap.h"

namespace iblab {

struct source_texels {
    static constexpr size_t lanes = 16;  // each group is padded with zero weights to whole lanes
    std::vector<float> x, y, z, r, g, b, solid_angle;
    struct group {
        size_t begin, end;
        float y_min, y_max, radius_max;
    };
    std::vector<group> groups;

    /// keep_black: also the black texels (a normalized filter counts their weight).
    source_texels(const envmap& env, bool keep_black);

    /// A bound on w.n over the group's directions (plus round-off): where it is below zero every
    /// direction of the group is below the horizon of n, and a filter of w.n > 0 may skip it.
    static float bound(const group& gr, vec3 n) {
        float horizontal = std::sqrt(n.x * n.x + n.z * n.z);
        return std::max(gr.y_min * n.y, gr.y_max * n.y) + gr.radius_max * horizontal;
    }
};

/// The point a source texel is summed at (world frame), as source_texels places it.
std::optional<vec3> source_texel_point(const envmap& env, int texel);

}  // namespace iblab
