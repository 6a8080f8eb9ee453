// `iblab fit image`: the approximation's own glass parameters (eta and Schlick's power, or one
// eta per channel for dispersion) fitted by least squares (Ceres, numeric derivatives over
// deterministic approx renders) so that `iblab approx` best matches a ground-truth image over the
// glass pixels.
#pragma once

#include <string>
#include <vector>

#include "approx/approx_render.h"
#include "core/enum_names.h"
#include "scene/scene.h"

namespace iblab {

enum class image_fit_parameter { eta, etas, power };
inline constexpr std::array image_fit_parameter_names = {"eta", "etas", "power"};
template <>
inline constexpr auto& enum_names<image_fit_parameter> = image_fit_parameter_names;

/// Parses "eta,power", "etas,power", "eta", ... (eta and etas exclude each other). Throws
/// iblab::error naming --params.
std::vector<image_fit_parameter> parse_image_fit_parameters(const std::string& list);

struct image_fit_options {
    std::vector<image_fit_parameter> parameters{image_fit_parameter::eta, image_fit_parameter::power};
    approx_options approx;  // the approximation fitted; its eta, etas and power are the start
    double eta_min = 0.3, eta_max = 0.99, power_min = 0.5, power_max = 20;
};

struct image_fit_result {
    int glass_pixels = 0;
    vec3 etas_before, etas_after;  // per channel (all three equal when fitting one eta)
    float power_before = 0, power_after = 0;
    double rms_before = 0, rms_after = 0;  // over the glass pixels' channels
    double relmse_before = 0, relmse_after = 0;
    std::string summary;  // Ceres' BriefReport
    bool converged = false;
    int evaluations = 0;  // approx renders of the glass pixels
};

/// The pixels whose every approx sample (the ground truth's camera rays) first meets glass.
std::vector<int> glass_pixels(const scene& s, const bvh& accel, const approx_options& options);

image_fit_result fit_image(const scene& s, const bvh& accel, const image& reference,
                           const image_fit_options& options);

struct fit_image_command_options {
    scene_request scene;
    std::string reference;
    image_fit_options fit;
    std::string output = "fit_img.json";  // the plot goes beside it, with .png
};

/// Writes `output` and its plot, all or nothing. Throws iblab::error.
void fit_image_command(const fit_image_command_options& options);

}  // namespace iblab
