#include "study/study_errors.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace iblab {

floored_relmse relmse_of_difference(const image& delta_a, const image& delta_b, const image& weight,
                                    const pixel_mask& mask) {
    double sum = 0, sum2 = 0, sum_floor = 0;
    size_t n = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        double term = 0, floor = 0;
        for (size_t i = p * 3; i < p * 3 + 3; ++i) {
            double r = weight.data[i], w = 1 / (r * r + relmse_epsilon);
            double a = delta_a.data[i], b = delta_b.data[i], mean = (a + b) / 2,
                   noise = (a - b) * (a - b) / 4;
            term += (mean * mean - noise) * w / 3;
            floor += noise * w / 3;
        }
        sum += term;
        sum2 += term * term;
        sum_floor += floor;
        ++n;
    }
    floored_relmse out;
    if (n == 0) return out;
    out.corrected = sum / double(n);
    out.floor = sum_floor / double(n);
    double variance = n > 1 ? std::max(0.0, (sum2 - sum * sum / double(n)) / double(n - 1)) : 0;
    out.standard_error = std::sqrt(variance / double(n));
    out.significant = out.corrected > 0 && out.corrected > 3 * out.standard_error;
    return out;
}

image difference(const image& a, const image& b) {
    image out = a;
    for (size_t i = 0; i < out.data.size(); ++i) out.data[i] = a.data[i] - b.data[i];
    return out;
}

double percentile_over(const image& values, const pixel_mask& mask, double fraction) {
    std::vector<float> v;
    for (size_t p = 0; p < mask.size(); ++p)
        if (mask[p]) v.push_back(values.data[p]);
    if (v.empty()) return 0;
    size_t k = std::min(v.size() - 1, size_t(fraction * double(v.size())));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return double(v[k]);
}

error_summary measure_errors(const image& test, const image& half_a, const image& half_b,
                             const image& reference, const metric_maps& maps, const pixel_mask& mask) {
    error_summary e;
    floored_relmse r =
        relmse_of_difference(difference(test, half_a), difference(test, half_b), reference, mask);
    e.relmse_corrected = r.corrected;
    e.relmse_floor = r.floor;
    e.relmse_standard_error = r.standard_error;
    e.relmse_significant = r.significant;
    e.relmse_upper = std::max(0.0, r.corrected + 3 * r.standard_error);
    if (r.significant)
        e.relmse = r.corrected;
    else
        e.relmse_note = fmt::format(
            "the reference is too noisy to say: the error ({:.3g} after removing the reference's noise "
            "of {:.3g}) is within 3 standard errors ({:.3g}) of zero",
            r.corrected, r.floor, 3 * r.standard_error);
    e.flip_mean = mean_over(maps.flip.error, mask);
    e.flip_p95 = percentile_over(maps.flip.error, mask, 0.95);
    e.ssim = mean_over(maps.ssim, mask);
    return e;
}

}  // namespace iblab
