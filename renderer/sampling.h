// Warps from the unit square with their pdfs, and a piecewise-constant distribution over a grid.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/huge_pages.h"
#include "core/math.h"
#include "core/prefetch.h"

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

/// A discrete distribution over the cells of a row-major grid proportional to non-negative
/// weights, sampled by a hierarchical warp (Clarberg et al. 2005, "Wavelet importance
/// sampling", section 4): the grid, padded with empty cells to powers of two, is halved again
/// and again, across its longer side first, and at each halving the point of the unit square
/// goes to the half it falls in, the square split between the halves in proportion to their
/// weights. So every block of cells that a halving makes is reached from one rectangle of the
/// unit square, and a stratified point set lands stratified on the blocks at every scale: the
/// cells of a region of the map are near each other in u whatever the map looks like, where a
/// marginal and conditional CDF warp hands neighbouring rows unrelated stretches of u.x (it
/// left diffuse_sunlit's direct light 1.26x noisier per sample at 64 spp and 1.15x at 256,
/// against the same Cycles renders in bench_cycles). What is left of u inside the cell's
/// rectangle is returned as a point of the cell's own unit square.
///
/// Exactness: the rectangles are integer ones on the 2^24 x 2^24 grid of the sampler's uniform
/// floats, each halving a threshold on that grid, so probability() is exactly the area of the
/// rectangle that sample() maps to the cell: the reported probabilities are those of sampling
/// (a cell whose weight rounds away gets probability 0, honestly reported).
///
/// Layout: the thresholds of four consecutive halvings below a block (15 of them) share one
/// 64-byte line, so that a sample of a 1024 x 512 grid (19 halvings) reads five lines, the
/// first ones shared by many samples and in cache.
class grid_distribution {
  public:
    grid_distribution() = default;
    grid_distribution(std::span<const double> weights, int width);

    struct sample_result {
        int index;
        vec2 u_cell;   // the point's place in the cell, in [0, 1)^2
        size_t order;  // the cell's walk_order()
    };
    /// A sample on its way down the table: the point's place in its block's rectangle (integer
    /// grid steps from the corner), the rectangle's size, the block's place in the padded grid,
    /// and the group of halvings whose line comes next.
    struct walk {
        uint32_t kx, ky, wx, wy;
        int ix = 0, iy = 0;
        size_t line = 0;  // within the group's lines
        int group = 0;
    };
    /// The first part of sample(u): every halving but the last line's, whose load it starts,
    /// so that a caller can overlap that line's latency with other work (the lines before it
    /// are shared by many samples and stay in cache).
    walk begin_sample(vec2 u) const;
    /// begin_sample for several points at once, the walks in step: each takes a group of
    /// halvings and starts loading its next line before any takes the next group, so that the
    /// lines of all the walks load at once (a walk on its own waits for each of its lines in
    /// turn). The walks are those begin_sample gives, point for point.
    void begin_samples(std::span<const vec2> u, std::span<walk> walks) const;
    /// The rest: the last line's halvings, the cell and u's place in it.
    sample_result finish_sample(walk w, vec2 u) const;
    sample_result sample(vec2 u) const { return finish_sample(begin_sample(u), u); }

    /// The cells in the order of the walk (the halvings' choices, read as a binary number), so
    /// that a caller can keep what it reads about a cell in that order: the cells of the last
    /// line a sample reads are then side by side, to be loaded with it. The orders run below
    /// order_count(), with gaps where the padding lies (none for a grid whose sides are powers
    /// of two).
    size_t walk_order(int index) const {
        return size_t(order_x_[size_t(index % width_)] | order_y_[size_t(index / width_)]);
    }
    size_t order_count() const { return order_count_; }
    /// The walk order of the first cell of the block a walk that stands before the last line
    /// ends in, and the number of its cells.
    size_t block_order(const walk& w) const {
        return group_halvings_.empty() ? 0 : w.line << group_halvings_.back();
    }
    size_t block_cells() const { return group_halvings_.empty() ? 1 : size_t(1) << group_halvings_.back(); }
    float probability(int index) const { return probabilities_[size_t(index)]; }
    int size() const { return int(probabilities_.size()); }
    double total() const { return total_; }

  private:
    static constexpr int halvings_per_line = 4, line_entries = 16;
    /// Applies the halvings of w's group to it, and moves it to the next group.
    void descend(walk& w) const;
    const uint32_t* line_of(const walk& w, int group) const {
        return &thresholds_[(group_offset_[size_t(group)] + w.line) * size_t(line_entries)];
    }

    int width_ = 0, height_ = 0;
    int halvings_ = 0;
    size_t order_count_ = 1;
    uint64_t splits_x_ = 0;  // bit h: halving h splits the x side (else the y side)
    // groups of consecutive halvings, one line per block the group starts at; the first group
    // holds what is left over from fours, so that the largest group is a full one
    std::vector<int> group_first_, group_halvings_;
    std::vector<size_t> group_offset_;  // in lines
    // read at random: huge pages
    std::vector<uint32_t, huge_page_allocator<uint32_t>> thresholds_;
    std::vector<float> probabilities_;
    std::vector<uint32_t> order_x_, order_y_;  // a column's and a row's bits of walk_order()
    double total_ = 0;
};

}  // namespace iblab
