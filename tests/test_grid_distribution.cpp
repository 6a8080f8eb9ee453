// grid_distribution, the hierarchical warp that picks an environment map's texel: what it
// promises beside the chi-square tests of env_sampler (test_env_sampling.cpp). The cells and
// the blocks the halvings make are each reached from one rectangle of the unit square, whose
// area is the reported probability; cells without weight are never reached.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "renderer/rng.h"
#include "renderer/sampling.h"

namespace iblab {
namespace {

// Weights with zeros among them, about a third of the cells, and a range of 1e4.
std::vector<double> random_weights(int width, int height, uint64_t seed) {
    pcg32 rng(seed, 3);
    std::vector<double> w(size_t(width) * size_t(height));
    for (double& v : w) {
        float a = to_unit_float(rng.next()), b = to_unit_float(rng.next());
        v = a < 0.33f ? 0.0 : std::pow(10.0, 4.0 * double(b));
    }
    return w;
}

// Probes of the unit square on a regular grid of side n (n a power of two, points on the
// sampler's 2^-24 grid), and what each probe samples.
struct probe_map {
    int n;
    std::vector<grid_distribution::sample_result> at;
    probe_map(const grid_distribution& d, int side) : n(side) {
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) at.push_back(d.sample({float(i) / float(n), float(j) / float(n)}));
    }
    const grid_distribution::sample_result& operator()(int i, int j) const {
        return at[size_t(j) * size_t(n) + size_t(i)];
    }
};

// The probes that land in a set of cells fill a rectangle of probes (none outside it lands in
// the set, every one inside does); returns the rectangle's probe counts, or {-1, -1} when the
// probes are not a rectangle. A set nothing lands in gives {0, 0}.
std::pair<int, int> probe_rectangle(const probe_map& probes, auto in_set) {
    int x0 = probes.n, x1 = -1, y0 = probes.n, y1 = -1;
    for (int j = 0; j < probes.n; ++j)
        for (int i = 0; i < probes.n; ++i)
            if (in_set(probes(i, j).index)) {
                x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
            }
    if (x1 < 0) return {0, 0};
    for (int j = y0; j <= y1; ++j)
        for (int i = x0; i <= x1; ++i)
            if (!in_set(probes(i, j).index)) return {-1, -1};
    return {x1 - x0 + 1, y1 - y0 + 1};
}

TEST(grid_distribution, constant_weights_give_the_identity_warp) {
    grid_distribution d(std::vector<double>(8 * 4, 2.5), 8);
    pcg32 rng(7, 1);
    for (int n = 0; n < 10000; ++n) {
        vec2 u{to_unit_float(rng.next()), to_unit_float(rng.next())};
        grid_distribution::sample_result s = d.sample(u);
        int col = int(u.x * 8), row = int(u.y * 4);
        ASSERT_EQ(s.index, row * 8 + col) << u.x << " " << u.y;
        EXPECT_NEAR(s.u_cell.x, u.x * 8 - float(col), 1e-6);
        EXPECT_NEAR(s.u_cell.y, u.y * 4 - float(row), 1e-6);
    }
    for (int i = 0; i < 32; ++i) EXPECT_EQ(d.probability(i), 1.0f / 32);
}

TEST(grid_distribution, each_cell_is_reached_from_a_rectangle_whose_area_is_its_probability) {
    // 6 x 5 pads to 8 x 8: the padding, like the cells without weight, must never be reached.
    const int width = 6, height = 5, side = 512;
    std::vector<double> w = random_weights(width, height, 11);
    grid_distribution d(w, width);
    probe_map probes(d, side);
    double total = 0, sum = 0;
    for (double v : w) total += v;
    for (const auto& s : probes.at) {
        ASSERT_TRUE(s.index >= 0 && s.index < width * height);
        ASSERT_GT(w[size_t(s.index)], 0);
    }
    for (int cell = 0; cell < width * height; ++cell) {
        double p = d.probability(cell);
        sum += p;
        EXPECT_NEAR(p, w[size_t(cell)] / total, 1e-6 * (w[size_t(cell)] / total) + 1e-7) << cell;
        auto [nx, ny] = probe_rectangle(probes, [&](int i) { return i == cell; });
        ASSERT_GE(nx, 0) << "cell " << cell << " is not reached from a rectangle";
        // the rectangle spans nx probes, so its side is within one probe step of nx / side
        double step = 1.0 / side;
        double lower = std::max(0.0, (nx - 1) * step) * std::max(0.0, (ny - 1) * step);
        double upper = (nx + 1) * step * (ny + 1) * step;
        if (nx == 0) upper = step;  // a sliver between the probes: thinner than a step
        EXPECT_GE(p, lower) << cell;
        EXPECT_LE(p, upper) << cell;
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(grid_distribution, the_blocks_of_cells_it_halves_are_rectangles_of_the_unit_square) {
    // What keeps stratification: neighbouring cells are reached from one rectangle at every
    // scale. A marginal-and-conditional CDF warp fails this: a 2 x 2 block spans two rows, and
    // each row hands its two cells a stretch of u.x of its own.
    const int width = 16, height = 8;
    std::vector<double> w = random_weights(width, height, 5);
    grid_distribution d(w, width);
    probe_map probes(d, 1024);
    for (int block = 2; block <= 8; block *= 2)
        for (int by = 0; by < height; by += block)
            for (int bx = 0; bx < width; bx += block) {
                auto in_block = [&](int i) {
                    int x = i % width, y = i / width;
                    return x >= bx && x < bx + block && y >= by && y < by + block;
                };
                EXPECT_GE(probe_rectangle(probes, in_block).first, 0)
                    << block << " x " << block << " block at (" << bx << ", " << by << ")";
            }
}

TEST(grid_distribution, never_samples_a_cell_without_weight) {
    const int width = 7, height = 3;
    std::vector<double> w = random_weights(width, height, 23);
    w[0] = 1e-30;  // tiny beside the rest: it may round away, but must not take others' samples
    grid_distribution d(w, width);
    pcg32 rng(3, 9);
    std::vector<vec2> edges{
        {0, 0}, {0x1.fffffep-1f, 0x1.fffffep-1f}, {0, 0x1.fffffep-1f}, {0x1.fffffep-1f, 0}};
    for (int n = 0; n < 200000 + int(edges.size()); ++n) {
        vec2 u = n < int(edges.size()) ? edges[size_t(n)]
                                       : vec2{to_unit_float(rng.next()), to_unit_float(rng.next())};
        grid_distribution::sample_result s = d.sample(u);
        ASSERT_TRUE(s.index >= 0 && s.index < width * height);
        ASSERT_GT(d.probability(s.index), 0) << s.index;
        ASSERT_GT(w[size_t(s.index)], 0) << s.index;
        ASSERT_TRUE(s.u_cell.x >= 0 && s.u_cell.x < 1 && s.u_cell.y >= 0 && s.u_cell.y < 1);
    }
    for (int cell = 0; cell < width * height; ++cell) {
        if (w[size_t(cell)] == 0) {
            EXPECT_EQ(d.probability(cell), 0) << cell;
        }
    }
}

TEST(grid_distribution, a_black_grid_has_no_probability_and_samples_stay_inside) {
    grid_distribution d(std::vector<double>(5 * 3, 0.0), 5);
    EXPECT_EQ(d.total(), 0);
    pcg32 rng(1, 2);
    for (int n = 0; n < 1000; ++n) {
        grid_distribution::sample_result s = d.sample({to_unit_float(rng.next()), to_unit_float(rng.next())});
        ASSERT_TRUE(s.index >= 0 && s.index < 15);
        EXPECT_EQ(d.probability(s.index), 0);
    }
}

TEST(grid_distribution, one_cell_takes_every_point_as_it_is) {
    grid_distribution d(std::vector<double>{3.0}, 1);
    grid_distribution::sample_result s = d.sample({0.25f, 0.75f});
    EXPECT_EQ(s.index, 0);
    EXPECT_EQ(s.u_cell.x, 0.25f);
    EXPECT_EQ(s.u_cell.y, 0.75f);
    EXPECT_EQ(d.probability(0), 1.0f);
}

// Walks begun in step, as a packet's are (begin_samples), end where each point's walk on its
// own ends: no walk takes another's state or line, whatever the batch's size and the grid's
// shape (one cell; a single group of halvings; several, the first a partial one).
TEST(grid_distribution, walks_begun_together_end_where_each_alone_ends) {
    struct shape {
        int width, height;
    };
    for (shape g : {shape{1, 1}, shape{3, 2}, shape{37, 11}, shape{64, 32}, shape{1, 300}}) {
        grid_distribution d(random_weights(g.width, g.height, uint64_t(g.width * 1000 + g.height)), g.width);
        pcg32 rng(uint64_t(g.width), 7);
        std::vector<vec2> u{{0, 0}, {0x1.fffffep-1f, 0x1.fffffep-1f}};
        while (u.size() < 40) u.push_back({to_unit_float(rng.next()), to_unit_float(rng.next())});
        for (size_t n : {size_t(0), size_t(1), size_t(5), size_t(16), size_t(40)}) {
            SCOPED_TRACE(testing::Message() << g.width << " x " << g.height << ", " << n << " walks");
            std::vector<grid_distribution::walk> walks(n);
            d.begin_samples(std::span(u).first(n), walks);
            for (size_t i = 0; i < n; ++i) {
                grid_distribution::sample_result together = d.finish_sample(walks[i], u[i]);
                grid_distribution::sample_result alone = d.sample(u[i]);
                EXPECT_EQ(together.index, alone.index);
                EXPECT_EQ(together.order, alone.order);
                EXPECT_EQ(together.u_cell.x, alone.u_cell.x);
                EXPECT_EQ(together.u_cell.y, alone.u_cell.y);
            }
        }
    }
}

}  // namespace
}  // namespace iblab
