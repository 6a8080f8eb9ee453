// HDR-FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", HPG 2020, and
// "Visualizing Errors in Rendered High Dynamic Range Images", Eurographics 2021): the perceived
// difference between a linear HDR test image and its reference, per pixel in [0, 1].
#pragma once

#include <optional>

#include "core/enum_names.h"
#include "core/image.h"

namespace iblab {

/// Which FLIP: LDR-FLIP of sRGB-encoded images in [0, 1], or HDR-FLIP of linear ones.
enum class dynamic_range { hdr, ldr };
inline constexpr std::array dynamic_range_names = {"hdr", "ldr"};
template <>
inline constexpr auto& enum_names<dynamic_range> = dynamic_range_names;

struct flip_options {
    // The papers' default observer: a 0.7 m viewing distance from a 4K monitor 0.7 m wide
    // (about 67 pixels per degree).
    double pixels_per_degree = 67.0;
    // HDR-FLIP's exposure range; empty: computed from the reference as the 2021 paper says,
    // c_start = log2(x / L_max), c_stop = log2(x / L_median) with t(x) = 0.85 for the ACES tone
    // mapper t and L the reference's luminance. Where L_max = 0 both are 0; where more than half the
    // reference is black, L_median is the median of its non-black pixels (else c_stop = inf).
    std::optional<float> start_exposure, stop_exposure;
};

struct flip_result {
    dynamic_range kind = dynamic_range::hdr;
    image error;  // one channel, width x height of the inputs, each pixel in [0, 1]
    // HDR-FLIP only (LDR-FLIP has no exposures)
    float start_exposure = 0, stop_exposure = 0;
    int exposures = 0;
};

/// LDR-FLIP of two sRGB-encoded images (values in [0, 1], RGB, same size; values outside are
/// clamped, extra channels ignored), as NVIDIA's flip does for LDR files: the encoded values are
/// decoded with the sRGB transfer function, no exposure and no tone map. Throws iblab::error for mismatched
/// sizes or non-finite values.
image ldr_flip(const image& reference, const image& test, double pixels_per_degree);

/// HDR-FLIP of two linear RGB images of the same size: the per-pixel maximum of LDR-FLIP over the
/// exposures between start and stop, each tone mapped as the paper says: max(2, ceil(stop - start))
/// exposures, evenly spaced with both ends included; negative values count as 0. The exposure range
/// comes from the reference alone, so hdr_flip(a, b) and hdr_flip(b, a) differ in general.
flip_result hdr_flip(const image& reference, const image& test, const flip_options& options = {});

}  // namespace iblab
