// Chi-square tests of env_sampler (Mitsuba's method): a million samples binned over (phi, z), the
// direction's azimuth and cosine, against the integral of the pdf over each bin. For lat-long maps
// the expected counts are exact: the pdf is constant over a texel's (phi, z) rectangle. Beside the
// chi-square: the pdf of a sample is the pdf() of its direction, the pdf integrates to one, and no
// sample lands in a texel without light.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "renderer/env_sampling.h"
#include "renderer/rng.h"
#include "scene/envmap.h"
#include "tests/chi2.h"

namespace iblab {
namespace {

constexpr double pi_d = std::numbers::pi;
constexpr int sample_count = 1000000;
constexpr double alpha = 0.01;

// Bins uniform in phi = atan2(z, x) and in the cosine y of a world direction over a rectangle of
// the (phi, y) plane, so that a bin's solid angle is its area.
struct phi_z_grid {
    int nphi, nz;
    double phi0 = -pi_d, phi1 = pi_d, z0 = -1, z1 = 1;

    int cells() const { return nphi * nz; }
    double dphi() const { return (phi1 - phi0) / nphi; }
    double dz() const { return (z1 - z0) / nz; }
    // -1 outside the rectangle
    int bin(vec3 d) const {
        double phi = std::atan2(double(d.z), double(d.x)), z = double(d.y);
        int i = int(std::floor((phi - phi0) / dphi())), j = int(std::floor((z - z0) / dz()));
        if (i == nphi && phi <= phi1) i = nphi - 1;  // the upper edges belong to the grid
        if (j == nz && z <= z1) j = nz - 1;
        if (i < 0 || i >= nphi || j < 0 || j >= nz) return -1;
        return j * nphi + i;
    }
};

// The oracle's texel probabilities: average RGB times the exact solid angle, normalized.
std::vector<double> latlong_texel_probabilities(const envmap& env) {
    std::vector<double> p(size_t(env.texel_count()));
    double total = 0;
    for (int i = 0; i < env.texel_count(); ++i) {
        vec3 t = env.texels[size_t(i)];
        int row = i / env.width;
        double solid_angle = 2 * pi_d / env.width *
                             (std::cos(pi_d * row / env.height) - std::cos(pi_d * (row + 1) / env.height));
        p[size_t(i)] = (double(t.x) + double(t.y) + double(t.z)) / 3 * solid_angle;
        total += p[size_t(i)];
    }
    for (double& v : p) v /= total;
    return p;
}

// Adds weight * (overlap length) / (interval length) of [a, b] with each of n bins of [lo, hi].
template <class F>
void for_each_overlap(double a, double b, double lo, double hi, int n, F add) {
    double width = (hi - lo) / n;
    int first = std::max(0, int(std::floor((a - lo) / width))),
        last = std::min(n - 1, int(std::floor((b - lo) / width)));
    for (int k = first; k <= last; ++k) {
        double overlap = std::min(b, lo + (k + 1) * width) - std::max(a, lo + k * width);
        if (overlap > 0) add(k, overlap);
    }
}

// Exact bin probabilities of a lat-long map's pdf, in world (phi, z): each texel's probability
// spread evenly over its (phi, z) rectangle, the rectangle turned by the map's rotation
// (phi_world = phi_map - rotation, counter-clockwise about +Y) and cut by the phi = +-pi seam.
std::vector<double> latlong_bin_probabilities(const envmap& env, const phi_z_grid& grid) {
    std::vector<double> texel_p = latlong_texel_probabilities(env), bins(size_t(grid.cells()), 0.0);
    double rotation = double(env.rotation_deg) * pi_d / 180;
    for (int texel = 0; texel < env.texel_count(); ++texel) {
        double p = texel_p[size_t(texel)];
        if (p == 0) continue;
        int col = texel % env.width, row = texel / env.width;
        double phi_a = 2 * pi_d * (double(col) / env.width - 0.5) - rotation;
        double phi_b = phi_a + 2 * pi_d / env.width;
        double z_a = std::cos(pi_d * (row + 1) / env.height), z_b = std::cos(pi_d * row / env.height);
        double area = (phi_b - phi_a) * (z_b - z_a);
        // The rectangle, wrapped into [-pi, pi): at most two pieces.
        double shift = std::floor((phi_a + pi_d) / (2 * pi_d)) * 2 * pi_d;
        phi_a -= shift;
        phi_b -= shift;
        auto add_piece = [&](double a, double b) {
            for_each_overlap(z_a, z_b, grid.z0, grid.z1, grid.nz, [&](int j, double z_overlap) {
                for_each_overlap(a, b, grid.phi0, grid.phi1, grid.nphi, [&](int i, double phi_overlap) {
                    bins[size_t(j * grid.nphi + i)] += p * phi_overlap * z_overlap / area;
                });
            });
        };
        add_piece(phi_a, std::min(phi_b, pi_d));
        if (phi_b > pi_d) add_piece(-pi_d, phi_b - 2 * pi_d);
    }
    return bins;
}

// Bin probabilities of any map by the midpoint rule on k x k points of each bin.
std::vector<double> numeric_bin_probabilities(const env_sampler& sampler, const phi_z_grid& grid, int k) {
    std::vector<double> bins(size_t(grid.cells()), 0.0);
    double dphi = grid.dphi() / k, dz = grid.dz() / k;
    for (int j = 0; j < grid.nz * k; ++j) {
        double z = grid.z0 + (j + 0.5) * dz, r = std::sqrt(std::max(0.0, 1 - z * z));
        for (int i = 0; i < grid.nphi * k; ++i) {
            double phi = grid.phi0 + (i + 0.5) * dphi;
            vec3 d{float(r * std::cos(phi)), float(z), float(r * std::sin(phi))};
            bins[size_t((j / k) * grid.nphi + i / k)] += double(sampler.pdf(d)) * dphi * dz;
        }
    }
    return bins;
}

// What a million samples did: counts per bin (the last cell: outside the grid), the samples that
// came back empty, and every sample that breaks the pdf's or the lookup's agreement with it.
struct sample_run {
    std::vector<double> counts;
    int failed = 0;
    int pdf_mismatches = 0, dark_texels = 0, radiance_mismatches = 0;
    std::string first_problem;
};

sample_run draw_samples(const env_sampler& sampler, const envmap& env, const phi_z_grid& grid,
                        uint64_t seed) {
    sample_run run;
    run.counts.assign(size_t(grid.cells()) + 1, 0.0);
    pcg32 rng(seed, 17);
    for (int n = 0; n < sample_count; ++n) {
        vec2 u{to_unit_float(rng.next()), to_unit_float(rng.next())};
        auto s = sampler.sample(u);
        if (!s) {
            ++run.failed;
            continue;
        }
        int b = grid.bin(s->wi);
        run.counts[b < 0 ? size_t(grid.cells()) : size_t(b)] += 1;
        auto note = [&](int& counter, const char* what) {
            if (counter++ == 0 && run.first_problem.empty())
                run.first_problem =
                    fmt::format("{} at u_point = ({:a}, {:a}): wi = ({}, {}, {}), texel {}", what, u.x, u.y,
                                s->wi.x, s->wi.y, s->wi.z, texel_index(env, map_from_world(env, s->wi)));
        };
        float pdf = sampler.pdf(s->wi);
        if (!(std::abs(pdf - s->pdf) <= 1e-4f * s->pdf))
            note(run.pdf_mismatches, "pdf() differs from the sample's pdf");
        vec3 looked_up = env_radiance(env, s->wi);
        if (is_black(looked_up)) note(run.dark_texels, "the direction looks up a black texel");
        if (!(looked_up.x == s->radiance.x && looked_up.y == s->radiance.y && looked_up.z == s->radiance.z))
            note(run.radiance_mismatches, "the direction looks up another radiance");
    }
    return run;
}

// Chi-square of a run's samples against bin probabilities, given the probability `mass` of a
// sample not coming back empty (1, or the part of the sphere an angular map covers); what the
// grid misses is expected in the last cell. Empty samples are checked apart.
testing::chi2_result chi2_of(const sample_run& run, const std::vector<double>& probabilities, double mass,
                             const char* name) {
    std::vector<double> expected;
    double inside = 0, samples = sample_count - run.failed;
    for (double p : probabilities) {
        expected.push_back(p / mass * samples);
        inside += p;
    }
    expected.push_back(std::max(0.0, mass - inside) / mass * samples);
    testing::chi2_result r = testing::chi2_test(run.counts, expected);
    std::printf("  chi2 %s: %s\n", name, r.summary.c_str());
    return r;
}

void expect_consistent(const sample_run& run) {
    EXPECT_EQ(run.pdf_mismatches, 0) << run.first_problem;
    EXPECT_EQ(run.dark_texels, 0) << run.first_problem;
    EXPECT_EQ(run.radiance_mismatches, 0) << run.first_problem;
}

// Draws a million samples of a lat-long map and tests them against the exact bin probabilities.
void expect_latlong_chi2(const envmap& env, const phi_z_grid& grid, const char* name, uint64_t seed) {
    env_sampler sampler(env);
    sample_run run = draw_samples(sampler, env, grid, seed);
    // pdf() integrates to one, so a sample that comes back empty is light lost: a bias.
    EXPECT_EQ(run.failed, 0) << name << ": samples came back empty, light the render would miss";
    expect_consistent(run);
    testing::chi2_result r = chi2_of(run, latlong_bin_probabilities(env, grid), 1, name);
    EXPECT_GT(r.p_value, alpha) << name << ": " << r.summary;
}

// The integral of pdf over the sphere by the midpoint rule on k x k points of each texel's (phi, z)
// rectangle: exact for a pdf that is constant over texels, whatever their size. The points are
// turned into the world by the map's rotation, worked out here, not by world_from_map.
double latlong_pdf_integral(const env_sampler& sampler, const envmap& env, int k) {
    double rotation = double(env.rotation_deg) * pi_d / 180, sum = 0;
    for (int row = 0; row < env.height; ++row) {
        double z_a = std::cos(pi_d * (row + 1) / env.height), z_b = std::cos(pi_d * row / env.height);
        double dz = (z_b - z_a) / k, dphi = 2 * pi_d / (env.width * k);
        for (int j = 0; j < k; ++j) {
            double z = z_a + (j + 0.5) * dz, r = std::sqrt(std::max(0.0, 1 - z * z));
            for (int i = 0; i < env.width * k; ++i) {
                double phi = -pi_d + (i + 0.5) * dphi - rotation;
                sum += double(sampler.pdf({float(r * std::cos(phi)), float(z), float(r * std::sin(phi))})) *
                       dphi * dz;
            }
        }
    }
    return sum;
}

envmap latlong_map(int width, int height, vec3 value = vec3(0)) {
    envmap env;
    env.width = width;
    env.height = height;
    env.texels.assign(size_t(width) * height, value);
    return env;
}

envmap sunrise() {
    return load_envmap(std::string(IBLAB_TEST_DATA) + "/sunrise.exr", "latlong");
}

// Bins that cut across texels rather than following their edges.
const phi_z_grid coarse_grid{37, 23};

TEST(env_sampling, chi2_one_lit_texel) {
    const int col = 37, row = 6;
    envmap env = latlong_map(100, 10);
    env.texels[size_t(row * 100 + col)] = {1, 2, 3};
    expect_latlong_chi2(env, coarse_grid, "one lit texel, 37 x 23 bins", 1);

    // Bins finer than the texel over it and a margin around it: uniform in (phi, z) inside, and
    // nothing outside.
    double phi_a = 2 * pi_d * (col / 100.0 - 0.5), phi_b = 2 * pi_d * ((col + 1) / 100.0 - 0.5);
    double z_a = std::cos(pi_d * (row + 1) / 10), z_b = std::cos(pi_d * row / 10);
    double phi_margin = 0.1 * (phi_b - phi_a), z_margin = 0.1 * (z_b - z_a);
    phi_z_grid fine{9, 7, phi_a - phi_margin, phi_b + phi_margin, z_a - z_margin, z_b + z_margin};
    expect_latlong_chi2(env, fine, "one lit texel, 9 x 7 bins over it", 2);

    env_sampler sampler(env);
    EXPECT_NEAR(latlong_pdf_integral(sampler, env, 4), 1, 1e-3);
}

TEST(env_sampling, chi2_constant_100x100) {
    envmap env = latlong_map(100, 100, vec3(1));
    expect_latlong_chi2(env, coarse_grid, "constant 100 x 100", 3);
    env_sampler sampler(env);
    EXPECT_NEAR(latlong_pdf_integral(sampler, env, 2), 1, 1e-3);
    // Constant radiance: the pdf is uniform over the sphere, 1 / (4 pi).
    EXPECT_NEAR(sampler.pdf(normalize({0.3f, -0.8f, 0.1f})), 1 / (4 * pi_d), 1e-6);
}

TEST(env_sampling, chi2_constant_3x2) {
    // Texels far larger than the bins: a hemisphere in three wedges each.
    envmap env = latlong_map(3, 2, vec3(0.5f));
    expect_latlong_chi2(env, coarse_grid, "constant 3 x 2", 4);
    env_sampler sampler(env);
    EXPECT_NEAR(latlong_pdf_integral(sampler, env, 64), 1, 1e-3);
}

TEST(env_sampling, chi2_sunrise) {
    envmap env = sunrise();
    expect_latlong_chi2(env, coarse_grid, "sunrise.exr", 5);
    env_sampler sampler(env);
    EXPECT_NEAR(latlong_pdf_integral(sampler, env, 1), 1, 1e-3);
}

TEST(env_sampling, chi2_sunrise_rotated) {
    envmap env = sunrise();
    env.rotation_deg = 30;
    expect_latlong_chi2(env, coarse_grid, "sunrise.exr turned 30 degrees", 6);
    env_sampler sampler(env);
    EXPECT_NEAR(latlong_pdf_integral(sampler, env, 1), 1, 1e-3);

    // pdf() of a world direction is the density of the texel the rotation brings it to: the
    // brightest texel, seen from its world direction (phi_world = phi_map - 30 degrees).
    std::vector<double> p = latlong_texel_probabilities(env);
    int sun = int(std::max_element(p.begin(), p.end()) - p.begin());
    int col = sun % env.width, row = sun / env.width;
    double phi = 2 * pi_d * ((col + 0.5) / env.width - 0.5) - pi_d / 6,
           theta = pi_d * (row + 0.5) / env.height;
    vec3 world{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
               float(std::sin(theta) * std::sin(phi))};
    double solid_angle = texel_solid_angle(env, sun);
    EXPECT_NEAR(double(sampler.pdf(world)) * solid_angle / p[size_t(sun)], 1, 1e-4);
}

// Light only at the seam or the pole: every sample stays in the lit texels.
TEST(env_sampling, no_leaks_past_seam_or_pole) {
    struct lit_case {
        const char* name;
        bool (*lit)(int col, int row, int width, int height);
    };
    const lit_case cases[] = {
        {"column 0", [](int col, int, int, int) { return col == 0; }},
        {"last column", [](int col, int, int width, int) { return col == width - 1; }},
        {"top row", [](int, int row, int, int) { return row == 0; }},
        {"bottom row", [](int, int row, int, int height) { return row == height - 1; }},
    };
    uint64_t seed = 10;
    for (const lit_case& c : cases) {
        SCOPED_TRACE(c.name);
        envmap env = latlong_map(64, 32);
        for (int row = 0; row < 32; ++row)
            for (int col = 0; col < 64; ++col)
                if (c.lit(col, row, 64, 32)) env.texels[size_t(row * 64 + col)] = {1, 1 + float(row % 3), 1};
        env_sampler sampler(env);
        sample_run run = draw_samples(sampler, env, coarse_grid, seed++);
        EXPECT_EQ(run.failed, 0) << "samples came back empty, light the render would miss";
        expect_consistent(run);
    }
}

TEST(env_sampling, black_map_gives_no_samples) {
    envmap env = latlong_map(8, 4);
    env_sampler sampler(env);
    EXPECT_TRUE(sampler.empty());
    EXPECT_FALSE(sampler.sample({0.3f, 0.6f}).has_value());
    EXPECT_EQ(sampler.pdf({0, 1, 0}), 0);
}

// pdf() is finite and positive in every direction of a map lit everywhere: the axes, signed
// zeros, and the angular map's -Z, where the density of its rim texels grows without bound.
TEST(env_sampling, pdf_finite_and_positive_everywhere) {
    envmap cube, angular;
    cube.layout = env_layout::cube;
    angular.layout = env_layout::angular;
    cube.width = cube.height = 4;
    angular.width = angular.height = 16;
    cube.texels.assign(6 * 16, vec3(1));
    angular.texels.assign(256, vec3(1));
    std::vector<vec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},      {0, -1, 0},
                                    {0, 0, 1}, {0, 0, -1}, {-0.0f, 0, -1}, {0, -0.0f, 1}};
    for (float e : {1e-8f, 1e-6f, 1e-4f, 1e-3f})
        for (vec3 d : {vec3{e, 0, -1}, vec3{0, -e, -1}, vec3{e, e, -1}, vec3{-e, e, 1}})
            directions.push_back(normalize(d));
    pcg32 rng(4, 4);
    for (int k = 0; k < 10000; ++k)
        directions.push_back(normalize({2 * to_unit_float(rng.next()) - 1, 2 * to_unit_float(rng.next()) - 1,
                                        2 * to_unit_float(rng.next()) - 1}));
    for (const envmap* env : {&cube, &angular}) {
        env_sampler sampler(*env);
        for (vec3 d : directions) {
            float pdf = sampler.pdf(d);
            ASSERT_TRUE(std::isfinite(pdf) && pdf > 0) << to_string(env->layout) << ": pdf " << pdf << " at ("
                                                       << d.x << ", " << d.y << ", " << d.z << ")";
        }
    }
    envmap latlong = latlong_map(16, 8, vec3(1));
    env_sampler sampler(latlong);
    for (vec3 d : directions) EXPECT_NEAR(sampler.pdf(d), 1 / (4 * pi_d), 1e-6);
}

