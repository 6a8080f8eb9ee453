// `iblab fit ao-bounce`: GTAO's multi-bounce cubic refitted to a scene's ground truth (the
// path integrator's render with the ao, irradiance, albedo and material_id layers).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "fit/ao_bounce_fit.h"
#include "scene/scene.h"

namespace iblab {

struct fit_ao_bounce_options {
    scene_request scene;    // for its materials: which pixels are Lambertian
    std::string reference;  // `iblab render --aov ao,irradiance,albedo,material_id` (path) output
    std::string output = "fit.json";
};

struct fit_ao_bounce_result {
    ao_bounce_fit_result fit;  // against the AO' the image needs (ao_bounce_samples)
    // against the interreflection alone (ao_bounce_samples_interreflection), when the reference
    // has the visible_irradiance layer
    std::optional<ao_bounce_fit_result> interreflection_only;
    size_t lambertian_pixels = 0;
    std::vector<std::string> lambertian_materials;
    double seconds = 0;
};

/// Reads the reference's layers, picks the Lambertian pixels (material_id of a Lambertian
/// material, not an edge or the background) and fits. Throws iblab::error naming the file and
/// the problem (a missing layer, another integrator, another film size, no Lambertian pixels).
fit_ao_bounce_result run_fit_ao_bounce(const fit_ao_bounce_options& options);

nlohmann::json to_json(const fit_ao_bounce_options& options, const fit_ao_bounce_result& result);

/// The fit's formal standard errors: each coefficient's (null, with "<name>_note", where the samples
/// do not determine it) and those of a, b, c at the fit's albedo ("at_albedo").
nlohmann::json sigma_json(const ao_bounce_fit_result& fit);

/// Writes `output` all or nothing and prints the verdict.
void fit_ao_bounce_command(const fit_ao_bounce_options& options);

}  // namespace iblab
