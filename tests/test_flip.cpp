// LDR-FLIP and HDR-FLIP (compare/flip.h) against values worked out by hand from the papers'
// formulas (Andersson et al. 2020, 2021), and against the properties the papers state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <tuple>

#include "compare/flip.h"
#include "core/error.h"
#include "renderer/rng.h"
#include "tests/flip_oracle.h"

namespace {

using iblab::image;

constexpr double ppd = 67.0;

image flat(int w, int h, float value) {
    image im(w, h, 3);
    std::fill(im.data.begin(), im.data.end(), value);
    return im;
}

// A deterministic value in [0, 1) for (x, y, channel, seed).
float noise(int x, int y, int c, uint64_t seed) {
    uint64_t h = iblab::hash(iblab::hash(uint64_t(x), uint64_t(y)), uint64_t(c) + 16 * seed);
    return float(h >> 40) / float(1ull << 24);
}

// Smooth gradients plus a few sharp edges and some noise: something for both pipelines to see.
image textured(int w, int h, uint64_t seed) {
    image im(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                float v = 0.5f + 0.3f * std::sin(0.11f * float(x + 7 * c)) * std::cos(0.07f * float(y));
                if ((x / 16 + y / 16) % 2 == 0) v *= 0.6f;
                im.at(x, y, c) = std::clamp(v + 0.1f * (noise(x, y, c, seed) - 0.5f), 0.0f, 1.0f);
            }
    return im;
}

// A linear HDR image over about 2^-6 .. 2^8.
image textured_hdr(int w, int h, uint64_t seed) {
    image im = textured(w, h, seed);
    for (float& v : im.data) v = std::exp2(14 * v - 6);
    return im;
}

double mean(const image& im) {
    return std::accumulate(im.data.begin(), im.data.end(), 0.0) / double(im.data.size());
}

void expect_unit_interval(const image& e) {
    ASSERT_EQ(e.channels, 1);
    for (float v : e.data) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
    }
}

void expect_every_pixel_near(const image& e, double expected, double tolerance) {
    for (float v : e.data) ASSERT_NEAR(v, expected, tolerance);
}

// ---- oracle for flat grey pairs: tests/flip_oracle.h ----
using iblab::testing::flat_grey_flip;
using iblab::testing::lightness;
using iblab::testing::linear_from_srgb;

// ---- a plain LDR-FLIP in double, with the papers' 2D kernels applied directly ----
// The test oracle for the separable filters of compare/flip.cpp; slow, so for small images only.
using grid = std::vector<double>;  // w x h, row-major

grid convolve(const grid& in, int w, int h, const std::vector<double>& kernel, int r) {
    grid out(in.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int j = -r; j <= r; ++j)
                for (int i = -r; i <= r; ++i)
                    out[size_t(y * w + x)] +=
                        kernel[size_t((j + r) * (2 * r + 1) + i + r)] *
                        in[size_t(std::clamp(y + j, 0, h - 1) * w + std::clamp(x + i, 0, w - 1))];
    return out;
}

// positive weights sum to 1, negative to -1
void normalise_signed(std::vector<double>& k) {
    double positive = 0, negative = 0;
    for (double v : k) (v > 0 ? positive : negative) += v;
    for (double& v : k) v /= v > 0 ? positive : -negative;
}

