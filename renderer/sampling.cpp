#include "renderer/sampling.h"

#include <algorithm>
#include <bit>
#include <cmath>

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

alias_table::alias_table(std::span<const double> weights) : probabilities_(weights.size(), 0.0f) {
    IBLAB_CHECK(!weights.empty() && weights.size() <= (size_t(1) << 24));
    size_t n = weights.size(), slots = std::bit_ceil(n);
    for (double w : weights) {
        IBLAB_CHECK(w >= 0 && std::isfinite(w));
        total_ += w;
    }
    slots_.assign(slots, slot{1.0f, 0});
    if (total_ <= 0) return;  // nothing to sample: probability 0 everywhere

    // Vose: scale to a mean of 1 per slot, pair each light slot with a heavy alias.
    std::vector<double> scaled(slots, 0.0);
    std::vector<uint32_t> light, heavy;
    for (size_t i = 0; i < slots; ++i) {
        scaled[i] = i < n ? weights[i] * double(slots) / total_ : 0.0;
        (scaled[i] < 1 ? light : heavy).push_back(uint32_t(i));
    }
    while (!light.empty() && !heavy.empty()) {
        uint32_t l = light.back(), h = heavy.back();
        light.pop_back();
        slots_[l] = {float(scaled[l]), h};
        scaled[h] -= 1 - scaled[l];
        if (scaled[h] < 1) {
            heavy.pop_back();
            light.push_back(h);
        }
    }
    for (uint32_t i : light) slots_[i] = {1.0f, i};  // round-off leftovers
    for (uint32_t i : heavy) slots_[i] = {1.0f, i};

    // Round thresholds down onto the 24-bit grid of the uniform floats, then report the
    // probabilities of exactly this table.
    uint32_t heaviest = uint32_t(std::max_element(weights.begin(), weights.end()) - weights.begin());
    std::vector<double> probability(n, 0.0);
    for (size_t k = 0; k < slots; ++k) {
        slot& s = slots_[k];
        s.threshold = k < n ? std::floor(s.threshold * 0x1p24f) * 0x1p-24f : 0.0f;
        if (s.alias >= n) s.alias = heaviest;  // a padding slot left over by round-off
        if (k < n) probability[k] += double(s.threshold) / double(slots);
        probability[s.alias] += (1 - double(s.threshold)) / double(slots);
    }
    for (size_t i = 0; i < n; ++i) probabilities_[i] = float(probability[i]);
}

}  // namespace iblab
