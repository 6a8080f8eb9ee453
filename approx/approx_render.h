// The scene as a real-time renderer of the lecture draws it: the ground truth's camera rays
// (same pixel, same sample positions; a GPU's grid of samples where lookups are filtered), then
// per material its image-based-lighting trick: Lambertian as albedo / pi * AO * E(n), mirror by
// reflection mapping, glass by env-map refraction mixed with reflection by Fresnel (Schlick or
// exact, one eta per channel for dispersion), glossy metal from a prefiltered map, the background
// from the environment. Beyond the lecture, the rungs engines climb: lookups filtered over the
// pixel's footprint, local reflection probes, refraction through the object's back faces, and
// reflections and refractions traced one bounce through the scene.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "approx/dominant_light.h"
#include "approx/env_filter.h"
#include "approx/reflection_probe.h"
#include "approx/sh9.h"
#include "core/enum_names.h"
#include "core/image.h"
#include "renderer/bvh.h"

namespace iblab {

enum class irradiance_source { sh9, map, exact };  // exact: the full convolution at each normal (slow)
inline constexpr std::array irradiance_source_names = {"sh9", "map", "exact"};
template <>
inline constexpr auto& enum_names<irradiance_source> = irradiance_source_names;
enum class ao_source { vertex, pixel, none };
inline constexpr std::array ao_source_names = {"vertex", "pixel", "none"};
template <>
inline constexpr auto& enum_names<ao_source> = ao_source_names;
enum class fresnel_model { schlick, exact };
inline constexpr std::array fresnel_model_names = {"schlick", "exact"};
template <>
inline constexpr auto& enum_names<fresnel_model> = fresnel_model_names;
enum class shading_style { lecture, toon };
inline constexpr std::array shading_style_names = {"lecture", "toon"};
template <>
inline constexpr auto& enum_names<shading_style> = shading_style_names;
/// Lambertian surfaces: AO times irradiance alone, or the lecture's "AO + reflect": that plus the
/// reflection map weighted by the Fresnel ratio (the material's IOR, 1.5 by default: glTF's
/// dielectric specular, 0.04 at normal incidence).
enum class lambertian_shading { diffuse, ao_reflect };
inline constexpr std::array lambertian_shading_names = {"diffuse", "ao+reflect"};
template <>
inline constexpr auto& enum_names<lambertian_shading> = lambertian_shading_names;
/// Where the reflection and refraction vectors and the Fresnel ratio are computed: per pixel,
/// or at the vertices and interpolated across the triangle, as the lecture's vertex shader does.
enum class evaluation { pixel, vertex };
inline constexpr std::array evaluation_names = {"pixel", "vertex"};
template <>
inline constexpr auto& enum_names<evaluation> = evaluation_names;

/// What the reflected and refracted vectors of mirror, glossy and glass surfaces (and of
/// "ao+reflect") read. environment: the lecture's lookups of the map at infinity. object: the
/// refracted ray traced through the glass object's own back faces (Wyman 2005: what a back-face
/// depth pass gives), refracting out or totally internally reflected up to max_glass_segments,
/// then the map; reflections from the map. scene: hybrid ray tracing, one bounce: the reflected
/// and refracted rays traced against the scene, a surface hit shaded by its own approximations
/// with map lookups alone, an escape by the map (glossy surfaces' by their prefiltered map); glass
/// followed through the scene's glass as for object.
enum class secondary_rays { environment, object, scene };
inline constexpr std::array secondary_rays_names = {"environment", "object", "scene"};
template <>
inline constexpr auto& enum_names<secondary_rays> = secondary_rays_names;

/// The toon shader's three 1D ramps over [0, 1]: of n.v (the edge), of n.L (diffuse) and of
/// (n.h)^shininess (specular); the colour is edge * (base colour * diffuse + specular).
struct toon_ramps {
    std::vector<float> edge{0, 1, 1, 1, 1, 1, 1, 1, 1, 1};  // dark below n.v = 0.1: the outline
    std::vector<float> diffuse{0.25f, 0.25f, 0.25f, 0.6f, 0.6f, 0.6f, 1, 1, 1, 1};
    std::vector<float> specular{0, 0, 0, 0, 0, 0, 0, 0, 1, 1};
    float shininess = 32;
};

/// A ramp's value at t in [0, 1] (piecewise constant, clamped).
float ramp(const std::vector<float>& values, float t);

/// A ramp from an image file: its middle row's first channel, left to right. Throws iblab::error.
std::vector<float> load_ramp(const std::string& path);

struct approx_options {
    irradiance_source irradiance = irradiance_source::sh9;
    sh_window window = sh_window::none;  // against the 9 terms' ringing
    ao_source ao = ao_source::vertex;
    fresnel_model fresnel = fresnel_model::schlick;
    float fresnel_power = 5;
    std::optional<float> eta;  // n1 / n2 entering the glass; default 1 / the material's IOR
    std::optional<vec3> etas;  // one per channel; default from the material's Abbe number
    int spp = 1;
    uint64_t seed = 0;
    int ao_rays = 256;
    // GTAO's multi-bounce correction of Lambertian AO (approx/ao_multibounce.h, Jimenez et al. 2016),
    // per channel of the albedo: the light interreflection returns into occluded places
    bool ao_multibounce = false;
    shading_style style = shading_style::lecture;
    lambertian_shading shading = lambertian_shading::diffuse;
    evaluation eval = evaluation::pixel;
    // every environment lookup (background, reflection, refraction, glossy and irradiance maps):
    // bilinear at the ground truth's camera rays, or, as a GPU supersamples, at the centres of a
    // k x k grid over the pixel (spp = k^2) filtered over each one's cell from mip-mapped maps
    lookup_settings lookup;
    secondary_rays secondary = secondary_rays::environment;
    // local reflection probes for mirror, glossy and glass meshes, read where their lookups would
    // read the map at infinity (not with secondary = scene, whose rays see the scene itself)
    probe_settings probes;
    // Lambertian surfaces: the map's dominant light (dominant_light.h) cut out and lit with a
    // ray-traced shadow (the ideal shadow map), and so the scene's punctual lights; the rest of the
    // map through the irradiance trick
    bool traced_lights = false;
    int max_glass_segments = 8;  // inside glass (object, scene): then the map along the last direction
    toon_ramps toon;
};

struct approx_result {
    image beauty;
    // precomputations apart from the per-frame shading, seconds
    double seconds_sh_projection = 0, seconds_convolution = 0, seconds_ao_bake = 0,
           seconds_glossy_prefilter = 0, seconds_mip_chains = 0, seconds_probes = 0;
    double seconds_shading = 0;
};

/// What the lecture's vertex (or pixel) shader computes for the environment lookups: the
/// reflection vector, one refraction vector and one Fresnel ratio per channel.
struct shading_vectors {
    vec3 reflected;
    std::array<vec3, 3> refracted;  // GLSL's zero vector under total internal reflection
    vec3 fresnel;
};

/// A mesh's local probe: where it stands, its cube map, the map prefiltered for the mesh's glossy
/// lobe (a glossy mesh), their mip chains where lookups are filtered, and the map's 9-term SH (a
/// Lambertian mesh).
struct local_probe {
    probe_geometry geometry;
    envmap map, glossy;
    std::vector<envmap> mips, glossy_mips;
    sh9 light;
    std::array<float, 3> window{1, 1, 1};
};

/// What the per-frame shading reads, computed once for a scene: it depends on the options'
/// irradiance, window, AO, style and seed, not on eta, etas, fresnel or fresnel_power.
struct approx_precomputation {
    sh9 light;  // of the map, or with traced lights of what is left when its dominant light is cut out
    std::array<float, 3> window{1, 1, 1};
    dominant_light sun;  // traced lights: the map's, if it has one
    envmap rest;         // ... and the map without it (empty: the map is lit whole)
    vec3 toon_light;     // towards the key light
    envmap irradiance_map;
    std::vector<std::vector<float>> vertex_ao;  // per mesh
    std::map<float, envmap> glossy;             // per alpha
    // coarser_mip_levels of the environment and of the maps above, for filtered lookups
    std::vector<envmap> env_mips, irradiance_mips;
    std::map<float, std::vector<envmap>> glossy_mips;
    // a probe per mirror, glossy and glass mesh (probes.projection != none) and per Lambertian one
    // (probes.diffuse), by mesh index
    std::map<int, local_probe> probes;
    // secondary = object: each glass mesh alone, by mesh index (its hits are mesh 0)
    std::map<int, std::shared_ptr<const bvh>> own_object;
    double seconds_sh_projection = 0, seconds_convolution = 0, seconds_ao_bake = 0,
           seconds_glossy_prefilter = 0, seconds_mip_chains = 0, seconds_probes = 0;
};

/// `shaded`: the materials that will be shaded (by index; empty: every one), so that nothing is
/// baked or prefiltered for the others.
approx_precomputation precompute_approx(const scene& s, const bvh& accel, const approx_options& options,
                                        const std::vector<int>& shaded = {});

/// The map Lambertian surfaces' irradiance comes from: the scene's, or with traced lights what is
/// left when its dominant light is cut out.
const envmap& diffuse_map(const scene& s, const approx_precomputation& pre);

/// The mip chains of the maps `pre` holds (the environment's, the irradiance map's and the glossy
/// maps'), where the options filter their lookups; nothing for bilinear. Times them.
void make_mip_chains(const scene& s, const approx_options& options, approx_precomputation& pre);

/// With probes, the probe of each mirror, glossy and glass mesh (projection != none) and of each
/// Lambertian one (diffuse), at its bounding box's centre, rendered without it, prefiltered,
/// projected to SH and mip-mapped as its lookups need; probes already in `pre` (rendered with the
/// same probe settings) only take the options' projection. Times it.
void make_reflection_probes(const scene& s, const approx_options& options, approx_precomputation& pre);

/// With secondary = object, a BVH of each glass mesh alone (pre.own_object).
void make_glass_object_bvhs(const scene& s, const approx_options& options, approx_precomputation& pre);

/// One frame: the precomputation, and what the vertex stage computed for these options.
struct approx_frame {
    const scene& s;
    const bvh& accel;
    const approx_options& options;
    const approx_precomputation& pre;
    std::vector<std::vector<shading_vectors>> vertex_vectors;  // --eval vertex, per mesh
    float tan_half_fov;
    int grid;  // filtered lookups: the side k of the k x k grid of samples; 0: the ground truth's rays
};

/// Throws iblab::error naming --spp where filtered lookups are asked for with an spp that is no
/// square.
approx_frame begin_frame(const scene& s, const bvh& accel, const approx_options& options,
                         const approx_precomputation& pre);

/// A pixel's colour: the mean over options.spp of its samples' colours.
vec3 shade_pixel(const approx_frame& frame, int x, int y);

/// Every pixel of the film into `beauty` (film-sized, 3 channels) on every core: shade_pixel's
/// colours, with each sample's camera rays traced in coherent packets of 4 x 4 pixels.
void render_frame(const approx_frame& frame, image& beauty);

/// A frame's environment lookups and traced rays, per material (indexed as the scene's; the
/// background last): how many samples, lookups, trilinear probes (a bilinear lookup counts one),
/// rays and total internal reflections.
struct lookup_counts {
    uint64_t samples = 0, lookups = 0, probes = 0;
    uint64_t rays = 0;                  // traced (secondary rays other than environment)
    uint64_t internal_reflections = 0;  // total internal reflections followed inside glass
};
std::vector<lookup_counts> count_lookups(const approx_frame& frame);

/// precompute_approx, begin_frame, then render_frame.
approx_result render_approx(const scene& s, const bvh& accel, const approx_options& options);

/// The etas (n1 / n2 entering) a glass material is drawn with per channel: the options' etas or
/// eta, else from the material's IOR and Abbe number at the channels' wavelengths.
vec3 material_etas(const material& m, const approx_options& options);

/// GLSL's refract(i, n, eta): i the incident direction, n facing against it; the zero vector
/// under total internal reflection.
vec3 glsl_refract(vec3 i, vec3 n, float eta);

}  // namespace iblab