image plain_ldr_flip(const image& reference, const image& test, double pixels_per_degree) {
    const double pi = 3.14159265358979323846;
    const double m[3][3] = {{0.4123908, 0.3575843, 0.1804808},
                            {0.2126390, 0.7151687, 0.0721923},
                            {0.0193308, 0.1191948, 0.9505322}};
    const double white[3] = {m[0][0] + m[0][1] + m[0][2], 1.0, m[2][0] + m[2][1] + m[2][2]};
    int w = reference.width, h = reference.height;
    // CSF kernels, one radius from the largest b
    int r = int(std::ceil(3 * std::sqrt(0.04 / (2 * pi * pi)) * pixels_per_degree));
    const std::vector<std::vector<std::pair<double, double>>> csf = {
        {{1, 0.0047}}, {{1, 0.0053}}, {{34.1, 0.04}, {13.5, 0.025}}};
    std::vector<std::vector<double>> csf_kernels;
    for (const auto& terms : csf) {
        std::vector<double> k;
        for (int j = -r; j <= r; ++j)
            for (int i = -r; i <= r; ++i) {
                double d2 = double(i * i + j * j) / (pixels_per_degree * pixels_per_degree), v = 0;
                for (auto [a, b] : terms) v += a * std::sqrt(pi / b) * std::exp(-pi * pi * d2 / b);
                k.push_back(v);
            }
        double sum = std::accumulate(k.begin(), k.end(), 0.0);
        for (double& v : k) v /= sum;
        csf_kernels.push_back(k);
    }
    // feature kernels
    double sigma = 0.5 * 0.082 * pixels_per_degree;
    int fr = int(std::ceil(3 * sigma));
    std::vector<double> edge_x, edge_y, point_x, point_y;
    for (int j = -fr; j <= fr; ++j)
        for (int i = -fr; i <= fr; ++i) {
            double g = std::exp(-(i * i + j * j) / (2 * sigma * sigma));
            edge_x.push_back(-i * g);
            edge_y.push_back(-j * g);
            point_x.push_back((i * i / (sigma * sigma) - 1) * g);
            point_y.push_back((j * j / (sigma * sigma) - 1) * g);
        }
    for (auto* k : {&edge_x, &edge_y, &point_x, &point_y}) normalise_signed(*k);

    struct prepared {
        grid l, a, b, edge, point;
    };
    auto prepare = [&](const image& im) {
        grid opponent[3], achromatic(size_t(w * h));
        for (grid& g : opponent) g.resize(size_t(w * h));
        for (int p = 0; p < w * h; ++p) {
            double rgb[3], xyz[3] = {0, 0, 0};
            for (int c = 0; c < 3; ++c) rgb[c] = linear_from_srgb(im.data[size_t(3 * p + c)]);
            for (int i = 0; i < 3; ++i)
                for (int c = 0; c < 3; ++c) xyz[i] += m[i][c] * rgb[c] / white[i];
            opponent[0][size_t(p)] = 116 * xyz[1] - 16;
            opponent[1][size_t(p)] = 500 * (xyz[0] - xyz[1]);
            opponent[2][size_t(p)] = 200 * (xyz[1] - xyz[2]);
            achromatic[size_t(p)] = xyz[1];
        }
        for (int c = 0; c < 3; ++c) opponent[c] = convolve(opponent[c], w, h, csf_kernels[size_t(c)], r);
        prepared out{grid(size_t(w * h)), grid(size_t(w * h)), grid(size_t(w * h)), {}, {}};
        for (int p = 0; p < w * h; ++p) {
            double yn = (opponent[0][size_t(p)] + 16) / 116;
            double xyz[3] = {(yn + opponent[1][size_t(p)] / 500) * white[0], yn,
                             (yn - opponent[2][size_t(p)] / 200) * white[2]};
            // clamp in linear RGB: solve m rgb = xyz (Cramer's rule), then back to XYZ
            auto det = [](const double a[3][3]) {
                return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
            };
            double rgb[3];
            for (int c = 0; c < 3; ++c) {
                double mc[3][3];
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) mc[i][j] = j == c ? xyz[i] : m[i][j];
                rgb[c] = std::clamp(det(mc) / det(m), 0.0, 1.0);
            }
            double f[3];
            for (int i = 0; i < 3; ++i) {
                double t = (m[i][0] * rgb[0] + m[i][1] * rgb[1] + m[i][2] * rgb[2]) / white[i];
                f[i] = t > 216.0 / 24389.0 ? std::cbrt(t) : t * 841.0 / 108.0 + 4.0 / 29.0;
            }
            double l = 116 * f[1] - 16;
            out.l[size_t(p)] = l;
            out.a[size_t(p)] = 0.01 * l * 500 * (f[0] - f[1]);
            out.b[size_t(p)] = 0.01 * l * 200 * (f[1] - f[2]);
        }
        grid ex = convolve(achromatic, w, h, edge_x, fr), ey = convolve(achromatic, w, h, edge_y, fr);
        grid px = convolve(achromatic, w, h, point_x, fr), py = convolve(achromatic, w, h, point_y, fr);
        for (int p = 0; p < w * h; ++p) {
            out.edge.push_back(std::hypot(ex[size_t(p)], ey[size_t(p)]));
            out.point.push_back(std::hypot(px[size_t(p)], py[size_t(p)]));
        }
        return out;
    };
    prepared pr = prepare(reference), pt = prepare(test);
    const double cmax = 41.27657;
    image e(w, h, 1);
    for (size_t p = 0; p < size_t(w * h); ++p) {
        double hyab = std::abs(pr.l[p] - pt.l[p]) + std::hypot(pr.a[p] - pt.a[p], pr.b[p] - pt.b[p]);
        double c = std::pow(hyab, 0.7);
        c = c < 0.4 * cmax ? 0.95 / (0.4 * cmax) * c : 0.95 + (c - 0.4 * cmax) / (0.6 * cmax) * 0.05;
        double f = std::pow(
            std::max(std::abs(pr.edge[p] - pt.edge[p]), std::abs(pr.point[p] - pt.point[p])) / std::sqrt(2.0),
            0.5);
        e.data[p] = float(std::pow(c, 1 - f));
    }
    return e;
}

