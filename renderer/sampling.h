// Warps from the unit square with their pdfs, and a piecewise-constant 1D distribution.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "renderer/huge_pages.h"
#include "renderer/math.h"

namespace iblab {

/// Cosine-weighted direction about local +z (Malley's method on a concentric disk).
vec3 sample_cosine_hemisphere(vec2 u);
inline float cosine_hemisphere_pdf(float cos_theta) {
    return cos_theta > 0 ? cos_theta * inv_pi : 0;
}

vec2 sample_concentric_disk(vec2 u);

/// Power heuristic with exponent 2 (Veach 1997) for one sample of each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a + b > 0 ? a / (a + b) : 0;
}

/// A discrete distribution over n cells proportional to non-negative weights, sampled in
/// constant time by Walker's alias method (Vose's construction): one table read, where a
/// binary search over a CDF chases several cache misses.
///
/// Exactness: the table is padded to a power of two, so that a 24-bit uniform float picks a
/// slot with probability exactly 1 / slots, and every slot's threshold is rounded to the same
/// 24-bit grid; probability() reports the rounded table's probabilities, which are exactly
/// those of sample() (a cell whose weight rounds away gets probability 0, honestly reported).
class alias_table {
  public:
    alias_table() = default;
    explicit alias_table(std::span<const double> weights);

    struct sample_result {
        int index;
        float probability;
    };
    /// u.x picks a slot, u.y decides between the slot's own cell and its alias.
    sample_result sample(vec2 u) const {
        const slot& s = slots_[slot_of(u)];
        int index = u.y < s.threshold ? int(&s - slots_.data()) : int(s.alias);
        return {index, probabilities_[size_t(index)]};
    }
    /// The slot sample(u) reads: the cell it gives unless it takes the alias (a padding slot,
    /// beyond size(), always does).
    size_t slot_of(vec2 u) const { return size_t(u.x * float(slots_.size())); }
    /// Starts loading the slot that sample(u) will read.
    void prefetch(vec2 u) const { __builtin_prefetch(&slots_[slot_of(u)]); }
    float probability(int index) const { return probabilities_[size_t(index)]; }
    int size() const { return int(probabilities_.size()); }
    double total() const { return total_; }

  private:
    struct slot {
        float threshold;  // keep the slot's own cell if u.y < threshold
        uint32_t alias;
    };
    std::vector<slot, huge_page_allocator<slot>> slots_;  // read at random: huge pages
    std::vector<float> probabilities_;
    double total_ = 0;
};

}  // namespace iblab
