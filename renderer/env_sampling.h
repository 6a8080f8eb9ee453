// Importance sampling of an environment map: a piecewise-constant distribution over texels,
// each weighted by its radiance times its exact solid angle. The pdf of a direction is the
// texel's probability over the texel's solid-angle density, so sampling and lookup agree
// texel for texel.
#pragma once

#include <optional>
#include <vector>

#include "renderer/envmap.h"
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
    /// Empty when the map is black, or for the rare point outside an angular map's disk.
    std::optional<sample_result> sample(vec2 u) const;
    float pdf(vec3 world_dir) const;
    bool empty() const { return distribution_.total() <= 0; }

private:
    float jacobian(int texel, vec3 map_dir) const;

    const envmap* env_;
    distribution_1d distribution_;
    std::vector<float> row_solid_angle_;  // lat-long only: every texel of a row has the same
};

}  // namespace iblab