TEST(flip_ldr, an_image_against_itself_is_exactly_zero) {
    image a = textured(96, 64, 1);
    image e = iblab::ldr_flip(a, a, ppd);
    ASSERT_EQ(e.width, 96);
    ASSERT_EQ(e.height, 64);
    for (float v : e.data) ASSERT_EQ(v, 0.0f);
}

TEST(flip_hdr, an_image_against_itself_is_exactly_zero) {
    image a = textured_hdr(96, 64, 2);
    iblab::flip_result r = iblab::hdr_flip(a, a);
    EXPECT_GE(r.exposures, 2);
    for (float v : r.error.data) ASSERT_EQ(v, 0.0f);
}

TEST(flip_ldr, values_are_in_the_unit_interval) {
    image a = textured(80, 60, 3), b = textured(80, 60, 4);
    for (int i = 0; i < 80 * 60 * 3; i += 7) b.data[size_t(i)] = noise(i, 0, 0, 5);
    image e = iblab::ldr_flip(a, b, ppd);
    expect_unit_interval(e);
    EXPECT_GT(*std::max_element(e.data.begin(), e.data.end()), 0.3f);  // not trivially zero
    // saturated primaries against each other: the largest colour difference there is
    image green = flat(8, 8, 0), blue = flat(8, 8, 0);
    for (int p = 0; p < 64; ++p) green.data[size_t(3 * p + 1)] = blue.data[size_t(3 * p + 2)] = 1;
    expect_unit_interval(iblab::ldr_flip(green, blue, ppd));
}

TEST(flip_hdr, values_are_in_the_unit_interval) {
    image a = textured_hdr(80, 60, 6), b = textured_hdr(80, 60, 7);
    b.at(40, 30, 0) = 1e30f;  // a firefly far beyond any tone mapper's range
    iblab::flip_result r = iblab::hdr_flip(a, b);
    expect_unit_interval(r.error);
    EXPECT_GT(*std::max_element(r.error.data.begin(), r.error.data.end()), 0.3f);
}

TEST(flip_ldr, flat_greys_match_the_hand_computed_colour_error) {
    // sRGB 0.5 = linear 0.214041, L* = 53.3890; HyAB^0.7 = 16.191 < pc cmax = 16.511:
    // 0.95 / 16.511 * 16.191 = 0.931485
    EXPECT_NEAR(flat_grey_flip(linear_from_srgb(0.5), 0), 0.931485, 1e-6);
    expect_every_pixel_near(iblab::ldr_flip(flat(24, 16, 0.5f), flat(24, 16, 0), ppd), 0.931485, 2e-5);
    // white against black: HyAB = 100, 100^0.7 = 25.119 above pc cmax:
    // 0.95 + (25.119 - 16.511) / (41.277 - 16.511) * 0.05 = 0.967379
    EXPECT_NEAR(flat_grey_flip(1, 0), 0.967379, 1e-6);
    expect_every_pixel_near(iblab::ldr_flip(flat(24, 16, 1), flat(24, 16, 0), ppd), 0.967379, 2e-5);
    // sRGB 0.5 against 0.6: L* 53.389 and 63.223, HyAB 9.8336, 9.8336^0.7 = 4.9535: 0.285010
    EXPECT_NEAR(flat_grey_flip(linear_from_srgb(0.5), linear_from_srgb(0.6)), 0.285010, 1e-6);
    expect_every_pixel_near(iblab::ldr_flip(flat(24, 16, 0.5f), flat(24, 16, 0.6f), ppd), 0.285010, 2e-5);
}

