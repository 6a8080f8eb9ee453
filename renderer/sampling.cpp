#include "renderer/sampling.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.h"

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

namespace {

constexpr uint32_t grid_side = uint32_t(1) << 24;  // the sampler's floats: multiples of 2^-24

}  // namespace

grid_distribution::grid_distribution(std::span<const double> weights, int width) : width_(width) {
    IBLAB_CHECK(width > 0 && !weights.empty() && weights.size() % size_t(width) == 0);
    height_ = int(weights.size() / size_t(width));
    for (double w : weights) {
        IBLAB_CHECK(w >= 0 && std::isfinite(w));
        total_ += w;
    }
    // The grid is padded to powers of two and halved across its longer side first, x where the
    // sides are equal: the padding is then the upper side of halvings near the top, so the
    // cells' walk orders run low and the tables kept in that order are hardly larger than the
    // grid's own, for a 2:1 lat-long map as for a cube map's 1:6 stack of faces.
    int log_width = std::countr_zero(std::bit_ceil(unsigned(width_)));
    int log_height = std::countr_zero(std::bit_ceil(unsigned(height_)));
    IBLAB_CHECK(log_width <= 24 && log_height <= 24);  // a column and a row each get a grid step
    halvings_ = log_width + log_height;
    IBLAB_CHECK(halvings_ <= 32);  // walk orders fit 32 bits
    order_x_.assign(size_t(width_), 0);
    order_y_.assign(size_t(height_), 0);
    for (int h = 0, lw = log_width, lh = log_height; h < halvings_; ++h) {
        // halving h decides bit halvings_ - 1 - h of the order, and the highest bit of the
        // column or the row not yet decided
        bool x = lw >= lh;
        if (x) splits_x_ |= uint64_t(1) << h;
        int coordinate_bit = x ? --lw : --lh;
        uint32_t order_bit = uint32_t(1) << (halvings_ - 1 - h);
        std::vector<uint32_t>& order = x ? order_x_ : order_y_;
        for (size_t i = 0; i < order.size(); ++i)
            if ((i >> coordinate_bit) & 1) order[i] |= order_bit;
    }
    order_count_ = walk_order(width_ * height_ - 1) + 1;  // the last cell's order is the largest
    // The blocks at level h that hold a cell of the grid: their paths run to this count.
    auto blocks_at = [&](int h) { return ((order_count_ - 1) >> (halvings_ - h)) + 1; };

    int first = halvings_ % halvings_per_line;
    if (first == 0) first = std::min(halvings_, halvings_per_line);
    size_t lines = 0;
    for (int h = 0, n = first; h < halvings_; h += n, n = halvings_per_line) {
        group_first_.push_back(h);
        group_halvings_.push_back(n);
        group_offset_.push_back(lines);
        lines += blocks_at(h);  // one line per block the group starts at
    }
    thresholds_.assign(lines * size_t(line_entries), 0);

    // The weight of every block, by its path, level by level (a map that is black everywhere is
    // split as if uniform, so that sample() still lands in a cell of the grid); blocks past
    // blocks_at(h) are padding, of weight 0. The two finest levels are summed when asked for,
    // from the cells themselves: most of the memory, and it would be written only to be read once.
    std::vector<int> cell_at(order_count_, -1);  // padding: -1
    for (int i = 0; i < width_ * height_; ++i) cell_at[walk_order(i)] = i;
    auto cell_weight = [&](size_t p) {
        int cell = p < cell_at.size() ? cell_at[p] : -1;
        return cell < 0 ? 0.0 : total_ > 0 ? weights[size_t(cell)] : 1.0;
    };
    std::vector<std::vector<double>> block_weights(size_t(std::max(halvings_ - 1, 0)));
    auto weight = [&](int h, size_t p) {
        if (h == halvings_) return cell_weight(p);
        if (h == halvings_ - 1) return cell_weight(2 * p) + cell_weight(2 * p + 1);
        const std::vector<double>& level = block_weights[size_t(h)];
        return p < level.size() ? level[p] : 0.0;
    };
    for (int h = halvings_ - 2; h >= 0; --h) {
        std::vector<double> level(blocks_at(h));
        for (size_t p = 0; p < level.size(); ++p) level[p] = weight(h + 1, 2 * p) + weight(h + 1, 2 * p + 1);
        block_weights[size_t(h)] = std::move(level);
    }
    // Top down: each block's rectangle on the integer grid and the threshold that splits it;
    // a cell's probability is the area of its rectangle.
    probabilities_.assign(weights.size(), 0.0f);
    auto set_probability = [&](size_t p, uint32_t wx, uint32_t wy) {
        int cell = p < cell_at.size() ? cell_at[p] : -1;
        if (cell >= 0 && total_ > 0)  // a black map: nothing to sample, probability 0 everywhere
            probabilities_[size_t(cell)] = float(double(wx) * double(wy) * 0x1p-48);
    };
    if (halvings_ == 0) set_probability(0, grid_side, grid_side);
    std::vector<std::pair<uint32_t, uint32_t>> sizes{{grid_side, grid_side}}, next;
    for (int h = 0, g = 0; h < halvings_; ++h) {
        if (g + 1 < int(group_first_.size()) && h == group_first_[size_t(g) + 1]) ++g;
        int depth = h - group_first_[size_t(g)];
        bool x = (splits_x_ >> h) & 1, last = h == halvings_ - 1;
        next.resize(last ? 0 : blocks_at(h + 1));
        for (size_t p = 0; p < sizes.size(); ++p) {
            auto [wx, wy] = sizes[p];
            uint32_t side = x ? wx : wy;
            double a = weight(h + 1, 2 * p), b = weight(h + 1, 2 * p + 1);
            uint32_t threshold = a + b > 0 ? uint32_t(std::llround(double(side) * (a / (a + b)))) : side / 2;
            size_t line = group_offset_[size_t(g)] + (p >> depth);
            size_t entry = ((size_t(1) << depth) - 1) + (p & ((size_t(1) << depth) - 1));
            thresholds_[line * size_t(line_entries) + entry] = threshold;
            std::pair<uint32_t, uint32_t> lower = x ? std::pair{threshold, wy} : std::pair{wx, threshold};
            std::pair<uint32_t, uint32_t> upper =
                x ? std::pair{wx - threshold, wy} : std::pair{wx, wy - threshold};
            if (last) {
                set_probability(2 * p, lower.first, lower.second);
                set_probability(2 * p + 1, upper.first, upper.second);
                continue;
            }
            next[2 * p] = lower;
            if (2 * p + 1 < next.size()) next[2 * p + 1] = upper;
        }
        sizes.swap(next);
    }
}

