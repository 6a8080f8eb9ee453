// The study's variants: the lecture's tricks that apply to a scene's materials, each varying one
// choice from a baseline, their per-frame cost (measured, and counted as a GPU would do it), and
// their errors against the reference, overall and per material.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "approx/approx_render.h"
#include "study/study_errors.h"
#include "study/study_reference.h"

namespace iblab {

/// What a variant renders with: the approximation's options and the sizes of its maps.
struct variant_settings {
    approx_options approx;
    int map_width = 128, map_height = 64;        // irradiance map (irradiance = map)
    int glossy_width = 128, glossy_height = 64;  // glossy prefiltered maps
    bool one_eta = false;                        // glass drawn with one eta, 1 / IOR, for all channels
    bool fitted_fresnel = false;                 // Schlick's eta and power from the scene's fit
};

struct variant_spec {
    std::string id, label;
    // irradiance | ao | lights | fresnel | eval | eta | glossy | lookup | secondary | toon | baseline |
    // recommended
    std::string group;
    variant_settings settings;
};

/// A material seen by the camera: the pixels of the reference's material_id layer that hold it.
struct material_coverage {
    int index = 0;
    std::string name;
    material_type type = material_type::lambertian;
    size_t pixels = 0;
};

/// The coverage of every material the camera sees (in index order); background and mixed pixels
/// are not counted.
std::vector<material_coverage> material_coverages(const scene& s, const image& material_id);

/// The scene's glass measure fit (fit_fresnel with the histogram of its glass pixels' cosines).
struct fresnel_fit_summary {
    double ior = 1.5, eta = 0, power = 0, rms_before = 0, rms_after = 0;
    int glass_pixels = 0;
};
std::optional<fresnel_fit_summary> fit_scene_fresnel(const scene& s, const bvh& accel);

/// The baseline and every one-choice change from it that applies to the materials seen; `skipped`
/// gets a sentence for each kind of variant left out and why.
std::vector<variant_spec> study_variants(const scene& s, const std::vector<material_coverage>& seen,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         std::vector<std::string>& skipped);

/// The settings of `chosen` for its group's choice, on top of `into`.
void apply_group(variant_settings& into, const variant_settings& chosen, const std::string& group);

/// The id and label of a combination of settings (for the recommended combination).
variant_spec describe_variant(const scene& s, const std::vector<material_coverage>& seen,
                              const variant_settings& settings, const std::string& group);

/// Work per shaded sample as a GPU would do it (see study_variants.cpp's cost model).
struct gpu_cost {
    double env_lookups = 0, sh_terms = 0, interpolated_attributes = 0, ao_rays = 0, traced_rays = 0, alu = 0,
           total = 0;
};

struct variant_result {
    variant_spec spec;
    double precompute_seconds = 0, frame_seconds = 0;
    int frame_seconds_repeats = 0;
    gpu_cost cost;                                  // the mean over the film's pixels
    std::map<std::string, gpu_cost> material_cost;  // per sample of each material
    size_t precompute_bytes = 0;
    error_summary overall;
    std::map<std::string, error_summary> per_material;
    image beauty, flip_map;
    bool pareto = false;
};

/// The precomputed pieces the variants of a scene share, made once, with the seconds they took.
struct precompute_store {
    std::map<int, std::pair<std::vector<std::vector<float>>, double>> vertex_ao;  // by ray count
    // by size, and whether of the map with its dominant light cut out (traced lights)
    std::map<std::tuple<int, int, bool>, std::pair<envmap, double>> irradiance_maps;
    std::map<std::pair<int, int>, std::pair<std::map<float, envmap>, double>> glossy;  // by size, per alpha
    // by face size, spp, and which meshes have one (Lambertian, the others)
    std::map<std::tuple<int, int, bool, bool>, std::pair<std::map<int, local_probe>, double>> probes;
};

/// Renders one variant (its precomputation, then `repeats` frames timed), measures it.
variant_result run_variant(const scene& s, const bvh& accel, const variant_spec& spec,
                           const study_reference& reference, const std::vector<material_coverage>& seen,
                           const std::optional<fresnel_fit_summary>& fit, precompute_store& store,
                           int repeats);

/// The variant's image alone (no timing, no errors): the decomposition's auxiliary renders.
image render_variant(const scene& s, const bvh& accel, const variant_settings& settings,
                     const std::optional<fresnel_fit_summary>& fit, precompute_store& store);

/// The approximation's options of a variant with the fit and one_eta applied.
approx_options effective_options(const scene& s, const variant_settings& settings,
                                 const std::optional<fresnel_fit_summary>& fit);

}  // namespace iblab