// A map with random texels, a tenth of them black (cells of zero probability to skip).
envmap random_map(env_layout layout, int n, uint64_t seed) {
    envmap env;
    env.layout = layout;
    env.width = env.height = n;
    pcg32 rng(seed, 3);
    int count = n * n * (layout == env_layout::cube ? 6 : 1);
    for (int i = 0; i < count; ++i) {
        float scale =
            to_unit_float(rng.next()) < 0.1f ? 0.0f : 10 * std::pow(to_unit_float(rng.next()), 3.0f);
        env.texels.push_back(
            vec3{to_unit_float(rng.next()), to_unit_float(rng.next()), to_unit_float(rng.next())} * scale);
    }
    return env;
}

// Cube and angular maps: bins over (phi, z) against a numerical integral of pdf() over each.
void expect_numeric_chi2(const envmap& env, const char* name, uint64_t seed) {
    env_sampler sampler(env);
    const phi_z_grid grid{16, 8};
    sample_run run = draw_samples(sampler, env, grid, seed);
    expect_consistent(run);
    // The pdf integrates to one; for an angular map, to one less the part of its rim texels
    // outside the disk, whose points come back empty.
    double integral = 0;
    for (double p : numeric_bin_probabilities(sampler, phi_z_grid{256, 128}, 8)) integral += p;
    if (env.layout == env_layout::cube) {
        EXPECT_NEAR(integral, 1, 1e-3) << name;
        EXPECT_EQ(run.failed, 0) << name;
    } else {
        EXPECT_NEAR(integral, 1 - double(run.failed) / sample_count, 1e-3) << name;
        EXPECT_LT(run.failed, sample_count / 1000) << name;
    }
    // Fine: a cube face's texel columns are lines of constant phi, so the midpoint rule's error
    // along them does not average out (at 32 x 32 points it reached 5 % of a bin; at 128 x 128
    // it stays under 1 %, against the 1.1 % of a bin's statistical spread).
    std::vector<double> probabilities = numeric_bin_probabilities(sampler, grid, 128);
    testing::chi2_result r = chi2_of(run, probabilities, integral, name);
    EXPECT_GT(r.p_value, alpha) << name << ": " << r.summary;
}

