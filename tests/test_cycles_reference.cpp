// tools/cycles_reference.py, the independent reference: Blender Cycles renders what iblab renders,
// two seeds of each held to the channel means and, pixel by pixel, to both renderers' noise
// (bench_cycles' agreement check), with the `direct` integrator.
// - Punctual lights (CONVENTIONS 4: delta lights in the map's units), the environment black, so
//   that any difference of convention shows: the importer's 683 lm/W, its soft shadows, a node
//   outside the scene (the importer brings in every node), a spot light (both ignore it). Each
//   of these fails it (checked by hand). Blind: a sun of Cycles' default 0.5-degree disk, whose
//   penumbrae are below the noise here.
// - A base colour texture, filtered bilinearly: decoded to linear before filtering (Cycles
//   filters a byte sRGB image as encoded: that fails it, 30 standard errors off); the vertex
//   colours and the texture transform iblab ignores, ignored (the importer applies both).
// - Tinted glass: the refraction tinted, not the reflection.
// Skipped without Blender (make bench-deps installs Debian's).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "bench/cycles_reference.h"
#include "bench/efficiency.h"
#include "core/image.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;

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

// Two renders of a card by each renderer (seeds 1 and 2), `direct`; iblab's stderr in `iblab_err`.
struct both_renders {
    std::vector<image> iblab, cycles;
    std::string iblab_err;
};
both_renders render_both(const temp_dir& dir, const std::string& card, int spp) {
    both_renders out;
    for (int seed : {1, 2}) {
        std::string file = dir.file(fmt::format("iblab{}.exr", seed));
        testing::run_result r =
            testing::run_iblab({"render", card, "--spp", std::to_string(spp), "--seed", std::to_string(seed),
                                "--integrator", "direct", "-q", "-o", file},
                               dir);
        EXPECT_EQ(r.status, 0) << r.err;
        out.iblab_err += r.err;
        if (std::optional<image> i = read_layer(file, "")) out.iblab.push_back(std::move(*i));
        file = dir.file(fmt::format("cycles{}.exr", seed));
        int status = bench::run_cycles_reference(
            bench::find_blender(), card,
            {"--spp", std::to_string(spp), "--seed", std::to_string(seed), "--direct", "-o", file},
            dir.file("cycles.log"));
        EXPECT_EQ(status, 0) << "Blender failed: see " << dir.file("cycles.log");
        if (std::optional<image> i = read_layer(file, "")) out.cycles.push_back(std::move(*i));
    }
    return out;
}

// Every channel's mean within `tolerance` (relative), the image lit (a mean above `lit`), and
// pixel by pixel within both renderers' noise (bench_cycles' agreement check).
void expect_agreement(const both_renders& r, double tolerance, double lit) {
    ASSERT_EQ(r.iblab.size(), 2u);
    ASSERT_EQ(r.cycles.size(), 2u);
    for (int c = 0; c < 3; ++c) {
        double sum_iblab = 0, sum_cycles = 0;
        for (size_t i = size_t(c); i < r.iblab[0].data.size(); i += 3) {
            sum_iblab += double(r.iblab[0].data[i]) + double(r.iblab[1].data[i]);
            sum_cycles += double(r.cycles[0].data[i]) + double(r.cycles[1].data[i]);
        }
        EXPECT_GT(sum_iblab / double(r.iblab[0].data.size() / 3) / 2, lit) << "channel " << c << " lit";
        EXPECT_NEAR(sum_cycles / sum_iblab, 1, tolerance) << "channel " << c;
    }
    bench::agreement g = bench::references_agree(r.iblab[0], r.iblab[1], r.cycles[0], r.cycles[1],
                                                 pixel_mask(r.iblab[0].data.size() / 3, 1));
    EXPECT_TRUE(g.within_noise()) << "difference " << g.difference << " +- " << g.standard_error
                                  << " (measured " << g.measured << ", noise " << g.noise << ")";
}

#define SKIP_WITHOUT_BLENDER()         \
    if (bench::find_blender().empty()) \
    GTEST_SKIP() << "Blender is not installed (BLENDER or `blender` on PATH; make bench-deps installs it)"

TEST(cycles_reference, renders_punctual_lights_as_iblab_does) {
    SKIP_WITHOUT_BLENDER();
    temp_dir dir;
    write_lit_scene(dir);
    both_renders r = render_both(dir, dir.file("lit.json"), 128);
    EXPECT_NE(r.iblab_err.find("spot"), std::string::npos) << "iblab says it ignores the spot light";
    expect_agreement(r, 0.003, 0.1);  // the shadows' edges pixel by pixel
}

