// GTAO's multi-bounce cubic (approx/ao_multibounce.h, Jimenez et al. 2016) refitted by Ceres to a
// scene's ground truth, beside the published coefficients: the paper's fit reproduced or
// contradicted on this scene.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "approx/ao_multibounce.h"
#include "compare/metrics.h"
#include "core/image.h"
#include "scene/scene.h"

namespace iblab {

/// One channel of one Lambertian pixel. `target` is the AO' the ground truth implies: the
/// approximation shades albedo / pi * E(n) * AO' with E the unoccluded irradiance, so the AO' that
/// makes it exact is L_path / (albedo / pi * E) (visible light and interreflection together, as the
/// paper's AO' stands for both).
struct ao_bounce_sample {
    float ao, albedo, target;
};

/// The pixels whose every sample hit one Lambertian material (from the renderer's material_id
/// layer: the background and edges are negative).
pixel_mask lambertian_pixels(const scene& s, const image& material_id);

/// The samples of the masked pixels: per channel, where E is not tiny (at least 1e-3 of the mask's
/// mean E) and the albedo at least 0.01. Images of the film's size: beauty, albedo and irradiance
/// RGB, ao one channel. Throws iblab::error on sizes that differ.
std::vector<ao_bounce_sample> ao_bounce_samples(const image& path_beauty, const image& ao,
                                                const image& irradiance, const image& albedo,
                                                const pixel_mask& lambertian_pixels);

/// The paper's own question, with the separation of visibility from lighting taken out: the
/// target AO * L_path / (albedo / pi * E_visible), E_visible the integral of V L cos. Under a
/// uniform sky E_visible / E is AO and both targets agree; under a real map ao_bounce_samples'
/// target also carries how far E_visible / E is from AO, which no function of AO can model.
std::vector<ao_bounce_sample> ao_bounce_samples_interreflection(const image& path_beauty, const image& ao,
                                                                const image& visible_irradiance,
                                                                const image& albedo,
                                                                const pixel_mask& lambertian_pixels);

struct ao_bounce_fit_result {
    gtao_coefficients fitted = gtao_published;
    double rms_published = 0, rms_fitted = 0;  // of AO' against the targets, over the samples
    double max_published = 0, max_fitted = 0;  // largest |AO' - target|
    size_t samples = 0;
    // One albedo in the samples (their albedos span less than 0.02): only a, b, c at it are
    // identifiable. Then those three are fitted, and `fitted` keeps the paper's slopes in rho with
    // its constants moved so that a, b, c at that albedo are the fitted ones.
    bool rank_deficient = false;
    double albedo = 0;                                    // the albedo a, b, c below are given at (the mean)
    std::array<double, 3> abc_published{}, abc_fitted{};  // a, b, c at `albedo`
    // Formal standard errors (Ceres' covariance of the fit, scaled by the residuals' variance
    // RSS / (n - parameters)): of a, b, c at `albedo`, and of the six coefficients in `fitted`'s
    // order (a_rho, a_0, b_rho, b_0, c_rho, c_0). NaN where the samples do not determine it: every
    // coefficient of a rank-deficient fit (one albedo), or all of them where the covariance is
    // singular.
    std::array<double, 3> abc_sigma{};
    std::array<double, 6> sigma{};
    std::vector<double> albedos;  // the distinct albedos (to 0.001) of the samples
    bool converged = false;
    std::string summary;  // Ceres' BriefReport
    std::string verdict;  // "reproduced: ..." or "contradicted: ...", with the numbers
};

/// Least squares over every sample, from the published values. Throws iblab::error with fewer
/// than 6 samples.
ao_bounce_fit_result fit_ao_bounce(const std::vector<ao_bounce_sample>& samples);

}  // namespace iblab
