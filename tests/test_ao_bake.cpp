// Per-vertex ambient occlusion on configurations with known answers, and the baked glTF.
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "approx/ao_bake.h"
#include "approx/approx_render.h"
#include "core/process.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

// A 2 x 2 floor at y = 0 (vertex 1 is its corner (1, 0, 1)) and some occluders.
float corner_ao(std::vector<mesh> occluders, int rays = 4096) {
    std::vector<mesh> meshes{testing::make_quad({0, 0, 0}, {0, 1, 0}, 2, 0)};
    for (mesh& m : occluders) meshes.push_back(std::move(m));
    scene s = testing::make_scene(std::move(meshes), {testing::lambertian(vec3(0.5f))},
                                  constant_envmap(vec3(1)), camera{}, 4, 4);
    bvh accel(s);
    ao_bake_options options;
    options.rays = rays;
    std::vector<float> ao = bake_vertex_ao(s, accel, 0, options);
    EXPECT_NEAR(s.meshes[0].positions[1].x, 1, 1e-6);
    EXPECT_NEAR(s.meshes[0].positions[1].z, 1, 1e-6);
    return ao[1];
}

// The same configurations per pixel (iblab approx --ao pixel): a white floor in a constant
// environment of 1, E = pi, so each pixel is its AO; seen obliquely so that no occluder is in the
// way, with a narrow field of view on points near the corner.
float pixel_ao(std::vector<mesh> occluders) {
    std::vector<mesh> meshes{testing::make_quad({0, 0, 0}, {0, 1, 0}, 2, 0)};
    for (mesh& m : occluders) meshes.push_back(std::move(m));
    scene s = testing::make_scene(std::move(meshes), {testing::lambertian(vec3(1))}, constant_envmap(vec3(1)),
                                  look_at({-2, 2, -2}, {0.85f, 0, 0.85f}, {0, 1, 0}, 2 * pi / 180), 4, 4);
    bvh accel(s);
    approx_options o;
    o.ao = ao_source::pixel;
    o.ao_rays = 4096;
    image img = render_approx(s, accel, o).beauty;
    double sum = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) sum += double(img.at(x, y, 0));
    return float(sum / (img.width * img.height));
}

mesh wall(vec3 centre, vec3 normal) {
    return testing::make_quad(centre, normal, 1000, 0);
}

TEST(ao_bake, open_plane_is_one) {
    EXPECT_EQ(corner_ao({}), 1.0f);
}

TEST(ao_bake, foot_of_an_infinite_wall_is_one_half) {
    EXPECT_NEAR(corner_ao({wall({1.001f, 0, 0}, {-1, 0, 0})}), 0.5, 0.01);
}

TEST(ao_bake, inside_a_two_wall_corner_is_one_quarter) {
    EXPECT_NEAR(corner_ao({wall({1.001f, 0, 0}, {-1, 0, 0}), wall({0, 0, 1.001f}, {0, 0, -1})}), 0.25, 0.01);
}

TEST(ao_bake, under_a_sphere_is_one_minus_r_over_d_squared) {
    EXPECT_NEAR(corner_ao({testing::make_sphere({1, 3, 1}, 1, 256, 128, false, 0)}), 1 - 1.0 / 9, 0.01);
}

TEST(ao_pixel, open_plane_is_one) {
    EXPECT_NEAR(pixel_ao({}), 1, 1e-5);
}

TEST(ao_pixel, foot_of_an_infinite_wall_is_one_half) {
    EXPECT_NEAR(pixel_ao({wall({1.001f, 0, 0}, {-1, 0, 0})}), 0.5, 0.01);
}

TEST(ao_pixel, inside_a_two_wall_corner_is_one_quarter) {
    EXPECT_NEAR(pixel_ao({wall({1.001f, 0, 0}, {-1, 0, 0}), wall({0, 0, 1.001f}, {0, 0, -1})}), 0.25, 0.01);
}

TEST(ao_pixel, under_a_sphere_is_one_minus_r_over_d_squared) {
    // seen a little off the foot of the sphere: (r / d)^2 cos(tilt) changes by under 1e-3 there
    EXPECT_NEAR(pixel_ao({testing::make_sphere({0.85f, 3, 0.85f}, 1, 256, 128, false, 0)}), 1 - 1.0 / 9,
                0.01);
}

