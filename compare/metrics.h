// Error metrics between a linear HDR test image and its reference, over the pixels of a mask,
// per channel and overall.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "compare/flip.h"
#include "core/image.h"

namespace iblab {

/// One byte per pixel: 1 where the metrics look.
using pixel_mask = std::vector<uint8_t>;

/// The per-value metrics, t the test value and r the reference, each mean over the mask's pixels
/// (and, overall, their channels too).
struct value_errors {
    double mse = 0;     // mean (t - r)^2
    double rmse = 0;    // sqrt(mse)
    double relmse = 0;  // mean (t - r)^2 / (r^2 + 0.01)
    double mae = 0;     // mean |t - r|
    double smape = 0;   // mean 2 |t - r| / (|t| + |r|), 0 where both are 0; in [0, 2]
    double psnr = 0;    // 10 log10(peak^2 / mse), dB; the peak is the reference's largest value in the mask
};

/// relMSE's guard against division by a dark reference.
constexpr double relmse_epsilon = 0.01;

/// SSIM's tone map, stated: luminance (Rec. 709 weights), then y / (1 + y), then the sRGB transfer.
float ssim_tone_map(float luminance);
/// SSIM's tone map of display-referred (LDR) images: luminance clamped to [0, 1], the sRGB transfer.
float ssim_ldr_tone_map(float luminance);

struct image_metrics {
    size_t pixels = 0;  // in the mask
    std::array<value_errors, 3> channel;
    value_errors overall;
    double psnr_peak = 0;
    double ssim = 0;  // mean over the mask (Wang et al. 2004, Gaussian window sigma 1.5)
    dynamic_range flip_kind = dynamic_range::hdr;
    double flip_mean = 0;  // HDR-FLIP or LDR-FLIP, mean over the mask
    std::vector<double>
        flip_histogram;  // fraction of the mask's pixels in each of flip_bins bins over [0, 1]
    double flip_start_exposure = 0, flip_stop_exposure = 0;
};

constexpr int flip_bins = 20;

/// The beauty layer (R, G, B) of an image file, every value finite; throws iblab::error naming the
/// file and the first pixel that is not.
image load_beauty(const std::string& path);

/// PSNR's peak: the reference's largest value (any channel) in the mask.
double psnr_peak(const image& reference, const pixel_mask& mask);

/// MSE, RMSE, relMSE, MAE, SMAPE, PSNR of RGB images of the same size, over the mask.
value_errors errors_over(const image& test, const image& reference, const pixel_mask& mask, int channel);

/// The SSIM map of the tone-mapped luminances (Wang et al. 2004: Gaussian window of sigma 1.5,
/// 11 x 11, K1 = 0.01, K2 = 0.03, L = 1), the window cut and renormalised at the borders; linear
/// inputs, tone-mapped by ssim_tone_map (hdr) or ssim_ldr_tone_map (ldr).
image ssim_map(const image& test, const image& reference, dynamic_range range = dynamic_range::hdr);

/// The mean of a one-channel map over the mask (1 for an empty mask: nothing differs).
double mean_over(const image& map, const pixel_mask& mask);

/// The per-pixel maps behind SSIM and HDR-FLIP, computed once for any number of masks.
struct metric_maps {
    image ssim;        // one channel
    flip_result flip;  // against the reference's exposure range
};
metric_maps compute_metric_maps(const image& test, const image& reference);
/// The same for display-referred images: SSIM of the linear values' luminance sRGB-encoded, and
/// LDR-FLIP of the sRGB-encoded values (67 pixels per degree).
metric_maps compute_ldr_metric_maps(const image& test_linear, const image& reference_linear,
                                    const image& test_encoded, const image& reference_encoded);

/// Every metric over a mask; the sizes must agree (checked by the caller, who knows the files).
image_metrics metrics_over(const image& test, const image& reference, const metric_maps& maps,
                           const pixel_mask& mask);

}  // namespace iblab
