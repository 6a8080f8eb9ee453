// Warps from the unit square with their pdfs, and a piecewise-constant 1D distribution.
#pragma once

#include <span>
#include <vector>

#include "renderer/math.h"

namespace iblab {

/// Cosine-weighted direction about local +z (Malley's method on a concentric disk).
vec3 sample_cosine_hemisphere(vec2 u);
inline float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0 ? cos_theta * inv_pi : 0; }

vec2 sample_concentric_disk(vec2 u);

/// Power heuristic with exponent 2 (Veach 1997) for one sample of each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a + b > 0 ? a / (a + b) : 0;
}

/// Discrete distribution over n cells proportional to non-negative weights; sampling returns
/// the cell and reuses the random number, rescaled to [0, 1) within the cell.
class distribution_1d {
public:
    distribution_1d() = default;
    explicit distribution_1d(std::span<const double> weights);

    struct sample_result {
        int index;
        float probability;
        float remapped;  // u rescaled to [0, 1) within the chosen cell
    };
    sample_result sample(float u) const;
    float probability(int index) const { return probabilities_[size_t(index)]; }
    int size() const { return int(probabilities_.size()); }
    double total() const { return total_; }

private:
    std::vector<double> cdf_;  // n + 1 entries, cdf_[0] = 0, cdf_[n] = 1
    std::vector<float> probabilities_;
    double total_ = 0;
};

}  // namespace iblab
