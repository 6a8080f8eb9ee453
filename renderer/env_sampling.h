// Importance sampling of an environment map: a piecewise-constant distribution over texels,
// each weighted by its radiance times its exact solid angle, drawn by a hierarchical warp of
// the unit square over the texel grid (grid_distribution) that keeps the sampler's
// stratification. The pdf of a direction is the texel's probability over the texel's
// solid-angle density, so sampling and lookup agree texel for texel.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "core/huge_pages.h"
#include "renderer/sampling.h"
#include "scene/envmap.h"

namespace iblab {

class env_sampler {
  public:
    explicit env_sampler(const envmap& env);

    struct sample_result {
        vec3 wi;  // world direction towards the environment
        vec3 radiance;
        float pdf;  // solid angle
    };
    /// u picks the texel (grid_distribution's warp) and, by what is left of it inside the
    /// texel's rectangle of the unit square, the direction within the texel. Empty when the map
    /// is black, or for the rare point outside an angular map's disk.
    std::optional<sample_result> sample(vec2 u) const { return finish_sample(begin_sample(u)); }
    /// The same in two steps, so that a caller can overlap the memory latency of a large map's
    /// table with other work: begin_sample walks the part of the table that stays in cache and
    /// starts loading the rest (the last line of the table it reads, and the texels that line
    /// chooses among), finish_sample finishes.
    struct begun_sample {
        vec2 u;
        grid_distribution::walk walk;
    };
    begun_sample begin_sample(vec2 u) const;
    /// begin_sample for several points at once, their walks down the table in step so that
    /// their loads overlap (grid_distribution::begin_samples): a packet's samples are begun so.
    void begin_samples(std::span<const vec2> u, std::span<begun_sample> begun) const;
    std::optional<sample_result> finish_sample(const begun_sample& begun) const;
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
        size_t entry;  // the texel's place in texels_
        vec3 map_dir;
    };
    located locate(vec3 world_dir) const;
    lookup_result lookup(const located& where) const;

  private:
    float jacobian(int texel, vec3 map_dir) const;
    std::optional<vec3> point_in_texel(int texel, vec2 u) const;
    /// Whether point u of the texel surely looks up the texel itself, so that sample() may skip
    /// checking it.
    bool well_inside(int texel, vec2 u) const;

    // A texel's radiance and probability side by side, so that a lookup reads 16 bytes; kept in
    // the table's walk order, so that the texels a sample's last line chooses among are side
    // by side.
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