TEST(env_sampling, chi2_cube) {
    envmap env = random_map(env_layout::cube, 8, 21);
    expect_numeric_chi2(env, "cube 8 x 8 x 6", 7);
}

TEST(env_sampling, chi2_angular) {
    envmap env = random_map(env_layout::angular, 64, 22);
    expect_numeric_chi2(env, "angular 64 x 64", 8);
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

// Sampling skips its lookup check for points well inside a texel: that must hold on large maps
// too, where texels are small, and with a rotation.
TEST(env_sampling, samples_look_up_their_texel_on_a_large_rotated_map) {
    envmap env = constant_envmap(vec3(1), 4096, 2048);
    pcg32 values(3, 4);
    for (vec3& t : env.texels) t = vec3(0.1f + to_unit_float(values.next()));
    for (float rotation : {37.0f}) {
        env.rotation_deg = rotation;
        env_sampler sampler(env);
        sample_run run = draw_samples(sampler, env, phi_z_grid{8, 8}, 9);
        EXPECT_EQ(run.failed, 0) << rotation;
        expect_consistent(run);
    }
}

// A packet's samples begun together (begin_samples, in batches of its own size and more) are
// the samples sample() draws one at a time, bit for bit.
TEST(env_sampling, samples_begun_together_are_those_drawn_alone) {
    envmap env = sunrise();
    env.rotation_deg = 30;
    env_sampler sampler(env);
    pcg32 rng(5, 6);
    std::vector<vec2> u(45);
    for (vec2& v : u) v = {to_unit_float(rng.next()), to_unit_float(rng.next())};
    for (size_t n : {size_t(1), size_t(16), size_t(45)}) {
        std::vector<env_sampler::begun_sample> begun(n);
        sampler.begin_samples(std::span(u).first(n), begun);
        for (size_t i = 0; i < n; ++i) {
            SCOPED_TRACE(::testing::Message() << "sample " << i << " of " << n);
            std::optional<env_sampler::sample_result> together = sampler.finish_sample(begun[i]);
            std::optional<env_sampler::sample_result> alone = sampler.sample(u[i]);
            ASSERT_EQ(together.has_value(), alone.has_value());
            if (!alone) continue;
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(together->wi[c], alone->wi[c]);
                EXPECT_EQ(together->radiance[c], alone->radiance[c]);
            }
            EXPECT_EQ(together->pdf, alone->pdf);
        }
    }
}

}  // namespace
}  // namespace iblab