TEST(flip_hdr, flat_grey_against_black_matches_the_hand_computation) {
    // ACES with 0.6 pre-exposure reaches 0.85 at x = 2.118872 (positive root of
    // 0.160020 x^2 - 0.282900 x - 0.119 = 0). A flat 0.3 has L_max = L_median = 0.3, so
    // c_start = c_stop = log2(2.118872 / 0.3) = 2.820262 and two (equal) exposures.
    iblab::flip_result r = iblab::hdr_flip(flat(24, 16, 0.3f), flat(24, 16, 0));
    EXPECT_NEAR(r.start_exposure, 2.820262, 1e-5);
    EXPECT_NEAR(r.stop_exposure, 2.820262, 1e-5);
    EXPECT_EQ(r.exposures, 2);
    // the reference tone maps to 0.85 exactly, the test to 0: LDR-FLIP of linear 0.85 against 0
    EXPECT_NEAR(flat_grey_flip(0.85, 0), 0.965187, 1e-6);
    expect_every_pixel_near(r.error, 0.965187, 2e-5);
}

TEST(flip_hdr, exposure_range_from_maximum_and_median_of_the_reference) {
    // 250 pixels at 0.5, three at 20, three black: L_max = 20, L_median = 0.5 (the mean, 0.72,
    // would give another stop exposure)
    image ref = flat(16, 16, 0.5f);
    for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) ref.at(i, 5, c) = 20, ref.at(i, 9, c) = 0;
    iblab::flip_result r = iblab::hdr_flip(ref, flat(16, 16, 0.5f));
    EXPECT_NEAR(r.start_exposure, -3.238631, 1e-5);  // log2(2.118872 / 20)
    EXPECT_NEAR(r.stop_exposure, 2.083297, 1e-5);    // log2(2.118872 / 0.5)
    EXPECT_EQ(r.exposures, 6);                       // ceil(log2(40)) = ceil(5.32)

    // explicit exposures are kept; a missing one is computed
    iblab::flip_options fixed;
    fixed.start_exposure = -2.0f;
    fixed.stop_exposure = 3.0f;
    r = iblab::hdr_flip(ref, ref, fixed);
    EXPECT_EQ(r.start_exposure, -2.0f);
    EXPECT_EQ(r.stop_exposure, 3.0f);
    EXPECT_EQ(r.exposures, 5);
    fixed.stop_exposure.reset();
    r = iblab::hdr_flip(ref, ref, fixed);
    EXPECT_EQ(r.start_exposure, -2.0f);
    EXPECT_NEAR(r.stop_exposure, 2.083297, 1e-5);
    EXPECT_EQ(r.exposures, 5);  // ceil(4.08)
}

TEST(flip_hdr, mostly_black_and_black_references_give_finite_exposures) {
    // 200 black pixels, 56 at 2: the median of the lit pixels (2) stands in for the median (0)
    image ref = flat(16, 16, 0);
    for (int p = 0; p < 56; ++p)
        for (int c = 0; c < 3; ++c) ref.data[size_t(3 * p + c)] = 2;
    iblab::flip_result r = iblab::hdr_flip(ref, flat(16, 16, 1));
    EXPECT_NEAR(r.stop_exposure, 0.083297, 1e-5);  // log2(2.118872 / 2)
    EXPECT_NEAR(r.start_exposure, 0.083297, 1e-5);
    expect_unit_interval(r.error);

    r = iblab::hdr_flip(flat(16, 16, 0), flat(16, 16, 1));
    EXPECT_EQ(r.start_exposure, 0.0f);
    EXPECT_EQ(r.stop_exposure, 0.0f);
    expect_unit_interval(r.error);
    EXPECT_NEAR(mean(r.error), flat_grey_flip(0.673290, 0), 2e-5);  // black against t(1) = 0.673290
}

