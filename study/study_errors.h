// The study's error measurements against the reference: relMSE with the reference's noise (and a
// noisy test's own) taken out, HDR-FLIP's mean and 95th percentile, SSIM, over a mask.
#pragma once

#include <optional>
#include <string>

#include "compare/metrics.h"
#include "core/image.h"

namespace iblab {

/// relMSE of a difference with the noise removed, as compare/noise_floor.h does it. The difference
/// t - y is given by two independent halves, delta_a and delta_b (e.g. t - A and t - B for a
/// reference y = (A + B) / 2; the same image twice for a noiseless one); per pixel
/// (delta^2 - (delta_a - delta_b)^2 / 4) / (w^2 + 0.01), delta the halves' mean and w the weight
/// (the reference), is unbiased for the squared difference of the noise-free images.
struct floored_relmse {
    double corrected = 0, floor = 0, standard_error = 0;
    bool significant = false;  // corrected > 3 standard errors
};

floored_relmse relmse_of_difference(const image& delta_a, const image& delta_b, const image& weight,
                                    const pixel_mask& mask);

/// a - b.
image difference(const image& a, const image& b);

struct error_summary {
    std::optional<double> relmse;  // empty: within the reference's noise, see note
    std::string relmse_note;
    double relmse_corrected = 0, relmse_floor = 0, relmse_standard_error = 0;
    double relmse_upper = 0;  // corrected + 3 standard errors, at least 0: what a budget reads
    bool relmse_significant = false;
    double flip_mean = 0, flip_p95 = 0, ssim = 0;
};

/// Every error of a test image against the reference halves' average over a mask; `maps` are the
/// test's SSIM and FLIP maps against that average.
error_summary measure_errors(const image& test, const image& half_a, const image& half_b,
                             const image& reference, const metric_maps& maps, const pixel_mask& mask);

/// The value below which `fraction` of the mask's values of a one-channel map lie.
double percentile_over(const image& values, const pixel_mask& mask, double fraction);

}  // namespace iblab