// A floor and a wall with a 16 x 16 sRGB checker of colour ramps, repeated twice on the floor,
// filtered bilinearly: its edges and the ramps' wrap test that both renderers decode each texel
// to linear before they filter, and agree on texel centres, wrapping and the image's orientation.
void write_textured_scene(const temp_dir& dir) {
    constexpr int side = 16;
    std::vector<uint8_t> texels;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
            for (int v : {40 + 200 * ((x / 4 + y / 4) % 2), 255 * x / (side - 1), 255 * y / (side - 1)})
                texels.push_back(uint8_t(v));
    image checker(side, side, 3);
    for (size_t i = 0; i < texels.size(); ++i) checker.data[i] = float(texels[i]) / 255;  // back exactly
    write_png(dir.file("checker.png"), checker, "a checker texture");

    const float positions[8][3] = {{-2, 0, -2},         {2, 0, -2},           {2, 0, 2},
                                   {-2, 0, 2},          {-0.8f, 0.2f, -0.5f}, {0.8f, 0.2f, -0.5f},
                                   {0.8f, 1.4f, -0.2f}, {-0.8f, 1.4f, -0.2f}};
    const float wall_normal[3] = {0, -0.242536f, 0.970143f};  // (0, -0.3, 1.2) normalized
    const float uvs[8][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 1}, {1, 1}, {1, 0}, {0, 0}};
    const uint16_t indices[12] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7};
    std::ofstream bin(dir.file("scene.bin"), std::ios::binary);
    bin.write(reinterpret_cast<const char*>(positions), sizeof(positions));
    for (int v = 0; v < 8; ++v) {
        const float up[3] = {0, 1, 0};
        bin.write(reinterpret_cast<const char*>(v < 4 ? up : wall_normal), sizeof(up));
    }
    bin.write(reinterpret_cast<const char*>(uvs), sizeof(uvs));
    bin.write(reinterpret_cast<const char*>(indices), sizeof(indices));
    const float red[8][4] = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1},
                             {1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
    bin.write(reinterpret_cast<const char*>(red), sizeof(red));  // COLOR_0, which iblab ignores
    bin.close();
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"COLOR_0", 4}}},
              {"indices", 3},
              {"material", 0}}}}}}},
        {"materials",
         {{{"pbrMetallicRoughness",
            {{"baseColorFactor", {0.9, 0.8, 1.0, 1.0}},
             {"baseColorTexture",
              {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {3.0, 3.0}}}}}}}},
             {"metallicFactor", 0.0},
             {"roughnessFactor", 1.0}}}}}},
        {"textures", {{{"source", 0}, {"sampler", 0}}}},
        {"images", {{{"uri", "checker.png"}}}},
        {"samplers", {{{"wrapS", 10497}, {"wrapT", 10497}, {"magFilter", 9729}}}},
        {"buffers", {{{"uri", "scene.bin"}, {"byteLength", 408}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 96}},
          {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 96}},
          {{"buffer", 0}, {"byteOffset", 192}, {"byteLength", 64}},
          {{"buffer", 0}, {"byteOffset", 256}, {"byteLength", 24}},
          {{"buffer", 0}, {"byteOffset", 280}, {"byteLength", 128}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 8},
           {"type", "VEC3"},
           {"min", {-2, 0, -2}},
           {"max", {2, 1.4, 2}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", 8}, {"type", "VEC3"}},
          {{"bufferView", 2}, {"componentType", 5126}, {"count", 8}, {"type", "VEC2"}},
          {{"bufferView", 3}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}},
          {{"bufferView", 4}, {"componentType", 5126}, {"count", 8}, {"type", "VEC4"}}}},
        {"extensionsUsed", {"KHR_texture_transform"}}};
    std::ofstream(dir.file("textured.gltf")) << doc.dump();
    nlohmann::json card = {
        {"gltf", "textured.gltf"},
        {"environment", {{"file", (fs::path(IBLAB_SCENES) / "env" / "courtyard.exr").string()}}},
        {"camera", {{"eye", {0, 1.6, 3.0}}, {"target", {0, 0.5, -0.3}}, {"up", {0, 1, 0}}, {"yfov_deg", 45}}},
        {"film", {{"width", 80}, {"height", 60}}}};
    std::ofstream(dir.file("textured.json")) << card.dump();
}

TEST(cycles_reference, filters_base_colour_textures_as_iblab_does) {
    SKIP_WITHOUT_BLENDER();
    temp_dir dir;
    write_textured_scene(dir);
    if (HasFatalFailure()) return;
    expect_agreement(render_both(dir, dir.file("textured.json"), 128), 0.01, 0.1);
}

// The study's glass sphere on a floor, its glass tinted: iblab tints what it refracts, not what
// it reflects (Cycles' Glass BSDF tints both: that fails it).
TEST(cycles_reference, tints_glass_as_iblab_does) {
    SKIP_WITHOUT_BLENDER();
    temp_dir dir;
    const fs::path study = fs::path(IBLAB_SCENES) / "study";
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(study / "glass_sphere.gltf"));
    fs::copy_file(study / "meshes.bin", dir.path / "meshes.bin");
    nlohmann::json& glass = doc["materials"][1];
    ASSERT_TRUE(glass["extensions"].contains("KHR_materials_transmission"));
    glass["pbrMetallicRoughness"]["baseColorFactor"] = {0.3, 0.6, 1.0, 1.0};
    std::ofstream(dir.file("tinted.gltf")) << doc.dump();
    nlohmann::json card = nlohmann::json::parse(std::ifstream(fs::path(IBLAB_SCENES) / "glass_sphere.json"));
    card["gltf"] = "tinted.gltf";
    card["environment"]["file"] =
        (fs::path(IBLAB_SCENES) / card["environment"]["file"].get<std::string>()).string();
    card["film"] = {{"width", 80}, {"height", 60}};
    std::ofstream(dir.file("tinted.json")) << card.dump();
    expect_agreement(render_both(dir, dir.file("tinted.json"), 128), 0.01, 0.05);
}

}  // namespace
}  // namespace iblab
