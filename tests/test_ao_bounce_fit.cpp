// `fit ao-bounce`: GTAO's multi-bounce cubic refitted by Ceres. Synthetic samples give their
// coefficients back; the published ones give zero error on their own samples; a real scene fits.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "fit/ao_bounce_fit.h"
#include "renderer/rng.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

std::vector<ao_bounce_sample> samples_of(const gtao_coefficients& k, const std::vector<float>& albedos) {
    std::vector<ao_bounce_sample> samples;
    for (float albedo : albedos)
        for (int i = 1; i <= 60; ++i) {
            float ao = float(i) / 60;
            samples.push_back({ao, albedo, gtao_multibounce(ao, albedo, k)});
        }
    return samples;
}

void expect_near(const gtao_coefficients& a, const gtao_coefficients& b, double tolerance) {
    EXPECT_NEAR(a.a_rho, b.a_rho, tolerance);
    EXPECT_NEAR(a.a_0, b.a_0, tolerance);
    EXPECT_NEAR(a.b_rho, b.b_rho, tolerance);
    EXPECT_NEAR(a.b_0, b.b_0, tolerance);
    EXPECT_NEAR(a.c_rho, b.c_rho, tolerance);
    EXPECT_NEAR(a.c_0, b.c_0, tolerance);
}

TEST(ao_bounce_fit, recovers_known_coefficients) {
    // not the published ones, so that the fit has to move from its start
    const gtao_coefficients truth{1.7, -0.2, -4.1, 0.5, 2.4, 0.8};
    ao_bounce_fit_result r = fit_ao_bounce(samples_of(truth, {0.3f, 0.5f, 0.7f, 0.9f}));
    EXPECT_FALSE(r.rank_deficient);
    expect_near(r.fitted, truth, 1e-4);
    EXPECT_LT(r.rms_fitted, 1e-6);
    EXPECT_GT(r.rms_published, 0.01);
    EXPECT_EQ(r.verdict.rfind("contradicted", 0), 0u) << r.verdict;
    EXPECT_EQ(r.samples, size_t(240));
}

TEST(ao_bounce_fit, published_coefficients_have_zero_error_on_their_own_samples) {
    ao_bounce_fit_result r = fit_ao_bounce(samples_of(gtao_published, {0.2f, 0.5f, 0.8f}));
    EXPECT_LT(r.rms_published, 1e-7);  // the targets are floats
    EXPECT_LT(r.max_published, 1e-6);
    expect_near(r.fitted, gtao_published, 1e-4);
    EXPECT_EQ(r.verdict.rfind("reproduced", 0), 0u) << r.verdict;
}

TEST(ao_bounce_fit, one_albedo_fits_only_abc_at_it) {
    const gtao_coefficients truth{1.7, -0.2, -4.1, 0.5, 2.4, 0.8};
    ao_bounce_fit_result r = fit_ao_bounce(samples_of(truth, {0.8f}));
    ASSERT_TRUE(r.rank_deficient);
    EXPECT_NEAR(r.albedo, 0.8, 1e-6);
    // a, b, c at 0.8 come back; the slopes are the paper's
    EXPECT_NEAR(r.abc_fitted[0], truth.a_rho * 0.8 + truth.a_0, 1e-4);
    EXPECT_NEAR(r.abc_fitted[1], truth.b_rho * 0.8 + truth.b_0, 1e-4);
    EXPECT_NEAR(r.abc_fitted[2], truth.c_rho * 0.8 + truth.c_0, 1e-4);
    EXPECT_DOUBLE_EQ(r.fitted.a_rho, gtao_published.a_rho);
    EXPECT_NE(r.verdict.find("only a, b, c at it"), std::string::npos) << r.verdict;
    EXPECT_LT(r.rms_fitted, 1e-6);
}

