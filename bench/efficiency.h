// The arithmetic of bench_cycles: Monte Carlo efficiency, the slope of error against samples,
// medians, and whether two renderers' long references agree within their noise. Header-only, so
// that tests/test_bench_efficiency.cpp holds it to closed forms.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "compare/metrics.h"
#include "core/error.h"
#include "core/image.h"

namespace iblab::bench {

/// Monte Carlo efficiency, 1 / (relMSE x seconds): a render twice as efficient reaches the same
/// error in half the time. 0 where the error is not positive (not measurable against the reference).
inline double efficiency(double relmse, double seconds) {
    return relmse > 0 && seconds > 0 ? 1 / (relmse * seconds) : 0;
}

/// The slope of log error against log samples between two sample counts (-1: independent samples).
inline double log_log_slope(double spp_a, double error_a, double spp_b, double error_b) {
    return std::log(error_b / error_a) / std::log(spp_b / spp_a);
}

/// The seconds of one more sample, from the wall times at two sample counts (the fixed setup cancels).
inline double seconds_per_sample(double spp_a, double seconds_a, double spp_b, double seconds_b) {
    return (seconds_b - seconds_a) / (spp_b - spp_a);
}

/// The median (the mean of the middle two for an even count); 0 for none.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

/// How far apart two renderers' references are, each the mean of two independent halves (a1, a2)
/// and (b1, b2), in relMSE units weighted by the first one's mean: per pixel (the mean of its
/// channels) d = [(A - B)^2 - (a1 - a2)^2 / 4 - (b1 - b2)^2 / 4] / (A^2 + 0.01), A and B the means.
/// E[d] is the squared difference of the two noise-free images, so the two agree within noise
/// where the mean of d over the mask is within 3 standard errors of 0.
struct agreement {
    size_t pixels = 0;
    double measured = 0;        // mean (A - B)^2 / (A^2 + 0.01)
    double noise = 0;           // what both references' noise adds to it
    double difference = 0;      // measured - noise: unbiased for the noise-free images
    double standard_error = 0;  // of `difference`, over the pixels as independent samples
    bool within_noise() const { return difference <= 3 * standard_error; }
    double ratio() const { return noise > 0 ? measured / noise : 0; }  // 1 where they agree
};

/// The agreement over the pixels where mask[p] is non-zero; every image RGB of one size.
inline agreement references_agree(const image& a1, const image& a2, const image& b1, const image& b2,
                                  const pixel_mask& mask) {
    for (const image* i : {&a2, &b1, &b2})
        IBLAB_CHECK(i->width == a1.width && i->height == a1.height && i->channels == 3 && a1.channels == 3);
    IBLAB_CHECK(mask.size() == size_t(a1.width) * size_t(a1.height));
    agreement out;
    double sum_d = 0, sum_d2 = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        double measured = 0, noise = 0;
        for (size_t i = p * 3; i < p * 3 + 3; ++i) {
            double a = (double(a1.data[i]) + double(a2.data[i])) / 2;
            double b = (double(b1.data[i]) + double(b2.data[i])) / 2;
            double half_a = (double(a1.data[i]) - double(a2.data[i])) / 2;
            double half_b = (double(b1.data[i]) - double(b2.data[i])) / 2;
            double weight = 1 / (a * a + relmse_epsilon);
            measured += (a - b) * (a - b) * weight / 3;
            noise += (half_a * half_a + half_b * half_b) * weight / 3;
        }
        out.measured += measured;
        out.noise += noise;
        sum_d += measured - noise;
        sum_d2 += (measured - noise) * (measured - noise);
        ++out.pixels;
    }
    if (out.pixels == 0) return out;
    double n = double(out.pixels);
    out.measured /= n;
    out.noise /= n;
    out.difference = sum_d / n;
    double variance = out.pixels > 1 ? std::max(0.0, (sum_d2 - sum_d * sum_d / n) / (n - 1)) : 0;
    out.standard_error = std::sqrt(variance / n);
    return out;
}

}  // namespace iblab::bench
