// The reference's noise floor against the renderer's own variance layer, its significance test,
// and `iblab compare` as a user runs it.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "compare/noise_floor.h"
#include "core/image.h"
#include "core/process.h"
#include "renderer/render.h"
#include "renderer/rng.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using testing::run_iblab;
using testing::run_result;
using testing::temp_dir;

render_result furnace_render(const material& m, uint64_t seed, light_sampling light) {
    // a sphere in a constant environment (the furnace), seen whole
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 48, 24, true, 0)}, {m},
                                  constant_envmap(vec3(1)),
                                  look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 16 * pi / 180), 48, 48);
    bvh accel(s);
    render_options o;
    o.spp = 16;
    o.seed = seed;
    o.light = light;
    o.quiet = true;
    o.aovs = {aov_kind::variance};
    return render(s, accel, o);
}

// The floor of two renders, and what their variance layers say the average's variance is.
std::pair<double, double> floor_and_variance_layers(const material& m, float exact, light_sampling light) {
    render_result a = furnace_render(m, 1, light), b = furnace_render(m, 2, light);
    image answer(48, 48, 3);
    std::fill(answer.data.begin(), answer.data.end(), exact);
    noise_floor_report f = noise_floor(answer, a.beauty, b.beauty, pixel_mask(48 * 48, 1));
    // the exact answer has no error of its own: what is measured is the floor, within noise
    EXPECT_FALSE(f.significant) << f.mse.corrected << " +- " << f.mse.standard_error;
    EXPECT_LT(std::abs(f.mse.corrected), 4 * f.mse.standard_error);
    // Var of the average = (Var A + Var B) / 4, each layer holding the variance of its mean
    const image &va = a.layers[0].second, &vb = b.layers[0].second;
    double layers = 0;
    for (size_t i = 0; i < va.data.size(); ++i) layers += double(va.data[i] + vb.data[i]) / 4;
    return {f.mse.floor, layers / double(va.data.size())};
}

TEST(noise_floor, of_two_furnace_renders_agrees_with_the_variance_layer) {
    // The samples of a pixel are stratified (Owen-scrambled Sobol: the film point, the light and
    // BSDF samples of the first bounces), so the mean of its samples varies less than
    // independent samples would: the variance layer, which assumes independence, is an upper
    // bound that the floor stays under. A Lambertian sphere of albedo rho lit by environment
    // samples alone renders rho on average, each sample 4 rho cos(theta) or 0 by where its
    // uniform light sample fell: with that sample stratified over 16 samples the mean's
    // variance falls well under the layer's.
    auto [floor, layers] =
        floor_and_variance_layers(testing::lambertian(vec3(0.5f)), 0.5f, light_sampling::env);
    ASSERT_GT(layers, 1e-3);
    EXPECT_LT(floor, 0.25 * layers) << floor << " vs " << layers;
    EXPECT_GT(floor, 0.01 * layers) << floor << " vs " << layers;
    auto [lambert_floor, lambert_layers] =
        floor_and_variance_layers(testing::lambertian(vec3(0.5f)), 0.5f, light_sampling::mis);
    ASSERT_GT(lambert_layers, 1e-6);
    EXPECT_LT(lambert_floor, lambert_layers);
    EXPECT_GT(lambert_floor, 0.1 * lambert_layers);
}

// A smooth truth, and two independent noisy halves of it.
image truth_plus_noise(float sigma, uint64_t seed) {
    image img(64, 64, 3);
    pcg32 rng(seed, 3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c) {
                float truth = 1 + 0.5f * std::sin(0.1f * float(x + y + c));
                img.at(x, y, c) = truth + sigma * 3.4641f * (to_unit_float(rng.next()) - 0.5f);  // sd sigma
            }
    return img;
}

TEST(noise_floor, tells_two_percent_off_from_too_noisy_to_say) {
    image truth = truth_plus_noise(0, 1), two_percent = truth;
    for (float& v : two_percent.data) v *= 1.02f;
    pixel_mask mask(64 * 64, 1);
    // a clean reference: the 2% error stands out, and the corrected MSE is the true one
    noise_floor_report clean =
        noise_floor(two_percent, truth_plus_noise(0.01f, 2), truth_plus_noise(0.01f, 3), mask);
    double true_mse = 0;
    for (size_t i = 0; i < truth.data.size(); ++i)
        true_mse += double((two_percent.data[i] - truth.data[i]) * (two_percent.data[i] - truth.data[i]));
    true_mse /= double(truth.data.size());
    EXPECT_TRUE(clean.significant);
    EXPECT_NEAR(clean.mse.corrected, true_mse, 4 * clean.mse.standard_error);
    EXPECT_NEAR(clean.relative_rms_corrected, 0.02, 0.004);
    // a reference ten times noisier than the error: nothing to say
    noise_floor_report noisy =
        noise_floor(two_percent, truth_plus_noise(0.5f, 2), truth_plus_noise(0.5f, 3), mask);
    EXPECT_FALSE(noisy.significant);
    EXPECT_GT(noisy.mse.floor, 50 * true_mse);
}

