// Importance sampling of an environment map: a piecewise-constant distribution over texels,
// each weighted by its radiance times its exact solid angle, drawn by a continuous warp of the
// unit square (marginal and conditional inverse CDFs over the texel grid) that keeps the
// sampler's stratification. The pdf of a direction is the texel's probability over the texel's
// solid-angle density, so sampling and lookup agree texel for texel.
#pragma once

#include <optional>
#include <vector>

#include "renderer/envmap.h"
#include "renderer/huge_pages.h"
#include "renderer/sampling.h"

namespace iblab {

class env_sampler {
  public:
    explicit env_sampler(const envmap& env);

    struct sample_result {
        vec3 wi;  // world direction towards the environment
        vec3 radiance;
        float pdf;  // solid angle
    };
    /// u picks the texel (u.y the row, u.x the column within it) and, by what is left of it
    /// inside the texel's CDF steps, the direction within the texel. Empty when the map is
    /// black, or for the rare point outside an angular map's disk.
    std::optional<sample_result> sample(vec2 u) const;
    float pdf(vec3 world_dir) const;
    bool empty() const { return table_.total() <= 0; }

    /// Radiance from a direction and the pdf of sampling it, from one texel lookup.
    struct lookup_result {
        vec3 radiance;
        float pdf;
    };
    lookup_result lookup(vec3 world_dir) const;

    /// The texel of a direction, found ahead of need: locate() starts loading its entry, so
    /// that a lookup after traversal finds it in cache.
    struct located {
        int texel;
        vec3 map_dir;
    };
    located locate(vec3 world_dir) const;
    lookup_result lookup(const located& where) const;

    /// Starts loading the CDF entries and the texel entry that sample(u) reads, so that a caller
    /// can overlap the memory latency of a large map with other work.
    void prefetch_sampled_texel(vec2 u) const { prefetch(&texels_[size_t(table_.prefetch_cdf(u))]); }

  private:
    float jacobian(int texel, vec3 map_dir) const;
    std::optional<vec3> point_in_texel(int texel, vec2 u) const;
    /// Whether point u of the texel surely looks up the texel itself, so that sample() may skip
    /// checking it.
    bool well_inside(int texel, vec2 u) const;

    // A texel's radiance and probability side by side, so that a lookup reads 16 bytes.
    struct texel_entry {
        vec3 radiance;
        float probability;
    };

    const envmap* env_;
    grid_distribution table_;  // picks the texel
    std::vector<texel_entry, huge_page_allocator<texel_entry>> texels_;
    // lat-long only: every texel of a row has the same solid angle; the rows' bounding cos(theta)
    std::vector<float> row_solid_angle_, row_cos_theta_;
    std::vector<bool> row_well_inside_;  // rows tall enough in cos(theta) for well_inside()
};

}  // namespace iblab
