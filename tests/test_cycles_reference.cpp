// tools/cycles_reference.py, the independent reference: Blender Cycles renders what iblab renders.
// Here its punctual lights (CONVENTIONS 4: delta lights in the map's units), with the environment
// black and the `direct` integrator, so that both images are nearly free of noise and any
// difference of convention shows: the importer's 683 lm/W, its soft shadows, a light's colour, a
// node outside the scene (the importer brings in every node), a spot light (both ignore it); each
// of these fails it (checked by hand). Blind: a sun of Cycles' default 0.5-degree disk, whose
// penumbrae are below the noise here. Skipped without Blender (make bench-deps installs Debian's).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "bench/efficiency.h"
#include "renderer/image.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;

std::string blender_path() {
    return getenv("BLENDER") ? getenv("BLENDER") : "/usr/bin/blender";
}

// The study's diffuse scene (ground, walls, bunny, ball) lit by a warm sun and a bluish point
// light, with a second point light on a node outside the scene and a spot light in it.
void write_lit_scene(const temp_dir& dir) {
    const fs::path study = fs::path(IBLAB_SCENES) / "study";
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(study / "diffuse.gltf"));
    fs::copy_file(study / "meshes.bin", dir.path / "meshes.bin");
    doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "directional"}, {"color", {1.0, 0.9, 0.75}}, {"intensity", 3.0}},
        {{"type", "point"}, {"color", {0.7, 0.8, 1.0}}, {"intensity", 1.5}},
        {{"type", "point"}, {"intensity", 40.0}},
        {{"type", "spot"}, {"intensity", 40.0}, {"spot", {{"outerConeAngle", 0.6}}}}};
    double tilt = -50 * std::numbers::pi / 180;  // the sun: -Z turned 50 degrees down about +X
    auto light_node = [](int light) { return nlohmann::json{{"KHR_lights_punctual", {{"light", light}}}}; };
    nlohmann::json& nodes = doc["nodes"];
    size_t first = nodes.size();
    nodes.push_back(
        {{"rotation", {std::sin(tilt / 2), 0.0, 0.0, std::cos(tilt / 2)}}, {"extensions", light_node(0)}});
    nodes.push_back({{"translation", {0.6, 1.3, 0.9}}, {"extensions", light_node(1)}});
    nodes.push_back({{"translation", {0.0, 1.0, 1.0}}, {"extensions", light_node(2)}});  // not in the scene
    nodes.push_back({{"translation", {0.0, 2.0, 0.0}},
                     {"rotation", {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)}},  // pointing down
                     {"extensions", light_node(3)}});
    for (size_t n : {first, first + 1, first + 3}) doc["scenes"][0]["nodes"].push_back(n);
    doc["extensionsUsed"].push_back("KHR_lights_punctual");
    std::ofstream(dir.file("lit.gltf")) << doc.dump();
    nlohmann::json card = {
        {"gltf", "lit.gltf"},
        {"environment",
         {{"file", (fs::path(IBLAB_SCENES) / "env" / "city.exr").string()}, {"intensity", 0.0}}},
        {"camera",
         {{"eye", {1.2, 1.5, 3.6}}, {"target", {-0.3, 0.45, -0.3}}, {"up", {0, 1, 0}}, {"yfov_deg", 40}}},
        {"film", {{"width", 80}, {"height", 60}}}};
    std::ofstream(dir.file("lit.json")) << card.dump();
}

TEST(cycles_reference, renders_punctual_lights_as_iblab_does) {
    if (!fs::exists(blender_path()))
        GTEST_SKIP() << blender_path() << " is not installed (make bench-deps installs Debian's blender)";
    temp_dir dir;
    write_lit_scene(dir);
    const int spp = 128;
    std::vector<image> iblab, cycles;  // two seeds each
    for (int seed : {1, 2}) {
        std::string out = dir.file(fmt::format("iblab{}.exr", seed));
        testing::run_result r =
            testing::run_iblab(fmt::format("render {} --spp {} --seed {} --integrator direct -q -o {}",
                                           dir.file("lit.json"), spp, seed, out),
                               dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.err.find("spot"), std::string::npos) << "iblab says it ignores the spot light";
        iblab.push_back(*read_layer(out, ""));
        out = dir.file(fmt::format("cycles{}.exr", seed));
        std::string command = fmt::format(
            "'{}' -b --factory-startup --python-exit-code 1 -P '{}/tools/cycles_reference.py' -- '{}' --spp "
            "{} "
            "--seed {} --direct -o '{}' > '{}' 2>&1",
            blender_path(), IBLAB_SOURCE_DIR, dir.file("lit.json"), spp, seed, out, dir.file("cycles.log"));
        ASSERT_EQ(std::system(command.c_str()), 0) << "Blender failed: see " << dir.file("cycles.log");
        cycles.push_back(*read_layer(out, ""));
    }
    // every channel's mean: the lights' units and colours
    for (int c = 0; c < 3; ++c) {
        double sum_iblab = 0, sum_cycles = 0;
        for (size_t i = size_t(c); i < iblab[0].data.size(); i += 3) {
            sum_iblab += double(iblab[0].data[i]) + double(iblab[1].data[i]);
            sum_cycles += double(cycles[0].data[i]) + double(cycles[1].data[i]);
        }
        EXPECT_GT(sum_iblab / double(iblab[0].data.size() / 3), 0.2) << "the lights must light the scene";
        EXPECT_NEAR(sum_cycles / sum_iblab, 1, 0.003) << "channel " << c;
    }
    // pixel by pixel, within both renderers' noise: the shadows' edges
    bench::agreement g = bench::references_agree(iblab[0], iblab[1], cycles[0], cycles[1],
                                                 pixel_mask(iblab[0].data.size() / 3, 1));
    EXPECT_TRUE(g.within_noise()) << "difference " << g.difference << " +- " << g.standard_error
                                  << " (measured " << g.measured << ", noise " << g.noise << ")";
}

}  // namespace
}  // namespace iblab