// The formal standard errors are what the fitted values scatter by: over fits of samples with
// Gaussian noise of known size, the spread of each determined value matches its mean sigma; with one
// albedo, a, b, c at it have theirs and the six coefficients none.
TEST(ao_bounce_fit, formal_sigmas_match_the_scatter_of_repeated_fits) {
    const gtao_coefficients truth{1.7, -0.2, -4.1, 0.5, 2.4, 0.8};
    auto check = [&](const std::vector<float>& albedos, bool one_albedo) {
        pcg32 rng(21, uint64_t(albedos.size()));
        constexpr int fits = 60;
        std::vector<std::array<double, 9>> values(fits), sigmas(fits);  // the six, then a, b, c
        for (int f = 0; f < fits; ++f) {
            std::vector<ao_bounce_sample> samples = samples_of(truth, albedos);
            for (ao_bounce_sample& s : samples) {  // Box-Muller, sigma 0.01
                double u1 = std::max(double(to_unit_float(rng.next())), 1e-12),
                       u2 = to_unit_float(rng.next());
                s.target += float(0.01 * std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2));
            }
            ao_bounce_fit_result r = fit_ao_bounce(samples);
            ASSERT_EQ(r.rank_deficient, one_albedo);
            const gtao_coefficients& k = r.fitted;
            values[size_t(f)] = {k.a_rho, k.a_0,           k.b_rho,         k.b_0,          k.c_rho,
                                 k.c_0,   r.abc_fitted[0], r.abc_fitted[1], r.abc_fitted[2]};
            for (size_t i = 0; i < 6; ++i) sigmas[size_t(f)][i] = r.sigma[i];
            for (size_t i = 0; i < 3; ++i) sigmas[size_t(f)][6 + i] = r.abc_sigma[i];
        }
        for (size_t i = 0; i < 9; ++i) {
            double mean = 0, spread = 0, sigma = 0;
            for (int f = 0; f < fits; ++f) mean += values[size_t(f)][i] / fits;
            for (int f = 0; f < fits; ++f) {
                spread += (values[size_t(f)][i] - mean) * (values[size_t(f)][i] - mean) / (fits - 1);
                sigma += sigmas[size_t(f)][i] / fits;
            }
            spread = std::sqrt(spread);
            if (one_albedo && i < 6) {
                EXPECT_TRUE(std::isnan(sigma)) << "coefficient " << i << " is not determined by one albedo";
                continue;
            }
            ASSERT_TRUE(std::isfinite(sigma) && sigma > 0) << i;
            EXPECT_GT(sigma / spread, 0.7) << "value " << i << ": sigma " << sigma << ", spread " << spread;
            EXPECT_LT(sigma / spread, 1.4) << "value " << i << ": sigma " << sigma << ", spread " << spread;
        }
    };
    check({0.3f, 0.5f, 0.7f, 0.9f}, false);
    check({0.8f}, true);
}

TEST(ao_bounce_fit, too_few_samples_is_an_error) {
    EXPECT_THROW(fit_ao_bounce({{0.5f, 0.5f, 0.5f}}), std::runtime_error);
}

