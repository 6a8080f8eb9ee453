// The study's stability sweeps: those the materials in view call for, each lit one once per map,
// and the whole study folder written with their charts and the report.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "study/study.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace fs = std::filesystem;

namespace iblab {
namespace {

using nlohmann::json;

std::vector<std::string> kinds_of(const std::vector<study_sweep>& sweeps) {
    std::vector<std::string> out;
    for (const study_sweep& s : sweeps) out.push_back(to_string(s.options.kind));
    return out;
}

TEST(study_sweeps, the_materials_in_view_choose_the_sweeps) {
    const std::string map = std::string(IBLAB_TEST_DATA) + "/sunrise.exr";
    // glass in view, a diffuse floor out of view: the glass's sweeps, two of which light with the map
    sweep_scene glass{
        "glass",
        map,
        {{0, "glass", material_type::dielectric, 100}, {1, "floor", material_type::lambertian, 0}}};
    std::vector<study_sweep> sweeps = plan_study_sweeps({glass}, study_sweep_size::quick);
    EXPECT_EQ(kinds_of(sweeps),
              (std::vector<std::string>{"fresnel", "refraction", "tessellation", "sampling"}));
    for (const study_sweep& s : sweeps) {
        const bool lit = s.options.kind == sweep_kind::tessellation || s.options.kind == sweep_kind::sampling;
        EXPECT_EQ(s.environment, lit ? map : "") << to_string(s.options.kind);
        EXPECT_EQ(s.options.env, s.environment);
        EXPECT_TRUE(s.options.quick);
        ASSERT_EQ(s.scenes.size(), 1u);
        EXPECT_EQ(s.scenes[0].scene, "glass");
        EXPECT_FALSE(s.scenes[0].why.empty());
    }
    EXPECT_TRUE(plan_study_sweeps({glass}, study_sweep_size::none).empty());
    EXPECT_FALSE(plan_study_sweeps({glass}, study_sweep_size::full)[0].options.quick);

    // a glossy scene: parallax and sampling, not the per-vertex tessellation
    sweep_scene steel{"steel", map, {{0, "steel", material_type::glossy, 5}}};
    EXPECT_EQ(kinds_of(plan_study_sweeps({steel}, study_sweep_size::quick)),
              (std::vector<std::string>{"parallax", "sampling"}));

    // two mirror scenes under one map share its sweeps; a third under another map gets its own
    testing::temp_dir dir;
    testing::write_small_sunrise(dir.file("small.exr"));
    sweep_scene a{"a", map, {{0, "chrome", material_type::mirror, 10}}},
        b{"b", map, {{0, "chrome", material_type::mirror, 5}}},
        c{"c", dir.file("small.exr"), {{0, "chrome", material_type::mirror, 10}}};
    sweeps = plan_study_sweeps({a, b, c}, study_sweep_size::quick);
    ASSERT_EQ(kinds_of(sweeps), (std::vector<std::string>{"parallax", "parallax", "tessellation",
                                                          "tessellation", "sampling", "sampling"}));
    EXPECT_EQ(sweeps[0].environment, map);
    ASSERT_EQ(sweeps[0].scenes.size(), 2u);
    EXPECT_EQ(sweeps[0].scenes[1].scene, "b");
    EXPECT_EQ(sweeps[1].environment, dir.file("small.exr"));
    EXPECT_EQ(study_sweep_folder(sweeps, 0), "images/sweeps/parallax-sunrise");
    EXPECT_EQ(study_sweep_folder(sweeps, 1), "images/sweeps/parallax-small");
    // the sweep runs under the scene's map, not the bundled one
    EXPECT_NE(run_sweep(sweeps[0].options).summary, run_sweep(sweeps[1].options).summary);
}

TEST(study_sweeps, the_study_folder_holds_their_charts_and_the_report_shows_them) {
    // the mirror sphere alone: its sweeps (parallax, tessellation, sampling), under the scene's own
    // map, a coarse one (64 x 32: the sampling sweep must split its texels to paint a 1-degree sun)
    testing::temp_dir dir;
    testing::write_small_sunrise(dir.file("sky.exr"));
    std::string card = dir.file("mirror.json");
    std::ofstream(card) << json{
        {"gltf", std::string(IBLAB_SCENES) + "/study/mirror_sphere.gltf"},
        {"environment", {{"file", dir.file("sky.exr")}}},
        {"camera", {{"eye", {0, 0.45, 3.0}}, {"target", {0, 0.45, 0}}, {"yfov_deg", 30}}},
        {"film",
         {{"width", 20},
          {"height", 16}}}}.dump();
    study_options o;
    o.cards = {card};
    o.reference.time_budget = 1;
    o.reference.direct_spp = 4;
    o.reference.cache_dir = dir.file("cache");
    o.frame_repeats = 1;
    study_command(o, dir.file("out"));

    std::ifstream in(dir.file("out/results.json"));
    json results = json::parse(in);
    std::vector<std::string> kinds;
    for (const json& sweep : results["sweeps"]) {
        kinds.push_back(sweep["sweep"]);
        EXPECT_EQ(sweep["environment"], dir.file("sky.exr"));
        EXPECT_EQ(sweep["non_finite"], 0);
        EXPECT_EQ(sweep["for"][0]["scene"], "mirror");
        ASSERT_FALSE(sweep["images"].empty());
        for (const auto& [name, path] : sweep["images"].items()) {
            EXPECT_GT(fs::file_size(dir.file("out/" + path.get<std::string>())), 1000u) << path;
            std::string svg = path.get<std::string>();
            svg.replace(svg.size() - 4, 4, ".svg");
            EXPECT_TRUE(fs::exists(dir.file("out/" + svg))) << svg;
        }
    }
    EXPECT_EQ(kinds, (std::vector<std::string>{"parallax", "tessellation", "sampling"}));
    std::ifstream page_in(dir.file("out/report.html"));
    std::string page((std::istreambuf_iterator<char>(page_in)), {});
    EXPECT_NE(page.find("<h2>Stability sweeps"), std::string::npos);
    EXPECT_NE(page.find("href=\"#sweep-parallax-sky\""), std::string::npos);
    EXPECT_NE(page.find("id=\"sweep-parallax-sky\""), std::string::npos);
}

}  // namespace
}  // namespace iblab