namespace {

// One halving of one axis: k, the point's place in the block's side of `side` grid steps, goes
// to the upper part (returned 1) or the lower one. Written with masks, not branches: which part
// is the sampler's to say, and a branch on it is mispredicted half the time.
inline uint32_t halve(uint32_t threshold, uint32_t& k, uint32_t& side, uint32_t& index) {
    uint32_t upper = uint32_t(k >= threshold);
    uint32_t mask = 0u - upper;
    k -= threshold & mask;
    side = ((side - threshold) & mask) | (threshold & ~mask);
    index = 2 * index + upper;
    return upper;
}

}  // namespace

[[gnu::always_inline]] inline void grid_distribution::descend(walk& w) const {
    const uint32_t* line = line_of(w, w.group);
    int n = group_halvings_[size_t(w.group)];
    uint64_t axes = splits_x_ >> group_first_[size_t(w.group)];  // bit d: halving d splits x
    // in locals, so that the chain of halvings stays in registers
    uint32_t kx = w.kx, ky = w.ky, wx = w.wx, wy = w.wy, ix = uint32_t(w.ix), iy = uint32_t(w.iy), entry = 0;
    for (int d = 0; d < n; ++d) {
        uint32_t threshold = line[entry];
        uint32_t upper = (axes >> d) & 1  // the same for every sample: well predicted
                             ? halve(threshold, kx, wx, ix)
                             : halve(threshold, ky, wy, iy);
        entry = 2 * entry + 1 + upper;
    }
    w = {kx, ky, wx, wy, int(ix), int(iy), (w.line << n) + (entry - ((uint32_t(1) << n) - 1)), w.group + 1};
}

grid_distribution::walk grid_distribution::begin_sample(vec2 u) const {
    walk w;
    begin_samples({&u, 1}, {&w, 1});
    return w;
}

void grid_distribution::begin_samples(std::span<const vec2> u, std::span<walk> walks) const {
    IBLAB_CHECK(walks.size() == u.size());
    auto grid_point = [](float v) { return std::min(uint32_t(std::max(v, 0.0f) * 0x1p24f), grid_side - 1); };
    for (size_t i = 0; i < u.size(); ++i)
        walks[i] = {grid_point(u[i].x), grid_point(u[i].y), grid_side, grid_side};
    int last = int(group_first_.size()) - 1;
    for (int group = 0; group < last; ++group)
        for (walk& w : walks) {
            descend(w);
            prefetch(line_of(w, w.group));
        }
    if (last == 0)
        for (const walk& w : walks) prefetch(line_of(w, last));
}

grid_distribution::sample_result grid_distribution::finish_sample(walk w, vec2 u) const {
    while (w.group < int(group_first_.size())) descend(w);
    // the place of u in the cell's rectangle, the fraction of u's grid step included
    auto place = [](float v, uint32_t k, uint32_t side) {
        float step = std::max(v, 0.0f) * 0x1p24f;
        float within = float(k) + (step - std::floor(step));
        return std::min(within / float(side), 0x1.fffffep-1f);
    };
    // after the last line, w.line is the walk's whole path: the cell's walk order
    return {w.iy * width_ + w.ix, {place(u.x, w.kx, w.wx), place(u.y, w.ky, w.wy)}, w.line};
}

}  // namespace iblab