TEST(flip_ldr, is_symmetric_in_reference_and_test) {
    image a = textured(72, 48, 8), b = textured(72, 48, 9);
    for (int y = 10; y < 20; ++y)
        for (int x = 30; x < 50; ++x) b.at(x, y, 1) = 1;  // an edge only b has
    image ab = iblab::ldr_flip(a, b, ppd), ba = iblab::ldr_flip(b, a, ppd);
    EXPECT_GT(mean(ab), 0.05);
    for (size_t i = 0; i < ab.data.size(); ++i) ASSERT_EQ(ab.data[i], ba.data[i]) << i;
}

TEST(flip_hdr, is_asymmetric_only_through_the_reference_exposure_range) {
    // Flat 0.25 against flat 1: with 0.25 as the reference it tone maps to 0.85 and 1 to t(4 x) =
    // 0.986072; the other way round 1 maps to 0.85 and 0.25 to t(x / 4) = 0.459146.
    image a = flat(16, 16, 0.25f), b = flat(16, 16, 1);
    iblab::flip_result ab = iblab::hdr_flip(a, b), ba = iblab::hdr_flip(b, a);
    EXPECT_NEAR(ab.start_exposure - ba.start_exposure, 2, 1e-5);  // log2(1 / 0.25)
    EXPECT_NEAR(flat_grey_flip(0.85, 0.986072), 0.191592, 1e-6);
    EXPECT_NEAR(flat_grey_flip(0.85, 0.459146), 0.474894, 1e-6);
    expect_every_pixel_near(ab.error, 0.191592, 1e-4);
    expect_every_pixel_near(ba.error, 0.474894, 1e-4);

    // With one exposure range for both orders, the rest of HDR-FLIP is symmetric.
    image c = textured_hdr(48, 32, 10), d = textured_hdr(48, 32, 11);
    iblab::flip_options fixed;
    fixed.start_exposure = -4.0f;
    fixed.stop_exposure = 1.5f;
    image cd = iblab::hdr_flip(c, d, fixed).error, dc = iblab::hdr_flip(d, c, fixed).error;
    for (size_t i = 0; i < cd.data.size(); ++i) ASSERT_EQ(cd.data[i], dc.data[i]) << i;
    // and without it, not
    EXPECT_NE(mean(iblab::hdr_flip(c, d).error), mean(iblab::hdr_flip(d, c).error));
}

void expect_increasing(const std::function<double(float)>& mean_error) {
    double previous = 0;
    for (float amplitude : {0.01f, 0.03f, 0.1f, 0.3f}) {
        double m = mean_error(amplitude);
        EXPECT_GT(m, previous) << "amplitude " << amplitude;
        previous = m;
    }
}

TEST(flip_ldr, a_larger_perturbation_gives_a_larger_mean_error) {
    image ref = textured(64, 48, 12);
    expect_increasing([&](float amplitude) {
        image test = ref;
        for (size_t i = 0; i < test.data.size(); ++i)
            test.data[i] =
                std::clamp(test.data[i] + amplitude * (2 * noise(int(i), 1, 0, 13) - 1), 0.0f, 1.0f);
        return mean(iblab::ldr_flip(ref, test, ppd));
    });
}

TEST(flip_hdr, a_larger_perturbation_gives_a_larger_mean_error) {
    image ref = textured_hdr(64, 48, 14);
    expect_increasing([&](float amplitude) {
        image test = ref;
        for (size_t i = 0; i < test.data.size(); ++i)
            test.data[i] *= 1 + amplitude * (2 * noise(int(i), 2, 0, 15) - 1);
        return mean(iblab::hdr_flip(ref, test).error);
    });
}

