// Importance sampling of an environment map: a piecewise-constant distribution over texels,
// each weighted by its radiance times its exact solid angle. The pdf of a direction is the
// texel's probability over the texel's solid-angle density, so sampling and lookup agree
// texel for texel.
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
    /// u_texel picks the texel (as alias_table::sample does), u_point the direction within it.
    /// Empty when the map is black, or for the rare point outside an angular map's disk.
    std::optional<sample_result> sample(vec2 u_texel, vec2 u_point) const;
    float pdf(vec3 world_dir) const;
    bool empty() const { return total_ <= 0; }

    /// Radiance from a direction and the pdf of sampling it, from one texel lookup.
    struct lookup_result {
        vec3 radiance;
        float pdf;
    };
    lookup_result lookup(vec3 world_dir) const;

    /// Starts loading what sample(u_texel, ...) will read, so that a caller can overlap the
    /// memory latency of a large map with ray traversal.
    void prefetch_sample(vec2 u_texel) const { __builtin_prefetch(&entries_[slot(u_texel)]); }
    void prefetch_lookup(vec3 world_dir) const;

private:
    float jacobian(int texel, vec3 map_dir) const;
    size_t slot(vec2 u_texel) const { return size_t(u_texel.x * float(entries_.size())); }

    // One cache line per texel: its radiance and probability, and its alias-table slot
    // (alias_table's layout, merged so that a sample usually touches a single line).
    struct alignas(32) texel_entry {
        vec3 radiance;
        float probability;
        float threshold;
        uint32_t alias;
    };

    const envmap* env_;
    double total_ = 0;
    std::vector<texel_entry, huge_page_allocator<texel_entry>> entries_;  // power-of-two count;
                                                                          // padding slots have no texel
    std::vector<float> row_solid_angle_;  // lat-long only: every texel of a row has the same
};

}  // namespace iblab
