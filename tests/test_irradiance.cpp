// Irradiance environment maps: the 9-term SH of Ramamoorthi and Hanrahan against closed forms
// and their known ringing, and the brute-force convolution against closed forms.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "approx/env_filter.h"
#include "approx/envconvert.h"
#include "approx/glossy_prefilter.h"
#include "approx/irradiance_command.h"
#include "approx/irradiance_convolve.h"
#include "approx/sh9.h"
#include "core/image.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

// A single lit texel of radiance 1, centred on the equator at +X in a fine map: a sun.
envmap sun_envmap(int width = 1024, int height = 512) {
    envmap env = constant_envmap(vec3(0), width, height);
    env.texels[size_t((height / 2) * width + width / 2)] = vec3(1);
    return env;
}

std::vector<vec3> test_normals() {
    std::vector<vec3> normals;
    for (int i = 0; i < 200; ++i) {
        float y = 1 - 2 * (float(i) + 0.5f) / 200, r = std::sqrt(1 - y * y), phi = float(i) * 2.39996323f;
        normals.push_back({r * std::cos(phi), y, r * std::sin(phi)});
    }
    return normals;
}

TEST(sh9, basis_is_orthonormal) {
    // integral of Y_i Y_j over the sphere, by a fine lat-long quadrature
    envmap grid = constant_envmap(vec3(1), 512, 256);
    std::array<std::array<double, 9>, 9> gram{};
    for (int t = 0; t < grid.texel_count(); ++t) {
        std::array<float, 9> y = sh9_basis(*texel_point_direction(grid, t, {0.5f, 0.5f}));
        double w = texel_solid_angle(grid, t);
        for (int i = 0; i < 9; ++i)
            for (int j = 0; j < 9; ++j)
                gram[size_t(i)][size_t(j)] += double(y[size_t(i)]) * double(y[size_t(j)]) * w;
    }
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j)
            EXPECT_NEAR(gram[size_t(i)][size_t(j)], i == j ? 1 : 0, 2e-4) << i << ", " << j;
}

TEST(sh9, constant_environment_gives_l00_3_5449_and_pi) {
    sh9 light = project_sh9(constant_envmap(vec3(1), 64, 32));
    EXPECT_NEAR(light.coefficients[0].x, 3.5449, 1e-4);  // 4 pi * 0.282095
    for (int k = 1; k < 9; ++k) EXPECT_NEAR(light.coefficients[size_t(k)].x, 0, 1e-5) << k;
    for (vec3 n : test_normals()) EXPECT_NEAR(sh9_irradiance(light, n).x, pi, 1e-4);
}

TEST(sh9, linear_environment_is_reproduced_exactly) {
    // L = 1 + 0.5 w.y: E(n) = pi (1 + n.y / 3); bands 0 and 1 hold it all.
    envmap env = testing::linear_envmap(1, 0.5f);
    sh9 light = project_sh9(env);
    // the map's own L_1,0: each texel's value times the integral of 0.488603 y over the texel,
    // (2 pi / W) (z1^2 - z0^2) / 2 (close to 0.5 * 0.488603 * 4 pi / 3 = 1.0233)
    double expected = 0;
    for (int row = 0; row < env.height; ++row) {
        double z0 = std::cos(double(pi) * row / env.height),
               z1 = std::cos(double(pi) * (row + 1) / env.height);
        expected += double(env.texels[size_t(row * env.width)].x) * 0.488603 * 2 * double(pi) *
                    (z0 * z0 - z1 * z1) / 2;
    }
    EXPECT_NEAR(light.coefficients[2].x, expected, 1e-5);
    EXPECT_NEAR(light.coefficients[2].x, 0.5 * 0.488603 * 4 * double(pi) / 3, 2e-4);
    for (int k : {1, 3, 4, 5, 6, 7, 8}) EXPECT_NEAR(light.coefficients[size_t(k)].x, 0, 1e-4) << k;
    for (vec3 n : test_normals())
        EXPECT_NEAR(sh9_irradiance(light, n).x, pi * (1 + n.y / 3), 2e-4 * double(pi)) << n.y;
}

