#include "renderer/sampling.h"

#include <algorithm>

#include "renderer/error.h"

namespace iblab {

vec2 sample_concentric_disk(vec2 u) {
    // Shirley and Chiu (1997).
    float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {0, 0};
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
        r = a;
        phi = (pi / 4) * (b / a);
    } else {
        r = b;
        phi = pi / 2 - (pi / 4) * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
}

vec3 sample_cosine_hemisphere(vec2 u) {
    vec2 d = sample_concentric_disk(u);
    float z = std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}

distribution_1d::distribution_1d(std::span<const double> weights)
    : cdf_(weights.size() + 1, 0.0), probabilities_(weights.size(), 0.0f) {
    IBLAB_CHECK(!weights.empty());
    for (size_t i = 0; i < weights.size(); ++i) {
        IBLAB_CHECK(weights[i] >= 0);
        cdf_[i + 1] = cdf_[i] + weights[i];
    }
    total_ = cdf_.back();
    if (total_ <= 0) return;  // nothing to sample: probability 0 everywhere
    for (size_t i = 0; i < weights.size(); ++i) {
        cdf_[i + 1] /= total_;
        probabilities_[i] = float(weights[i] / total_);
    }
    cdf_.back() = 1.0;
}

distribution_1d::sample_result distribution_1d::sample(float u) const {
    // The last cell whose cdf start is <= u, skipping cells of zero probability.
    auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double(u));
    int index = std::clamp(int(it - cdf_.begin()) - 1, 0, size() - 1);
    while (probabilities_[size_t(index)] == 0 && index > 0) --index;
    double start = cdf_[size_t(index)], width = cdf_[size_t(index) + 1] - start;
    float remapped = width > 0 ? float((double(u) - start) / width) : 0.0f;
    return {index, probabilities_[size_t(index)], std::clamp(remapped, 0.0f, 0x1.fffffep-1f)};
}

}  // namespace iblab
