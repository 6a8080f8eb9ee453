// Warps from the unit square with their pdfs, and a piecewise-constant 1D distribution.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "renderer/huge_pages.h"
#include "renderer/math.h"
#include "renderer/prefetch.h"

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

/// Integer CDFs on the 2^24 grid of the sampler's uniform floats: cell i holds the grid points
/// [cdf[i], cdf[i + 1]), so a 24-bit uniform float picks it with probability exactly
/// (cdf[i + 1] - cdf[i]) / 2^24. A guide table (Chen and Asau's cutpoint method) gives, for each
/// of 2^k equal intervals of the grid, the cell its start falls in, so that a lookup reads the
/// guide and then scans a cell or two, in place of a binary search's chain of cache misses.
struct guided_cdf_view {
    const uint32_t* cdf;    // n + 1 entries, 0 .. 2^24, non-decreasing
    const uint32_t* guide;  // 2^(24 - shift) entries
    int shift;

    /// The cell of grid point k (0 <= k < 2^24).
    int find(uint32_t k) const {
        uint32_t i = guide[k >> shift];
        while (cdf[i + 1] <= k) ++i;
        return int(i);
    }
};

/// A discrete distribution over the cells of a row-major grid proportional to non-negative
/// weights, sampled by inverting the marginal CDF over rows with u.y and the picked row's
/// conditional CDF with u.x. The warp is continuous within a row and monotone in both
/// coordinates: neighbouring points of the unit square land in the same or neighbouring cells,
/// so the sampler's stratification carries over to the cells (an alias table scatters them).
/// What is left of u inside the cell's CDF step is returned as a point of the cell's own unit
/// square (it has cdf step levels per axis: 2^24 for a cell holding all the light).
///
/// Exactness: the CDFs are integers on the 2^24 grid (see guided_cdf_view), so probability()
/// is exactly the product of the two steps that sample() inverts: the reported probabilities
/// are those of sampling (a cell whose weight rounds away gets probability 0, honestly
/// reported).
class grid_distribution {
  public:
    grid_distribution() = default;
    grid_distribution(std::span<const double> weights, int width);

    struct sample_result {
        int index;
        vec2 u_cell;  // the point's place in the cell, in [0, 1)^2
    };
    sample_result sample(vec2 u) const {
        float ky = u.y * 0x1p24f, kx = u.x * 0x1p24f;  // exact: a power-of-two scale
        int row = marginal().find(uint32_t(ky));
        guided_cdf_view c = conditional(row);
        int col = c.find(uint32_t(kx));
        const uint32_t* m = marginal_cdf_.data();
        return {row * width_ + col,
                {remainder(kx, c.cdf[col], c.cdf[col + 1]), remainder(ky, m[row], m[row + 1])}};
    }
    /// Reads the guide entry that sample(u) reads in its row (the marginal's tables are small
    /// and stay in cache) and starts loading the CDF entry the scan starts at; returns the cell
    /// there, the cell sample(u) gives or one just before it.
    int prefetch_cdf(vec2 u) const {
        int row = marginal().find(uint32_t(u.y * 0x1p24f));
        uint32_t i = conditional_guide_[guide_offset(row) + (uint32_t(u.x * 0x1p24f) >> guide_shift_)];
        prefetch(&conditional_cdf_[size_t(row) * size_t(width_ + 1) + i]);
        return row * width_ + int(i);
    }
    float probability(int index) const { return probabilities_[size_t(index)]; }
    int size() const { return int(probabilities_.size()); }
    double total() const { return total_; }

  private:
    // The place of k within the CDF step [lo, hi), in [0, 1).
    static float remainder(float k, uint32_t lo, uint32_t hi) {
        return std::min((k - float(lo)) / float(hi - lo), 0x1.fffffep-1f);
    }
    guided_cdf_view marginal() const {
        return {marginal_cdf_.data(), marginal_guide_.data(), marginal_shift_};
    }
    guided_cdf_view conditional(int row) const {
        return {&conditional_cdf_[size_t(row) * size_t(width_ + 1)], &conditional_guide_[guide_offset(row)],
                guide_shift_};
    }
    size_t guide_offset(int row) const { return size_t(row) << (24 - guide_shift_); }

    int width_ = 0, height_ = 0;
    std::vector<uint32_t> marginal_cdf_, marginal_guide_;
    int marginal_shift_ = 24;
    // read at random: huge pages
    std::vector<uint32_t, huge_page_allocator<uint32_t>> conditional_cdf_, conditional_guide_;
    int guide_shift_ = 24;
    std::vector<float> probabilities_;
    double total_ = 0;
};

}  // namespace iblab