TEST(sh9, a_sun_shows_the_known_ringing) {
    // For a delta light the 9 terms give E(theta) / peak = 1/4 + cos/2 + 5/32 (3 cos^2 - 1):
    // 3/32 = 9.4% at the terminator, a minimum of -4.0% at 122.2 degrees.
    envmap env = sun_envmap();
    double omega = texel_solid_angle(env, (env.height / 2) * env.width + env.width / 2);
    sh9 light = project_sh9(env);
    auto relative = [&](float theta_deg) {
        float t = theta_deg * pi / 180;
        return double(sh9_irradiance(light, {std::cos(t), std::sin(t), 0}).x) / omega;
    };
    EXPECT_NEAR(relative(0), 1.0625, 2e-3);
    EXPECT_NEAR(relative(90), 0.09375, 2e-3);
    double lowest = 1, at = 0;
    for (float theta = 90; theta <= 180; theta += 0.1f)
        if (relative(theta) < lowest) lowest = relative(theta), at = theta;
    EXPECT_NEAR(lowest, -0.0396, 2e-3);
    EXPECT_NEAR(at, 122.2, 0.5);
}

TEST(sh9, windows_that_promise_non_negative_keep_it) {
    sh9 light = project_sh9(sun_envmap(256, 128));
    std::array<float, 3> none = sh9_window_weights(light, sh_window::none);
    std::array<float, 3> mild = sh9_window_weights(light, sh_window::non_negative);
    float worst_none = INFINITY, worst_mild = INFINITY;
    for (vec3 n : test_normals()) {
        worst_none = std::min(worst_none, sh9_irradiance(light, n, none).x);
        worst_mild = std::min(worst_mild, sh9_irradiance(light, n, mild).x);
    }
    EXPECT_LT(worst_none, 0);
    EXPECT_GE(worst_mild, -1e-6f);
    // and it is the mildest such window of its family: 1% wider goes negative
    float width = pi / std::acos(2 * mild[1] - 1);
    std::array<float, 3> wider;
    for (int l = 0; l < 3; ++l) wider[size_t(l)] = 0.5f * (1 + std::cos(pi * float(l) / (1.01f * width)));
    float worst_wider = INFINITY;
    for (vec3 n : test_normals()) worst_wider = std::min(worst_wider, sh9_irradiance(light, n, wider).x);
    EXPECT_LT(worst_wider, 0);
    // the standard windows damp bands 1 and 2
    std::array<float, 3> hann = sh9_window_weights(light, sh_window::hann);
    EXPECT_FLOAT_EQ(hann[0], 1);
    EXPECT_NEAR(hann[1], 0.75, 1e-6);
    EXPECT_NEAR(hann[2], 0.25, 1e-6);
}

TEST(convolve, matches_closed_forms) {
    // constant: pi; linear: pi (1 + n.y / 3); a cosine lobe L = max(0, w.y): E(+Y) = 2 pi / 3,
    // E(-Y) = 0, E(horizontal) = 1/2 * integral over the overlap... checked at the poles.
    envmap constant = constant_envmap(vec3(1), 128, 64);
    envmap linear = testing::linear_envmap(1, 0.5f, 128, 64);
    envmap lobe = testing::linear_envmap(0, 1, 128, 64);
    for (vec3& t : lobe.texels) t = vec3(std::max(0.0f, t.x));
    for (vec3 n : test_normals()) {
        EXPECT_NEAR(convolved_irradiance(constant, n).x, pi, 0.005 * double(pi));
        EXPECT_NEAR(convolved_irradiance(linear, n).x, pi * (1 + n.y / 3), 0.005 * double(pi));
    }
    EXPECT_NEAR(convolved_irradiance(lobe, {0, 1, 0}).x, 2 * pi / 3, 0.005 * 2 * double(pi) / 3);
    EXPECT_NEAR(convolved_irradiance(lobe, {0, -1, 0}).x, 0, 1e-6);
    // the map form agrees with the pointwise one
    envmap map = convolve_irradiance(linear, 16, 8);
    for (int t = 0; t < map.texel_count(); ++t) {
        vec3 n = latlong_texel_centre(map, t);
        EXPECT_NEAR(map.texels[size_t(t)].x, pi * (1 + n.y / 3), 0.005 * double(pi));
    }
}