// Two renders of the default scene with their id layers, and an approximation of it, made once.
struct compare_files {
    temp_dir dir;
    compare_files() {
        std::string scene = std::string(IBLAB_SCENES) + "/default.json";
        for (auto [seed, name] : {std::pair{0, "a"}, std::pair{1, "b"}})
            EXPECT_EQ(run_iblab({"render", scene, "--width", "64", "--height", "48", "-q", "--spp", "4",
                                 "--seed", std::to_string(seed), "--aov", "mesh_id,material_id", "-o",
                                 dir.file(std::string(name) + ".exr")},
                                dir)
                          .status,
                      0);
        run_result r = run_iblab({"approx", scene, "--width", "64", "--height", "48", "--ao", "none", "-o",
                                  dir.file("approx.exr")},
                                 dir);
        EXPECT_EQ(r.status, 0) << r.err;
    }
};

TEST(compare_command, report_map_masks_and_noise_floor) {
    compare_files f;
    auto path = [&](const char* name) { return f.dir.file(name); };
    run_result r = run_iblab({"compare", path("approx.exr"), path("a.exr"), "--ref-b", path("b.exr"), "-o",
                              path("out/report.json"), "--map", path("out/err.png")},
                             f.dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(path("out/err.png")));
    std::ifstream in(path("out/report.json"));
    nlohmann::json j = nlohmann::json::parse(in);
    for (const char* key :
         {"mask", "metrics", "largest_difference", "definitions", "per_material", "noise_floor"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_LT(j["mask"]["pixels"].get<int>(), 64 * 48);  // the background is out
    EXPECT_EQ(j["per_material"].size(), 5u);
    for (const char* key : {"mse", "rmse", "relmse", "mae", "smape", "psnr_db"})
        EXPECT_TRUE(j["metrics"]["overall"].contains(key) && j["metrics"]["G"].contains(key)) << key;
    EXPECT_GT(j["metrics"]["flip"]["mean"].get<double>(), 0);
    // one material by name, from the reference's .json
    r = run_iblab(
        {"compare", path("approx.exr"), path("a.exr"), "--mask", "material:glass", "-o", path("glass.json")},
        f.dir);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream glass_in(path("glass.json"));
    nlohmann::json glass = nlohmann::json::parse(glass_in);
    int glass_pixels = glass["mask"]["pixels"];
    EXPECT_GT(glass_pixels, 20);
    EXPECT_EQ(glass_pixels, j["per_material"][2]["pixels"].get<int>());
}

TEST(compare_command, bad_input_is_one_line_and_no_output) {
    compare_files f;
    auto fails = [&](std::vector<std::string> args, const std::string& names) {
        args.insert(args.begin(), "compare");
        args.insert(args.end(), {"-o", f.dir.file("out/report.json")});
        run_result r = run_iblab(args, f.dir);
        EXPECT_NE(r.status, 0) << shell_command_line(args);
        EXPECT_NE(r.err.find("iblab: error: "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(f.dir.file("out"))) << shell_command_line(args);
    };
    // another size
    ASSERT_EQ(run_iblab({"render", std::string(IBLAB_SCENES) + "/default.json", "--width", "32", "--height",
                         "24", "--spp", "1", "-q", "-o", f.dir.file("small.exr")},
                        f.dir)
                  .status,
              0);
    fails({f.dir.file("small.exr"), f.dir.file("a.exr")}, f.dir.file("small.exr") + ": is 32x24");
    fails({f.dir.file("approx.exr"), f.dir.file("missing.exr")}, f.dir.file("missing.exr"));
    fails({f.dir.file("approx.exr"), f.dir.file("a.exr"), "--mask", "material:marble"}, "no material named");
    // a NaN in the test image
    image nan = read_image(f.dir.file("approx.exr"));
    nan.at(5, 7, 2) = NAN;
    write_exr(f.dir.file("nan.exr"), {{"", &nan}});
    fails({f.dir.file("nan.exr"), f.dir.file("a.exr")},
          f.dir.file("nan.exr") + ": pixel (5, 7) channel B is NaN");
    // the approximation has no id layers to mask by
    fails({f.dir.file("a.exr"), f.dir.file("approx.exr"), "--mask", "mesh:0"}, "has no mesh_id layer");
}

}  // namespace
}  // namespace iblab
