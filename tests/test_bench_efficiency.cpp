// bench_cycles' arithmetic (bench/efficiency.h) against closed forms: efficiency, the log-log
// slope, the median, and the agreement of two references within their noise.
#include <gtest/gtest.h>

#include <random>

#include "bench/efficiency.h"

namespace iblab::bench {
namespace {

TEST(bench_efficiency, efficiency_is_the_inverse_of_error_times_seconds) {
    EXPECT_DOUBLE_EQ(efficiency(1e-3, 4.0), 250.0);
    // half the error in twice the time: equally efficient
    EXPECT_DOUBLE_EQ(efficiency(0.5e-3, 8.0), efficiency(1e-3, 4.0));
    EXPECT_EQ(efficiency(0, 4.0), 0);
    EXPECT_EQ(efficiency(-1e-5, 4.0), 0);
}

TEST(bench_efficiency, slope_of_independent_samples_is_minus_one) {
    EXPECT_NEAR(log_log_slope(64, 4e-3, 256, 1e-3), -1.0, 1e-12);
    EXPECT_NEAR(log_log_slope(64, 3.0e-3, 256, 4.4e-4), std::log(4.4e-4 / 3.0e-3) / std::log(4.0), 1e-12);
    EXPECT_NEAR(log_log_slope(64, 1.0, 256, 1.0 / 16), -2.0, 1e-12);
}

TEST(bench_efficiency, seconds_per_sample_leave_the_setup_out) {
    // 0.5 s of setup, 0.01 s a sample
    EXPECT_NEAR(seconds_per_sample(64, 0.5 + 0.64, 256, 0.5 + 2.56), 0.01, 1e-12);
}

TEST(bench_efficiency, median_of_odd_and_even_counts) {
    EXPECT_EQ(median({3, 1, 2}), 2);
    EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(median({}), 0);
}

// Four images of n pixels: a common signal, each plus its own Gaussian noise of sigma_a or
// sigma_b, the second pair also offset by `bias`.
struct four {
    image a1, a2, b1, b2;
    pixel_mask mask;
};
four noisy_pairs(int n, float sigma_a, float sigma_b, float bias, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> gauss(0, 1);
    four f{image(n, 1, 3), image(n, 1, 3), image(n, 1, 3), image(n, 1, 3), pixel_mask(size_t(n), 1)};
    for (size_t i = 0; i < size_t(n) * 3; ++i) {
        float signal = 1.0f + 0.5f * float(i % 7) / 7;
        f.a1.data[i] = signal + sigma_a * gauss(rng);
        f.a2.data[i] = signal + sigma_a * gauss(rng);
        f.b1.data[i] = signal + bias + sigma_b * gauss(rng);
        f.b2.data[i] = signal + bias + sigma_b * gauss(rng);
    }
    return f;
}

TEST(bench_efficiency, equal_images_under_noise_agree) {
    four f = noisy_pairs(20000, 0.05f, 0.1f, 0, 1);
    agreement g = references_agree(f.a1, f.a2, f.b1, f.b2, f.mask);
    EXPECT_EQ(g.pixels, 20000u);
    EXPECT_TRUE(g.within_noise()) << g.difference << " +- " << g.standard_error;
    EXPECT_NEAR(g.ratio(), 1.0, 0.05);
    // the noise of each mean: sigma^2 / 2 each, relative to about 1.2^2
    EXPECT_NEAR(g.noise, (0.05 * 0.05 + 0.1 * 0.1) / 2 / (1.21 * 1.21 + 0.01), 0.2 * g.noise);
}

TEST(bench_efficiency, an_offset_above_the_noise_is_found_and_measured) {
    four f = noisy_pairs(20000, 0.05f, 0.1f, 0.02f, 2);
    agreement g = references_agree(f.a1, f.a2, f.b1, f.b2, f.mask);
    EXPECT_FALSE(g.within_noise());
    // E[difference] = mean of bias^2 / (A^2 + 0.01) over the signal's values
    double expected = 0;
    for (int k = 0; k < 7; ++k) {
        double a = 1.0 + 0.5 * k / 7;
        expected += 0.02 * 0.02 / (a * a + 0.01) / 7;
    }
    EXPECT_NEAR(g.difference, expected, 4 * g.standard_error);
    // without the noise removed the same offset would be lost in the noise's own relMSE
    EXPECT_GT(g.measured, 5 * expected);
}

TEST(bench_efficiency, only_the_mask_counts) {
    four f = noisy_pairs(1000, 0.05f, 0.05f, 0, 3);
    for (size_t p = 0; p < 500; ++p) {
        f.mask[p] = 0;
        for (size_t c = 0; c < 3; ++c) f.b1.data[p * 3 + c] = f.b2.data[p * 3 + c] = 100;  // outside the mask
    }
    agreement g = references_agree(f.a1, f.a2, f.b1, f.b2, f.mask);
    EXPECT_EQ(g.pixels, 500u);
    EXPECT_TRUE(g.within_noise());
}

}  // namespace
}  // namespace iblab::bench