// The direction of texel t of a w x h lat-long map at its centre, worked out here from
// CONVENTIONS.md section 2: theta = pi (j + 0.5) / h, phi = 2 pi ((i + 0.5) / w - 0.5).
vec3 texel_centre(int t, int w, int h) {
    double theta = std::numbers::pi * (t / w + 0.5) / h,
           phi = 2 * std::numbers::pi * ((t % w + 0.5) / w - 0.5);
    return {float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
            float(std::sin(theta) * std::sin(phi))};
}

// A real HDRI (tests/data/sunrise.exr, 1024 x 512) box-reduced 4 x 4 to 256 x 128, so that a
// fine integral over it stays quick.
envmap reduced_sunrise() {
    envmap full = load_envmap(std::string(IBLAB_TEST_DATA) + "/sunrise.exr", "latlong");
    envmap env = constant_envmap(vec3(0), full.width / 4, full.height / 4);
    for (int j = 0; j < full.height; ++j)
        for (int i = 0; i < full.width; ++i)
            env.texels[size_t((j / 4) * env.width + i / 4)] +=
                full.texels[size_t(j * full.width + i)] / 16.0f;
    return env;
}

// E(n) of a piecewise-constant lat-long map by a k x k midpoint rule in (phi, cos theta) inside
// every texel, in double: an integral independent of the code under test.
vec3 fine_irradiance(const envmap& env, vec3 normal, int k) {
    double e[3] = {}, nx = double(normal.x), ny = double(normal.y), nz = double(normal.z);
    for (int j = 0; j < env.height; ++j) {
        double z0 = std::cos(std::numbers::pi * j / env.height),
               z1 = std::cos(std::numbers::pi * (j + 1) / env.height);
        double dz = (z0 - z1) / k, dphi = 2 * std::numbers::pi / env.width / k;
        for (int i = 0; i < env.width; ++i) {
            vec3 L = env.texels[size_t(j * env.width + i)];
            double sum = 0;
            for (int a = 0; a < k; ++a) {
                double y = z0 - (a + 0.5) * dz, r = std::sqrt(std::max(0.0, 1 - y * y));
                for (int b = 0; b < k; ++b) {
                    double phi = 2 * std::numbers::pi * (double(i) / env.width - 0.5) + (b + 0.5) * dphi;
                    sum += std::max(0.0, r * std::cos(phi) * nx + y * ny + r * std::sin(phi) * nz);
                }
            }
            for (int c = 0; c < 3; ++c) e[c] += double(L[c]) * sum * dz * dphi;
        }
    }
    return {float(e[0]), float(e[1]), float(e[2])};
}

// Issue 10, part 2: the map holds E where the bilinear lookup reads it, the texel centres, which
// an evaluation at another point of the texel (the equal-area midpoint in cos(theta)) misses by
// up to 1.7% of the maximum on the top row of a 32 x 16 map.
TEST(convolve, map_holds_e_at_the_texel_centres_near_the_poles) {
    envmap env = reduced_sunrise();
    const int w = 32, h = 16;
    envmap map = convolve_irradiance(env, w, h);
    float highest = 0;
    for (vec3 e : map.texels) highest = std::max(highest, max_component(e));
    for (int row : {0, 1, h - 2, h - 1})
        for (int col = 0; col < w; col += 3) {
            int t = row * w + col;
            vec3 exact = fine_irradiance(env, texel_centre(t, w, h), 4), got = map.texels[size_t(t)];
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(got[c], exact[c], 0.002 * double(highest)) << "row " << row << " col " << col;
        }
}

TEST(convolve, fast_sum_equals_the_plain_one) {
    envmap env = reduced_sunrise();
    env.rotation_deg = 30;
    envmap cube = convert_envmap(env, env_layout::cube, 16, 16);
    for (const envmap* source : {&env, &cube}) {
        float highest = 0;
        std::vector<std::pair<vec3, vec3>> pairs;
        std::vector<vec3> normals = test_normals();
        for (size_t i = 0; i < normals.size(); i += 4) {
            vec3 n = normals[i];
            pairs.emplace_back(convolved_irradiance(*source, n), convolved_irradiance_reference(*source, n));
            highest = std::max(highest, max_component(pairs.back().second));
        }
        for (auto [fast, plain] : pairs)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(fast[c], plain[c], 1e-5 * double(highest));
    }
}

