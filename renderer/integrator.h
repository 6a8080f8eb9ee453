// The two ground-truth integrators. `path`: full global illumination. `direct`: the lecture's
// shading integral with visibility and no interreflection: a diffuse or glossy point gets light
// only straight from the environment and the punctual lights; mirror and glass chains are
// followed exactly until such a point or the environment.
#pragma once

#include <cstdint>
#include <span>

#include "core/enum_names.h"
#include "renderer/bsdf.h"
#include "renderer/bvh.h"
#include "renderer/env_sampling.h"
#include "renderer/rng.h"
#include "scene/scene.h"

namespace iblab {

enum class integrator_type { path, direct };
inline constexpr std::array integrator_type_names = {"path", "direct"};
template <>
inline constexpr auto& enum_names<integrator_type> = integrator_type_names;

/// How light from the environment reaches a diffuse or glossy point: `mis`, an environment
/// sample and the BSDF's own direction combined by the power heuristic; `bsdf`, the BSDF's
/// direction alone (no environment importance sampling); `env`, the environment sample alone.
/// All three are unbiased; punctual lights are always sampled, and the first-hit layers keep MIS.
enum class light_sampling { mis, bsdf, env };
inline constexpr std::array light_sampling_names = {"mis", "bsdf", "env"};
template <>
inline constexpr auto& enum_names<light_sampling> = light_sampling_names;

struct trace_options {
    integrator_type integrator = integrator_type::path;
    int max_depth = 64;  // scattering events per path
    light_sampling light = light_sampling::mis;
    float ao_distance = INFINITY;
    bool ao = false, irradiance = false, visible_irradiance = false;  // first-hit estimates wanted
};

/// What one camera sample sees at its first hit (zero for the background).
struct first_hit {
    bool hit = false;
    vec3 albedo, normal;
    float depth = 0;                      // distance from the camera centre, metres
    int gltf_mesh = -1, material = -1;    // what was hit: glTF mesh and material indices
    float ao = 0;                         // one cosine-weighted visibility sample
    vec3 irradiance, visible_irradiance;  // one-sample MIS estimates of E(n), integral of V L cos
};

struct sample_result {
    vec3 radiance;
    first_hit first;
    uint32_t rays = 0;
};

struct render_context {
    const scene& s;
    const bvh& accel;
    const env_sampler& env;
};

/// Radiance along a camera ray. `aov_sampler` feeds the first-hit estimates, so that asking
/// for extra layers leaves the beauty image unchanged.
sample_result trace_sample(const render_context& ctx, const trace_options& options, const ray& camera_ray,
                           sampler& beauty_sampler, sampler& aov_sampler);

/// A camera ray with the two sample streams of its (pixel, sample index).
struct camera_sample {
    ray r;
    sampler* beauty;
    sampler* aov;  // may be the same as beauty when no first-hit layer is wanted
};

/// trace_sample for up to bvh::packet_size camera samples at once, their paths advancing
/// together so that each bounce's rays are traced as one packet: the same results, bit for bit.
void trace_samples(const render_context& ctx, const trace_options& options,
                   std::span<const camera_sample> samples, std::span<sample_result> results);

/// Russian roulette's survival probability for a path of this throughput, of which `compression`
/// is radiance's compression across the refractions it took (bsdf_sample::compression): the
/// square root of the rest (as Cycles), so that paths are cut later than in proportion to it, and
/// never a path whose throughput is 1 or more. Not from the whole throughput: inside glass it is
/// (n1 / n2)^2 = 0.44 of what it is outside, which the way out undoes, and the roulette cut a
/// third of the paths inside every glass object (survival sqrt(0.44) = 0.67): glass_bunny `path`
/// was 1.8x noisier per sample on the bunny, 1.2x on the floor (160x120, 64 spp, 6 seeds).
float roulette_survival(vec3 throughput, float compression);

/// The hit point as the BSDF sees it; normals face wo except for a dielectric.
surface make_surface(const scene& s, const hit& h, vec3 wo);

/// A ray leaving p towards dir, its origin offset along the geometric normal to dir's side by
/// an amount that scales with |p|.
ray spawn_ray(vec3 p, vec3 ng, vec3 dir, float tmax = INFINITY);

}  // namespace iblab
