#include "compare/noise_floor.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace iblab {

namespace {

// Mean and standard error over the mask's pixels of a per-pixel value (the mean of its channels'
// terms: the channels of one pixel share their paths and are not independent).
template <class term_fn>
floored_value floored(const pixel_mask& mask, term_fn term) {
    double sum_measured = 0, sum_floor = 0, sum_d = 0, sum_d2 = 0;
    size_t n = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        double measured = 0, floor = 0;
        for (int c = 0; c < 3; ++c) {
            auto [m, f] = term(p * 3 + size_t(c));
            measured += m / 3;
            floor += f / 3;
        }
        sum_measured += measured;
        sum_floor += floor;
        sum_d += measured - floor;
        sum_d2 += (measured - floor) * (measured - floor);
        ++n;
    }
    floored_value v;
    if (n == 0) return v;
    v.measured = sum_measured / double(n);
    v.floor = sum_floor / double(n);
    v.corrected = sum_d / double(n);
    double variance = n > 1 ? std::max(0.0, (sum_d2 - sum_d * sum_d / double(n)) / double(n - 1)) : 0;
    v.standard_error = std::sqrt(variance / double(n));
    v.significant = v.corrected > 3 * v.standard_error && v.corrected > 0;
    return v;
}

}  // namespace

image average_of(const image& a, const image& b) {
    IBLAB_CHECK(a.width == b.width && a.height == b.height && a.channels == b.channels);
    image r = a;
    for (size_t i = 0; i < r.data.size(); ++i) r.data[i] = (a.data[i] + b.data[i]) / 2;
    return r;
}

noise_floor_report noise_floor(const image& test, const image& a, const image& b, const pixel_mask& mask) {
    image r = average_of(a, b);
    IBLAB_CHECK(test.width == r.width && test.height == r.height && test.channels == 3 && r.channels == 3);
    noise_floor_report out;
    out.pixels = size_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
    auto terms = [&](size_t i, bool relative) {
        double t = test.data[i], ref = r.data[i],
               half_difference = (double(a.data[i]) - double(b.data[i])) / 2;
        double weight = relative ? 1 / (ref * ref + relmse_epsilon) : 1;
        return std::pair{(t - ref) * (t - ref) * weight, half_difference * half_difference * weight};
    };
    out.mse = floored(mask, [&](size_t i) { return terms(i, false); });
    out.relmse = floored(mask, [&](size_t i) { return terms(i, true); });
    out.significant = out.mse.significant;
    out.rmse_corrected = std::sqrt(std::max(0.0, out.mse.corrected));
    out.relative_rms_corrected = std::sqrt(std::max(0.0, out.relmse.corrected));
    out.relative_rms_floor = std::sqrt(out.relmse.floor);
    floored_value mae = floored(mask, [&](size_t i) {
        return std::pair{0.0, std::abs(double(a.data[i]) - double(b.data[i])) / 2};
    });
    out.mae_floor = mae.floor;
    out.ssim_halves = mean_over(ssim_map(a, b), mask);
    out.flip_halves = out.pixels ? mean_over(hdr_flip(a, b).error, mask) : 0;
    return out;
}

}  // namespace iblab