// The error of a spot at (31..32, 31..32) is exactly 0 wherever no filter reaches the spot: beyond
// the CSF radius ceil(3 sqrt(0.04 / (2 pi^2)) 67) = 10 (the feature filters reach ceil(3 * 0.041 * 67)
// = 9). In fact it fades within a few pixels: the achromatic CSF has sigma = sqrt(0.0047 / (2 pi^2))
// degrees, one pixel, and where the colours agree the feature difference alone gives no error.
void expect_localised(const image& e, float min_at_spot) {
    constexpr int reach = 10;
    float at_spot = e.data[size_t(31 * e.width + 31)];
    EXPECT_GE(at_spot, min_at_spot);
    EXPECT_EQ(at_spot, *std::max_element(e.data.begin(), e.data.end()));
    for (int y = 0; y < e.height; ++y)
        for (int x = 0; x < e.width; ++x) {
            int distance = std::max(std::max(31 - x, x - 32), std::max(31 - y, y - 32));
            if (distance > reach) {
                ASSERT_EQ(e.data[size_t(y * e.width + x)], 0.0f) << x << ", " << y;
            }
        }
    // along row 31 away from the spot it falls off, and is still visible two pixels out
    for (int x = 32; x < 32 + reach; ++x) EXPECT_LE(e.at(x + 1, 31, 0), e.at(x, 31, 0)) << x;
    EXPECT_GT(e.at(34, 31, 0), 0.2f * at_spot);
    EXPECT_LT(mean(e), 0.02);
}

TEST(flip_ldr, a_small_bright_spot_error_is_localised) {
    image ref = flat(64, 64, 0.2f), test = ref;
    for (int y = 31; y <= 32; ++y)
        for (int x = 31; x <= 32; ++x)
            for (int c = 0; c < 3; ++c) test.at(x, y, c) = 1;
    expect_localised(iblab::ldr_flip(ref, test, ppd), 0.5f);
}

TEST(flip_hdr, a_firefly_error_is_localised) {
    image ref = flat(64, 64, 0.2f), test = ref;
    for (int y = 31; y <= 32; ++y)
        for (int x = 31; x <= 32; ++x)
            for (int c = 0; c < 3; ++c) test.at(x, y, c) = 50;
    expect_localised(iblab::hdr_flip(ref, test).error, 0.1f);
}

TEST(flip_ldr, separable_filters_match_the_plain_2d_kernels) {
    // textured images with edges, points and colour; and saturated red / blue stripes, whose
    // filtered colours leave the RGB cube (the clamp matters there)
    image a = textured(40, 30, 16), b = textured(40, 30, 17);
    for (int y = 12; y < 15; ++y)
        for (int x = 5; x < 9; ++x) b.at(x, y, 2) = 1, b.at(x, y, 0) = 0;
    image stripes = flat(40, 30, 0), grey = flat(40, 30, 0.5f);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) stripes.at(x, y, x % 4 < 2 ? 0 : 2) = 1;
    for (auto [reference, test, pixels_per_degree] :
         {std::tuple{&a, &b, 67.0}, std::tuple{&a, &b, 20.0}, std::tuple{&stripes, &grey, 67.0}}) {
        image fast = iblab::ldr_flip(*reference, *test, pixels_per_degree);
        image plain = plain_ldr_flip(*reference, *test, pixels_per_degree);
        double worst = 0;
        for (size_t i = 0; i < fast.data.size(); ++i)
            worst = std::max(worst, double(std::abs(fast.data[i] - plain.data[i])));
        EXPECT_LT(worst, 2e-5) << pixels_per_degree << " ppd";  // measured: below 2e-6
        EXPECT_GT(mean(plain), 0.05);
    }
}

TEST(flip_ldr, rejects_mismatched_images) {
    EXPECT_THROW(iblab::ldr_flip(flat(8, 8, 0), flat(8, 9, 0), ppd), iblab::error);
    image nan = flat(8, 8, 0);
    nan.data[5] = std::nanf("");
    EXPECT_THROW(iblab::ldr_flip(flat(8, 8, 0), nan, ppd), iblab::error);
    EXPECT_THROW(iblab::hdr_flip(nan, flat(8, 8, 0)), iblab::error);
}

}  // namespace
