// `fit image` recovers the parameters of a ground truth made by the approximation itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "fit/image_fit.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

struct glass_scene {
    scene s;
    std::unique_ptr<bvh> accel;
    glass_scene() {
        // a glass sphere filling most of the film, before a map with structure to refract
        s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 64, 32, true, 0)}, {testing::glass(1.5f)},
                                load_envmap(std::string(IBLAB_TEST_DATA) + "/sunrise.exr", "latlong"),
                                look_at({0, 0, 3.2f}, {0, 0, 0}, {0, 1, 0}, 40 * pi / 180), 40, 40);
        accel = std::make_unique<bvh>(s);
    }
    image approx(const approx_options& o) const { return render_approx(s, *accel, o).beauty; }
};

TEST(image_fit, recovers_eta_and_power_of_an_approx_made_reference) {
    glass_scene g;
    approx_options truth;
    truth.eta = 0.7f;
    truth.fresnel_power = 3;
    image reference = g.approx(truth);
    image_fit_options o;  // starts from the material's 1 / 1.5 and power 5
    image_fit_result r = fit_image(g.s, *g.accel, reference, o);
    EXPECT_GT(r.glass_pixels, 600);
    EXPECT_NEAR(r.etas_before.y, 1 / 1.5f, 1e-6);
    EXPECT_GT(r.rms_before, 1e-3);
    EXPECT_NEAR(r.etas_after.y, 0.7, 1e-4) << r.summary;
    EXPECT_NEAR(r.power_after, 3, 1e-3) << r.summary;
    EXPECT_LT(r.rms_after, 0.05 * r.rms_before);
}

TEST(image_fit, recovers_one_eta_per_channel) {
    glass_scene g;
    approx_options truth;
    truth.etas = vec3(0.65f, 0.67f, 0.69f);
    truth.fresnel_power = 4;
    image reference = g.approx(truth);
    image_fit_options o;
    o.parameters = parse_image_fit_parameters("etas,power");
    image_fit_result r = fit_image(g.s, *g.accel, reference, o);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(r.etas_after[c], truth.etas->operator[](c), 1e-4) << c << r.summary;
    EXPECT_NEAR(r.power_after, 4, 1e-3) << r.summary;
}

TEST(image_fit, parameters_parse) {
    EXPECT_EQ(parse_image_fit_parameters("power").size(), 1u);
    EXPECT_THROW(parse_image_fit_parameters("eta,etas"), error);
    EXPECT_THROW(parse_image_fit_parameters("eta,gamma"), error);
    EXPECT_THROW(parse_image_fit_parameters("power,power"), error);
}

TEST(image_fit, command_writes_json_and_plot_or_nothing) {
    testing::temp_dir dir;
    std::string scene = std::string(IBLAB_SCENES) + "/default.json";
    ASSERT_EQ(testing::run_iblab({"render", scene, "--width", "48", "--height", "36", "--spp", "2", "-q",
                                  "-o", dir.file("gt.exr")},
                                 dir)
                  .status,
              0);
    testing::run_result r =
        testing::run_iblab({"fit", "image", scene, "--width", "48", "--height", "36", "--reference",
                            dir.file("gt.exr"), "-o", dir.file("out/fit.json")},
                           dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir.file("out/fit.png")));
    std::ifstream in(dir.file("out/fit.json"));
    nlohmann::json j = nlohmann::json::parse(in);
    for (const char* key : {"eta", "etas", "power", "before", "after", "glass_pixels", "ceres_summary"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_LE(j["after"]["rms"].get<double>(), j["before"]["rms"].get<double>());
    // a reference of another size: one line, nothing written
    r = testing::run_iblab(
        {"fit", "image", std::string(IBLAB_SCENES) + "/default.json", "--width", "40", "--height", "30",
         "--reference", dir.file("gt.exr"), "-o", dir.file("bad/fit.json")},
        dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find(dir.file("gt.exr") + ": is 48x36, but the scene's film is 40x30"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad")));
}

}  // namespace
}  // namespace iblab