TEST(sh9, fast_projection_equals_the_plain_one) {
    envmap env = load_envmap(std::string(IBLAB_TEST_DATA) + "/sunrise.exr", "latlong");
    env.rotation_deg = 30;
    sh9 fast = project_sh9(env), plain = project_sh9_reference(env);
    double l00 = double(plain.coefficients[0].x);
    for (int k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(fast.coefficients[size_t(k)][c], plain.coefficients[size_t(k)][c], 1e-5 * l00) << k;
}

TEST(sh9, evaluation_map_holds_e_at_the_texel_centres) {
    sh9 light = project_sh9(reduced_sunrise());
    envmap map = sh9_irradiance_map(light, 32, 16);
    for (int t = 0; t < map.texel_count(); ++t) {
        vec3 exact = sh9_irradiance(light, texel_centre(t, 32, 16));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(map.texels[size_t(t)][c], exact[c], 1e-5 * double(pi)) << t;
    }
}

// The prefiltered map against the plain lobe sum (ggx_d of the half vector) at the texel centres.
TEST(glossy_prefilter, fast_map_equals_the_plain_lobe_sum_at_the_texel_centres) {
    envmap env = reduced_sunrise();
    envmap reduced = glossy_prefilter_source(env);
    for (float alpha : {0.05f, 0.3f, 0.8f}) {
        envmap map = prefilter_glossy(env, alpha, 32, 16);
        float highest = 0;
        for (vec3 e : map.texels) highest = std::max(highest, max_component(e));
        for (int t = 0; t < map.texel_count(); t += 7) {
            vec3 plain = prefiltered_radiance_reference(reduced, alpha, texel_centre(t, 32, 16));
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(map.texels[size_t(t)][c], plain[c], 2e-4 * double(highest))
                    << "alpha " << alpha << " texel " << t;
        }
    }
}

TEST(convolve, agrees_with_sh9_where_the_light_is_smooth) {
    // a linear environment lives in bands 0 and 1: the two methods must agree
    envmap linear = testing::linear_envmap(2, -1.5f, 64, 32);
    sh9 light = project_sh9(linear);
    for (vec3 n : test_normals())
        EXPECT_NEAR(convolved_irradiance(linear, n).x, sh9_irradiance(light, n).x, 0.005 * 2 * double(pi));
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

TEST(irradiance_command, writes_the_map_and_the_coefficients) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("iblab_irradiance_" + std::to_string(getpid()));
    fs::create_directories(dir);
    image sun(64, 32, 3);
    sun.at(32, 16, 0) = sun.at(32, 16, 1) = sun.at(32, 16, 2) = 1000;
    write_exr((dir / "sun.exr").string(), {{"", &sun}});
    irradiance_options options;
    options.input = (dir / "sun.exr").string();
    options.width = 32;
    options.height = 16;
    options.output = (dir / "irr.exr").string();
    irradiance_command(options);
    image irr = read_image(options.output);
    EXPECT_EQ(irr.width, 32);
    std::ifstream in(options.output + ".json");
    nlohmann::json info = nlohmann::json::parse(in);
    ASSERT_EQ(info["sh9"].size(), 9u);
    for (const auto& triple : info["sh9"]) EXPECT_EQ(triple.size(), 3u);
    EXPECT_LT(info["min_value"].get<double>(), 0);  // the sun rings
    EXPECT_GT(info["negative_fraction"].get<double>(), 0.1);
    EXPECT_TRUE(info.contains("basis"));
    // the non-negative window removes the negative lobe
    options.window = sh_window::non_negative;
    irradiance_command(options);
    std::ifstream again(options.output + ".json");
    EXPECT_GE(nlohmann::json::parse(again)["min_value"].get<double>(), -1e-3);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace iblab