TEST(ao_bake, bake_ao_writes_ao_on_every_primitive_and_keeps_the_rest) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("iblab_bake_" + std::to_string(getpid()));
    std::string input = std::string(IBLAB_SCENES) + "/default.glb", output = (dir / "ao.glb").string();
    ao_bake_options options;
    options.rays = 16;
    bake_ao_command(input, output, options);
    tinygltf::TinyGLTF gltf;
    tinygltf::Model before, after;
    std::string err, warning;
    ASSERT_TRUE(gltf.LoadBinaryFromFile(&before, &err, &warning, input)) << err;
    ASSERT_TRUE(gltf.LoadBinaryFromFile(&after, &err, &warning, output)) << err;
    EXPECT_EQ(after.nodes.size(), before.nodes.size());
    EXPECT_EQ(after.materials.size(), before.materials.size());
    EXPECT_EQ(after.cameras.size(), before.cameras.size());
    EXPECT_EQ(after.extensionsUsed, before.extensionsUsed);
    ASSERT_EQ(after.meshes.size(), before.meshes.size());
    for (size_t m = 0; m < after.meshes.size(); ++m)
        for (size_t p = 0; p < after.meshes[m].primitives.size(); ++p) {
            const auto& prim = after.meshes[m].primitives[p];
            ASSERT_TRUE(prim.attributes.count("_AO")) << m << ", " << p;
            const tinygltf::Accessor& ao = after.accessors[size_t(prim.attributes.at("_AO"))];
            EXPECT_EQ(ao.count, after.accessors[size_t(prim.attributes.at("POSITION"))].count);
            EXPECT_EQ(ao.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
            EXPECT_GE(ao.minValues[0], 0);
            EXPECT_LE(ao.maxValues[0], 1);
            // the other attributes still read the same bytes
            for (const auto& [name, index] : before.meshes[m].primitives[p].attributes) {
                const auto& a = before.accessors[size_t(index)];
                const auto& b = after.accessors[size_t(prim.attributes.at(name))];
                const auto& va = before.bufferViews[size_t(a.bufferView)];
                const auto& vb = after.bufferViews[size_t(b.bufferView)];
                ASSERT_EQ(va.byteLength, vb.byteLength);
                EXPECT_EQ(0, std::memcmp(before.buffers[size_t(va.buffer)].data.data() + va.byteOffset,
                                         after.buffers[size_t(vb.buffer)].data.data() + vb.byteOffset,
                                         va.byteLength))
                    << name;
            }
        }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

// The Khronos glTF-Validator (npm package gltf-validator, installed by `make test-deps` into
// tools/gltf_validator/node_modules) run by tools/validate_gltf.js; its report as JSON.
nlohmann::json validate_gltf(const std::string& file, const std::string& report) {
    std::vector<std::string> argv = {"node", std::string(IBLAB_SCENES) + "/../tools/validate_gltf.js", file};
    int status = run_process({.argv = argv, .out = to_file(report), .err = to_parent()}).status;
    EXPECT_EQ(status, 0) << shell_command_line(argv) << ": is gltf-validator installed? (make test-deps)";
    std::ifstream in(report);
    return nlohmann::json::parse(in, nullptr, false);
}

TEST(ao_bake, outputs_pass_the_khronos_gltf_validator) {
    if (!program_available("node"))
        GTEST_SKIP() << "node is not installed (the Makefile's test-deps install nodejs and npm): the "
                        "Khronos glTF-Validator cannot run";
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("iblab_bake_validator_" + std::to_string(getpid()));
    fs::create_directories(dir);
    // the three kinds of input: a .glb, a .gltf with its buffer as a data: URI, a .gltf with a .bin
    std::string glb = std::string(IBLAB_SCENES) + "/meshes/suzanne.glb";
    tinygltf::TinyGLTF gltf;
    tinygltf::Model model;
    std::string err, warning;
    ASSERT_TRUE(gltf.LoadBinaryFromFile(&model, &err, &warning, glb)) << err;
    std::string data_uri = (dir / "data_uri.gltf").string(), with_bin = (dir / "with_bin.gltf").string();
    ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, data_uri, true, true, true, false));
    model.buffers[0].uri = "with_bin.bin";
    ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, with_bin, true, false, true, false));
    ASSERT_TRUE(fs::exists(dir / "with_bin.bin"));
    {
        std::ifstream in(data_uri);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ASSERT_NE(text.find("data:application/octet-stream;base64,"), std::string::npos);
    }
    ao_bake_options options;
    options.rays = 4;
    for (const std::string& input : {glb, data_uri, with_bin}) {
        SCOPED_TRACE(input);
        std::string output = (dir / (fs::path(input).stem().string() + "_ao.glb")).string();
        bake_ao_command(input, output, options);
        nlohmann::json report = validate_gltf(output, (dir / "report.json").string());
        ASSERT_TRUE(report.is_object());
        const nlohmann::json& issues = report["issues"];
        EXPECT_EQ(issues["numErrors"], 0) << issues.dump(1);
        EXPECT_EQ(issues["numWarnings"], 0) << issues.dump(1);  // DATA_URI_GLB
        EXPECT_EQ(issues["numInfos"], 0) << issues.dump(1);
        EXPECT_EQ(issues["numHints"], 0) << issues.dump(1);  // BUFFER_VIEW_TARGET_MISSING
        // the buffer is the GLB's binary chunk
        EXPECT_EQ(report["info"]["resources"][0]["storage"], "glb") << report["info"].dump(1);
        EXPECT_EQ(report["info"]["resources"].size(), 1u);
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace iblab
