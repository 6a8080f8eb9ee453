// Rendering a scene: whole passes of one sample per pixel over tiles on every core, with the
// beauty image, the extra layers and what it measured.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/image.h"
#include "renderer/integrator.h"
#include "renderer/render_state.h"

namespace iblab {

enum class aov_kind {
    albedo,
    normal,
    depth,
    ao,
    irradiance,
    visible_irradiance,
    variance,
    mesh_id,
    material_id
};
inline constexpr std::array aov_kind_names = {"albedo",   "normal",     "depth",
                                              "ao",       "irradiance", "visible_irradiance",
                                              "variance", "mesh_id",    "material_id"};
template <>
inline constexpr auto& enum_names<aov_kind> = aov_kind_names;

/// The id layers' values besides the indices: every sample missed (background), or the samples
/// of the pixel hit different meshes or materials (an edge).
constexpr float id_background = -1, id_mixed = -2;

/// 1 for depth, ao and the ids; 3 for the others.
int aov_channels(aov_kind kind);
/// Parses a comma-separated list of layer names; throws iblab::error naming a wrong one.
std::vector<aov_kind> parse_aovs(const std::string& list);

struct render_options {
    integrator_type integrator = integrator_type::path;
    // the beauty's strategy for environment light
    light_sampling light = light_sampling::mis;
    int spp = 64;            // samples per pixel (the most, with a time budget)
    double time_budget = 0;  // seconds; 0: none. Only whole passes are rendered.
    int threads = 0;         // 0: every core
    int max_depth = 64;
    float ao_distance = INFINITY;
    uint64_t seed = 0;
    // only the sample indices [sample_begin, sample_end) of the spp stream; sample_end < 0: spp
    int sample_begin = 0, sample_end = -1;
    std::vector<aov_kind> aovs;
    bool quiet = false;  // no progress line
};

/// What a caller may add to a render: a state to continue, a call after every whole pass (to
/// write checkpoints), and a flag that stops it after the pass in flight.
struct render_hooks {
    const render_state* resume = nullptr;
    std::function<void(const render_state&)> after_pass;
    const std::atomic<bool>* stop = nullptr;
    std::string identity;  // what is rendered, kept in the state (render_command's JSON)
};

struct render_result {
    render_state state;  // the sums the images come from
    image beauty;        // RGB, the mean over samples
    std::vector<std::pair<aov_kind, image>> layers;
    int spp = 0;
    double seconds = 0;        // the whole render
    double setup_seconds = 0;  // of which: before the first pass (environment sampler, buffers)
    uint64_t rays = 0;
    uint64_t nonfinite_samples = 0;  // dropped; a bug if ever non-zero
};

render_result render(const scene& s, const bvh& accel, const render_options& options,
                     const render_hooks& hooks = {});

/// The images of accumulated sums: the beauty (mean), each layer, the variance of the mean.
render_result result_from_state(render_state state);

/// An estimate of the memory a render of this film needs: the per-pixel sums and the images.
double render_memory_bytes(int width, int height, const render_options& options);

/// The number of a pixel's sample stream, y * width + x: what pixel_sampler and sampler::make_batch
/// take.
inline uint64_t pixel_stream(int x, int y, int width) {
    return uint64_t(y) * uint64_t(width) + uint64_t(x);
}

/// The sampler of a (pixel, sample index).
inline sampler pixel_sampler(uint64_t seed, int x, int y, int width, uint32_t sample_index) {
    return sampler(seed, pixel_stream(x, y, width), sample_index);
}

/// The film point of a pixel: the first draw of its sampler. What every renderer of the project
/// uses, so that the ground truth and the approximations trace the same camera rays.
inline vec2 film_sample(sampler& pixel, int x, int y) {
    vec2 u = pixel.next2d();
    return {float(x) + u.x, float(y) + u.y};
}

/// The camera ray through a pixel's film sample (drawn from `pixel`); tan_half_fov is
/// tan(camera.yfov / 2), computed once by the caller.
inline ray camera_ray(const scene& s, sampler& pixel, int x, int y, float tan_half_fov) {
    vec2 film = film_sample(pixel, x, y);
    return {s.camera.position, camera_direction(s.camera, s.film, film.x, film.y, tan_half_fov)};
}

}  // namespace iblab