// The target is the AO' that makes albedo / pi * E * AO' the path radiance; dark or masked pixels
// give no sample.
TEST(ao_bounce_fit, samples_are_the_ratio_to_the_unoccluded_diffuse) {
    const int w = 4, h = 2;
    image beauty(w, h, 3), ao(w, h, 1), irradiance(w, h, 3), albedo(w, h, 3);
    pixel_mask mask(size_t(w * h), 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            ao.at(x, y, 0) = 0.1f * float(x + 1);
            for (int c = 0; c < 3; ++c) {
                float e = 2.0f + float(c), rho = 0.2f + 0.2f * float(c), t = 0.3f + 0.1f * float(x);
                irradiance.at(x, y, c) = e;
                albedo.at(x, y, c) = rho;
                beauty.at(x, y, c) = rho / std::numbers::pi_v<float> * e * t;
            }
        }
    irradiance.at(3, 1, 1) = 1e-9f;  // tiny E: that channel is left out
    mask[0] = 0;                     // pixel (0, 0) is not Lambertian
    std::vector<ao_bounce_sample> samples = ao_bounce_samples(beauty, ao, irradiance, albedo, mask);
    ASSERT_EQ(samples.size(), size_t(7 * 3 - 1));
    EXPECT_NEAR(samples[0].ao, 0.2f, 1e-6);  // pixel (1, 0)
    EXPECT_NEAR(samples[0].target, 0.4f, 1e-5);
    EXPECT_NEAR(samples[0].albedo, 0.2f, 1e-6);
    EXPECT_NEAR(samples[2].albedo, 0.6f, 1e-6);
    // given the visible irradiance instead: AO times the ratio (the separation taken out)
    std::vector<ao_bounce_sample> bounce =
        ao_bounce_samples_interreflection(beauty, ao, irradiance, albedo, mask);
    ASSERT_EQ(bounce.size(), samples.size());
    EXPECT_NEAR(bounce[0].target, 0.2f * 0.4f, 1e-5);
    image wrong(w + 1, h, 3);
    EXPECT_THROW(ao_bounce_samples(beauty, ao, wrong, albedo, mask), std::runtime_error);
}

// The whole command on the default scene at a small size: finite coefficients, and the direct
// integrator's render refused.
TEST(ao_bounce_fit, fits_the_default_scene_from_the_command_line) {
    testing::temp_dir dir;
    const std::string scene = std::string(IBLAB_SCENES) + "/default.json";
    auto rendered =
        testing::run_iblab({"render", scene, "--width", "80", "--height", "60", "--spp", "16", "-q", "--aov",
                            "ao,irradiance,visible_irradiance,albedo,material_id", "-o", dir.file("gt.exr")},
                           dir);
    ASSERT_EQ(rendered.status, 0) << rendered.err;
    auto fitted = testing::run_iblab({"fit", "ao-bounce", scene, "--width", "80", "--height", "60",
                                      "--reference", dir.file("gt.exr"), "-o", dir.file("fit.json")},
                                     dir);
    ASSERT_EQ(fitted.status, 0) << fitted.err;
    std::ifstream in(dir.file("fit.json"));
    nlohmann::json fit = nlohmann::json::parse(in);
    for (const char* k : {"a_rho", "a_0", "b_rho", "b_0", "c_rho", "c_0"})
        EXPECT_TRUE(std::isfinite(fit["fitted"][k].get<double>())) << k;
    EXPECT_TRUE(std::isfinite(fit["rms_fitted"].get<double>()));
    EXPECT_LE(fit["rms_fitted"].get<double>(), fit["rms_published"].get<double>() + 1e-12);
    EXPECT_GT(fit["samples"].get<int>(), 1000);
    EXPECT_FALSE(fit["rank_deficient"].get<bool>());       // the ground's 0.8 and the bunny's three channels
    ASSERT_TRUE(fit["interreflection_only"].is_object());  // the reference has visible_irradiance
    EXPECT_TRUE(std::isfinite(fit["interreflection_only"]["rms_fitted"].get<double>()));

    auto direct = testing::run_iblab(
        {"render", scene, "--width", "80", "--height", "60", "--spp", "4", "-q", "--integrator", "direct",
         "--aov", "ao,irradiance,albedo,material_id", "-o", dir.file("direct.exr")},
        dir);
    ASSERT_EQ(direct.status, 0) << direct.err;
    auto refused = testing::run_iblab({"fit", "ao-bounce", scene, "--width", "80", "--height", "60",
                                       "--reference", dir.file("direct.exr"), "-o", dir.file("fit2.json")},
                                      dir);
    EXPECT_NE(refused.status, 0);
    EXPECT_NE(refused.err.find("direct integrator"), std::string::npos) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("fit2.json")));
}

}  // namespace
}  // namespace iblab
