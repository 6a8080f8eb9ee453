// Loading scenes: glTF through tinygltf (transforms, indices, normals, materials, cameras,
// lights), the scene card, and bad input: one clear line naming the file, a non-zero exit,
// no partial output.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/image.h"
#include "core/process.h"
#include "scene/scene.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::temp_dir;

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? table[v & 63] : '=';
    }
    return out;
}

// A glTF document under construction: one buffer of raw bytes, accessors appended to it.
struct gltf_builder {
    json doc = {
        {"asset", {{"version", "2.0"}}}, {"bufferViews", json::array()}, {"accessors", json::array()}};
    std::vector<unsigned char> bytes;

    int add_accessor(const void* data, size_t size, int component_type, const char* type, size_t count) {
        while (bytes.size() % 4) bytes.push_back(0);
        size_t offset = bytes.size();
        bytes.insert(bytes.end(), static_cast<const unsigned char*>(data),
                     static_cast<const unsigned char*>(data) + size);
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
        doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                    {"componentType", component_type},
                                    {"type", type},
                                    {"count", count}});
        return int(doc["accessors"].size()) - 1;
    }
    int add_vec3(const std::vector<float>& v) {
        return add_accessor(v.data(), v.size() * 4, 5126, "VEC3", v.size() / 3);
    }
    int add_indices(const std::vector<uint16_t>& v) {
        return add_accessor(v.data(), v.size() * 2, 5123, "SCALAR", v.size());
    }

    std::string write(const std::string& path) {
        doc["buffers"] = json::array({{{"byteLength", bytes.size()},
                                       {"uri", "data:application/octet-stream;base64," + base64(bytes)}}});
        std::ofstream(path) << doc.dump();
        return path;
    }
};

const std::vector<float> triangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

TEST(gltf, non_indexed_triangle_without_material_is_lambertian_08) {
    temp_dir dir;
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
    b.doc["nodes"] = {{{"mesh", 0}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    ASSERT_EQ(c.meshes.size(), 1u);
    EXPECT_EQ(c.meshes[0].triangles.size(), 1u);
    EXPECT_TRUE(c.meshes[0].normals.empty());
    const material& m = c.materials[size_t(c.meshes[0].material)];
    EXPECT_EQ(m.type, material_type::lambertian);
    EXPECT_FLOAT_EQ(m.base_color.x, 0.8f);
}

TEST(gltf, node_transforms_apply_to_positions_and_normals) {
    temp_dir dir;
    gltf_builder b;
    int pos = b.add_vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    int nrm = b.add_vec3({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    int idx = b.add_indices({0, 1, 2, 0, 2, 3});
    b.doc["meshes"] = {
        {{"primitives", {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}}}}}};
    // parent: translate (1, 2, 3); child: rotate 90 deg about +Y, scale (2, 1, 1)
    float s = std::sqrt(0.5f);
    b.doc["nodes"] = {{{"translation", {1, 2, 3}}, {"children", {1}}},
                      {{"mesh", 0}, {"rotation", {0, s, 0, s}}, {"scale", {2, 1, 1}}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    ASSERT_EQ(c.meshes.size(), 1u);
    const mesh& m = c.meshes[0];
    ASSERT_EQ(m.triangles.size(), 2u);
    // vertex 1 = (1, 0, 0): scaled to (2, 0, 0), rotated to (0, 0, -2), translated
    EXPECT_NEAR(m.positions[1].x, 1, 1e-6);
    EXPECT_NEAR(m.positions[1].y, 2, 1e-6);
    EXPECT_NEAR(m.positions[1].z, 1, 1e-6);
    // the normal +Z turns to +X (the scale along x does not bend it)
    EXPECT_NEAR(m.normals[0].x, 1, 1e-6);
    EXPECT_NEAR(m.normals[0].z, 0, 1e-6);
}

TEST(gltf, mirrored_node_keeps_the_front_face) {
    temp_dir dir;
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
    b.doc["nodes"] = {{{"mesh", 0}, {"scale", {-1, 1, 1}}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    const mesh& m = c.meshes[0];
    vec3 p0 = m.positions[m.triangles[0][0]], p1 = m.positions[m.triangles[0][1]],
         p2 = m.positions[m.triangles[0][2]];
    // the triangle faced +Z; mirroring x keeps it facing +Z
    EXPECT_GT(cross(p1 - p0, p2 - p0).z, 0);
}

TEST(gltf, materials_of_the_conventions_table) {
    temp_dir dir;
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    b.doc["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.4, 0.6, 1}}, {"metallicFactor", 0}}}},
        {{"pbrMetallicRoughness", {{"metallicFactor", 1}, {"roughnessFactor", 0}}}},
        {{"pbrMetallicRoughness", {{"metallicFactor", 1}, {"roughnessFactor", 0.5}}}},
        {{"extensions",
          {{"KHR_materials_transmission", {{"transmissionFactor", 1}}},
           {"KHR_materials_ior", {{"ior", 1.7}}},
           {"KHR_materials_dispersion", {{"dispersion", 0.5}}}}}}};
    json prims = json::array();
    for (int i = 0; i < 4; ++i) prims.push_back({{"attributes", {{"POSITION", pos}}}, {"material", i}});
    b.doc["meshes"] = {{{"primitives", prims}}};
    b.doc["nodes"] = {{{"mesh", 0}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    ASSERT_EQ(c.meshes.size(), 4u);
    auto mat = [&](int i) { return c.materials[size_t(c.meshes[size_t(i)].material)]; };
    EXPECT_EQ(mat(0).type, material_type::lambertian);
    EXPECT_FLOAT_EQ(mat(0).base_color.y, 0.4f);
    EXPECT_EQ(mat(1).type, material_type::mirror);
    EXPECT_EQ(mat(2).type, material_type::glossy);
    EXPECT_FLOAT_EQ(mat(2).alpha, 0.25f);
    EXPECT_EQ(mat(3).type, material_type::dielectric);
    EXPECT_FLOAT_EQ(mat(3).ior, 1.7f);
    EXPECT_FLOAT_EQ(mat(3).abbe, 40.0f);  // V = 20 / dispersion
}

TEST(gltf, camera_and_punctual_lights_are_placed_by_their_nodes) {
    temp_dir dir;
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
    b.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"] = {{"KHR_lights_punctual",
                            {{"lights",
                              {{{"type", "directional"}, {"intensity", 3}, {"color", {1, 0.5, 0.25}}},
                               {{"type", "point"}, {"intensity", 2}}}}}}};
    float s = std::sqrt(0.5f);
    b.doc["nodes"] = {
        {{"mesh", 0}},
        {{"camera", 0}, {"translation", {0, 0, 5}}, {"rotation", {0, s, 0, s}}},  // looks down -X
        {{"rotation", {-s, 0, 0, s}},
         {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},  // shines down
        {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}}};
    b.doc["scenes"] = {{{"nodes", {0, 1, 2, 3}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    ASSERT_EQ(c.cameras.size(), 1u);
    EXPECT_NEAR(c.cameras[0].position.z, 5, 1e-6);
    EXPECT_NEAR(c.cameras[0].forward.x, -1, 1e-6);
    EXPECT_NEAR(c.cameras[0].yfov, 0.5, 1e-6);
    ASSERT_EQ(c.lights.size(), 2u);
    EXPECT_EQ(c.lights[0].type, punctual_light::kind::directional);
    EXPECT_NEAR(c.lights[0].direction.y, -1, 1e-6);
    EXPECT_FLOAT_EQ(c.lights[0].intensity.y, 1.5f);
    EXPECT_EQ(c.lights[1].type, punctual_light::kind::point);
    EXPECT_NEAR(c.lights[1].position.y, 2, 1e-6);
}

TEST(gltf, base_colour_texture_is_decoded_from_srgb) {
    temp_dir dir;
    image png(2, 2, 3);
    for (float& v : png.data) v = 128.0f / 255.0f;
    write_png(dir.file("tex.png"), png, "test texture");
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    std::vector<float> uv = {0, 0, 1, 0, 0, 1};
    int tex = b.add_accessor(uv.data(), uv.size() * 4, 5126, "VEC2", 3);
    b.doc["images"] = {{{"uri", "tex.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0}}}}};
    b.doc["meshes"] = {
        {{"primitives", {{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", tex}}}, {"material", 0}}}}}};
    b.doc["nodes"] = {{{"mesh", 0}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    gltf_content c = load_gltf(b.write(dir.file("t.gltf")));
    ASSERT_EQ(c.textures.size(), 1u);
    EXPECT_NEAR(sample_texture(c.textures[0], {0.3f, 0.7f}).x, 0.21586, 1e-4);  // sRGB 128 -> linear
    EXPECT_EQ(c.meshes[0].uvs.size(), 3u);
}

TEST(gltf, bad_files_throw_naming_the_file) {
    temp_dir dir;
    std::ofstream(dir.file("garbage.glb")) << "not a glb at all";
    EXPECT_THROW(load_gltf(dir.file("garbage.glb")), error);
    gltf_builder b;
    int pos = b.add_vec3(triangle);
    std::vector<uint16_t> idx = {0, 1, 7};
    int bad = b.add_indices(idx);
    b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}, {"indices", bad}}}}}};
    b.doc["nodes"] = {{{"mesh", 0}}};
    b.doc["scenes"] = {{{"nodes", {0}}}};
    std::string path = b.write(dir.file("bad_index.gltf"));
    try {
        load_gltf(path);
        FAIL() << "no error";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
}

// --- the command line on bad input ---

using testing::run_iblab;
using testing::run_result;

void expect_clean_failure(std::vector<std::string> args, const std::string& names, const temp_dir& dir) {
    args.insert(args.end(), {"-q", "-o", dir.file("out/x.exr")});
    run_result r = run_iblab(args, dir);
    EXPECT_NE(r.status, 0) << shell_command_line(args);
    EXPECT_NE(r.err.find(names), std::string::npos) << "stderr: " << r.err;
    EXPECT_NE(r.err.find("iblab: error: "), std::string::npos) << r.err;
    // one line of error (warnings may come before it)
    size_t error_at = r.err.find("iblab: error: ");
    EXPECT_EQ(std::count(r.err.begin() + long(error_at), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out"))) << "the output folder was made for nothing";
}

TEST(bad_input, missing_scene_file) {
    temp_dir dir;
    expect_clean_failure({"render", dir.file("nope.json")}, dir.file("nope.json") + ": no such file", dir);
}

TEST(bad_input, card_with_an_unknown_key) {
    temp_dir dir;
    std::ofstream(dir.file("card.json")) << R"({"gltf": "x.glb", "colour": 1})";
    expect_clean_failure({"render", dir.file("card.json")}, "unknown key 'colour'", dir);
}

TEST(bad_input, card_that_is_not_json) {
    temp_dir dir;
    std::ofstream(dir.file("card.json")) << "{ not json";
    expect_clean_failure({"render", dir.file("card.json")}, dir.file("card.json") + ": not a scene card",
                         dir);
}

TEST(bad_input, gltf_without_env) {
    temp_dir dir;
    expect_clean_failure({"render", std::string(IBLAB_SCENES) + "/default.glb"}, "needs --env", dir);
}

TEST(bad_input, environment_with_a_nan_texel) {
    temp_dir dir;
    image env(8, 4, 3);
    env.at(5, 2, 1) = NAN;
    write_exr(dir.file("nan.exr"), {{"", &env}});
    expect_clean_failure({"render", std::string(IBLAB_SCENES) + "/default.glb", "--env", dir.file("nan.exr")},
                         dir.file("nan.exr") + ": texel (5, 2) channel G is NaN", dir);
}

// The bytes of a file, and the offset of the 4-byte size of the EXR header attribute `name`.
std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
void set_exr_attribute_size(const std::string& path, const std::string& name, const std::string& type,
                            int32_t size, size_t nth = 0) {
    std::string bytes = file_bytes(path), key = name + '\0' + type + '\0';
    size_t at = bytes.find(key);
    for (size_t i = 0; i < nth && at != std::string::npos; ++i) at = bytes.find(key, at + 1);
    ASSERT_NE(at, std::string::npos) << name << " #" << nth;
    std::memcpy(bytes.data() + at + key.size(), &size, 4);
    std::ofstream(path, std::ios::binary) << bytes;
}

// OpenEXR's C++ library allocates what an attribute declares before reading it: a file of a few
// hundred bytes declaring 1 GB is refused before it gets there, in the first header of the file and
// in the second part of a multi-part file; a good multi-part file is read.
TEST(bad_input, exr_attribute_larger_than_the_file) {
    temp_dir dir;
    image env(8, 4, 3);
    env.at(1, 1, 0) = 2;
    write_exr(dir.file("a.exr"), {{"", &env}});
    ASSERT_EQ(read_image(dir.file("a.exr")).at(1, 1, 0), 2);
    set_exr_attribute_size(dir.file("a.exr"), "compression", "compression", 1 << 30);
    try {
        read_image(dir.file("a.exr"));
        FAIL() << "read";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find(dir.file("a.exr") + ": its OpenEXR header is invalid (Attribute "
                                                                 "'compression': Invalid size 1073741824"),
                  std::string::npos)
            << e.what();
    }
    expect_clean_failure({"render", std::string(IBLAB_SCENES) + "/default.glb", "--env", dir.file("a.exr")},
                         "Invalid size 1073741824", dir);

    // two parts, each with its own header: the first is read
    std::string multi = dir.file("two.exr");
    {
        Imf::Header headers[2] = {Imf::Header(8, 4),
                                  Imf::Header(Imath::Box2i({0, 0}, {7, 3}), Imath::Box2i({0, 0}, {1, 1}))};
        const char* names[2] = {"first", "second"};
        for (int p = 0; p < 2; ++p) {
            headers[p].setName(names[p]);
            headers[p].setType(Imf::SCANLINEIMAGE);
        }
        for (const char* c : {"R", "G", "B"}) headers[0].channels().insert(c, Imf::Channel(Imf::FLOAT));
        headers[1].channels().insert("Y", Imf::Channel(Imf::HALF));
        Imf::MultiPartOutputFile out(multi.c_str(), headers, 2);
        Imf::FrameBuffer first, second;
        for (int c = 0; c < 3; ++c)
            first.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, (char*)(env.data.data() + c),
                                                              3 * sizeof(float), 3 * sizeof(float) * 8));
        std::vector<Imath::half> small(4, Imath::half(0.5f));
        second.insert(
            "Y", Imf::Slice(Imf::HALF, (char*)small.data(), sizeof(Imath::half), 2 * sizeof(Imath::half)));
        Imf::OutputPart part0(out, 0), part1(out, 1);
        part0.setFrameBuffer(first);
        part0.writePixels(4);
        part1.setFrameBuffer(second);
        part1.writePixels(2);
    }
    EXPECT_EQ(read_image(multi).at(1, 1, 0), 2);
    set_exr_attribute_size(multi, "compression", "compression", 1 << 30, 1);  // the second part's
    try {
        read_image(multi);
        FAIL() << "read";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("Invalid size 1073741824"), std::string::npos) << e.what();
    }
}

// read_image reads in bands of about 1 MB: an image of several bands, scanline and tiled (bands of
// whole rows of tiles, the last one short), comes back texel for texel; a PNG named .exr is read by
// its bytes.
TEST(image, bands_of_scanlines_and_of_tiles_read_back_exactly) {
    temp_dir dir;
    auto value = [](int x, int y, int c) { return float((x * 7 + y * 13 + c) % 61) / 4; };  // exact in half
    image wide(4096, 100, 3);  // 48 KB a row: five bands, the last short
    for (int y = 0; y < wide.height; ++y)
        for (int x = 0; x < wide.width; ++x)
            for (int c = 0; c < 3; ++c) wide.at(x, y, c) = value(x, y, c);
    write_exr(dir.file("wide.exr"), {{"", &wide}});
    EXPECT_EQ(read_image(dir.file("wide.exr")).data, wide.data);

    image tiled(8192, 50, 3);  // 48 KB a row of halves: bands of 16 rows (one row of tiles), the last of 2
    for (int y = 0; y < tiled.height; ++y)
        for (int x = 0; x < tiled.width; ++x)
            for (int c = 0; c < 3; ++c) tiled.at(x, y, c) = value(x, y, c);
    {
        Imf::Header header(tiled.width, tiled.height);
        for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::HALF));
        header.setTileDescription(Imf::TileDescription(16, 16, Imf::ONE_LEVEL));
        Imf::TiledOutputFile out(dir.file("tiled.exr").c_str(), header);
        std::vector<Imath::half> halves(tiled.data.begin(), tiled.data.end());
        Imf::FrameBuffer frame;
        for (int c = 0; c < 3; ++c)
            frame.insert(std::string(1, "RGB"[c]),
                         Imf::Slice(Imf::HALF, (char*)(halves.data() + c), 3 * sizeof(Imath::half),
                                    3 * sizeof(Imath::half) * size_t(tiled.width)));
        out.setFrameBuffer(frame);
        out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
    }
    image_file_info info;
    image back = read_image(dir.file("tiled.exr"), &info);
    EXPECT_TRUE(info.floating_point);
    EXPECT_EQ(info.bits_per_sample, 16);
    EXPECT_EQ(back.data, tiled.data);

    image small(5, 3, 3);
    small.at(4, 2, 1) = 1;
    write_png(dir.file("png.exr"), small, "a PNG under another name");
    image png = read_image(dir.file("png.exr"), &info);
    EXPECT_FALSE(info.floating_point);
    EXPECT_EQ(png.at(4, 2, 1), 1);
    EXPECT_EQ(png.at(3, 2, 1), 0);
}

// An EXR's channels come back in the order OpenImageIO gives them (the file stores them by name):
// by layer, the beauty's first; in a layer R, G, B, Y, A, Z and their long names first, then the
// rest by name. An integer (UINT) channel is mapped to [0, 1] as OpenImageIO maps it.
TEST(image, exr_channels_in_openimageio_order_integers_mapped_to_unit) {
    temp_dir dir;
    const std::vector<std::string> stored = {"A",     "B",         "G",         "R",         "Z",
                                             "u",     "diffuse.B", "diffuse.G", "diffuse.R", "diffuse.x",
                                             "a.Red", "a.Alpha",   "n.Y"};
    Imf::Header header(2, 1);
    for (const std::string& name : stored)
        header.channels().insert(name, Imf::Channel(name == "u" ? Imf::UINT : Imf::FLOAT));
    std::vector<float> values(stored.size() * 2);
    const uint32_t integers[2] = {4294967295u, 1u << 31};
    Imf::FrameBuffer frame;
    for (size_t c = 0; c < stored.size(); ++c) {
        values[c] = float(c), values[stored.size() + c] = float(c) + 0.5f;
        frame.insert(stored[c], stored[c] == "u" ? Imf::Slice(Imf::UINT, (char*)integers, sizeof(uint32_t), 0)
                                                 : Imf::Slice(Imf::FLOAT, (char*)(values.data() + c),
                                                              stored.size() * sizeof(float), 0));
    }
    {
        Imf::OutputFile out(dir.file("order.exr").c_str(), header);
        out.setFrameBuffer(frame);
        out.writePixels(1);
    }
    image_file_info info;
    image back = read_image(dir.file("order.exr"), &info);
    const std::vector<std::string> expected = {"R",         "G",         "B",       "A",         "Z",
                                               "u",         "a.Red",     "a.Alpha", "diffuse.R", "diffuse.G",
                                               "diffuse.B", "diffuse.x", "n.Y"};
    EXPECT_EQ(info.channel_names, expected);
    EXPECT_TRUE(info.floating_point);
    EXPECT_EQ(info.bits_per_sample, 32);
    EXPECT_EQ(info.colour_space, "Linear");
    ASSERT_EQ(back.channels, int(expected.size()));
    for (size_t c = 0; c < expected.size(); ++c) {
        if (expected[c] == "u") continue;
        size_t in_file = size_t(std::find(stored.begin(), stored.end(), expected[c]) - stored.begin());
        EXPECT_EQ(back.at(0, 0, int(c)), float(in_file)) << expected[c];
        EXPECT_EQ(back.at(1, 0, int(c)), float(in_file) + 0.5f) << expected[c];
    }
    EXPECT_EQ(back.at(0, 0, 5), 1.0f);
    EXPECT_FLOAT_EQ(back.at(1, 0, 5), 0.5f);
}

// write_png rounds as OpenImageIO did: v * 255 rounded half up, clamped to [0, 255]; the file reads
// back (through OpenImageIO) as those bytes over 255.
TEST(image, png_bytes_are_rounded_and_clamped) {
    temp_dir dir;
    const float values[] = {-1, 0, 0.4f / 255, 0.6f / 255, 127.49f / 255, 127.51f / 255, 1, 2, 254.5f / 255};
    const int bytes[] = {0, 0, 0, 1, 127, 128, 255, 255, 255};
    image rgb(3, 3, 3);
    for (int i = 0; i < 9; ++i)
        for (int c = 0; c < 3; ++c) rgb.data[size_t(i) * 3 + size_t(c)] = values[i];
    write_png(dir.file("r.png"), rgb, "rounding");
    image_file_info info;
    image back = read_image(dir.file("r.png"), &info);
    EXPECT_FALSE(info.floating_point);
    EXPECT_EQ(info.bits_per_sample, 8);
    ASSERT_EQ(back.data.size(), rgb.data.size());
    for (int i = 0; i < 9; ++i) EXPECT_FLOAT_EQ(back.data[size_t(i) * 3], float(bytes[i]) / 255) << values[i];
}

// IBLAB_MEMORY_LIMIT_MB lowers the limit below the machine's memory (a shared node's share), and a
// value that is not a number of MiB is refused, naming the variable.
TEST(bad_input, memory_limit_from_the_environment) {
    temp_dir dir;
    image env(1024, 512, 3);  // 6 MiB of floats, 12 with the reading's copy, 13 with OpenEXR's buffers
    write_exr(dir.file("map.exr"), {{"", &env}});
    struct restore {
        ~restore() { unsetenv("IBLAB_MEMORY_LIMIT_MB"); }
    } restored;
    setenv("IBLAB_MEMORY_LIMIT_MB", "8", 1);
    try {
        read_image(dir.file("map.exr"));
        FAIL() << "read under 8 MiB";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "would need 13 MiB of memory, more than IBLAB_MEMORY_LIMIT_MB's 8 MiB"),
                  std::string::npos)
            << e.what();
    }
    setenv("IBLAB_MEMORY_LIMIT_MB", "64", 1);
    EXPECT_EQ(read_image(dir.file("map.exr")).width, 1024);
    setenv("IBLAB_MEMORY_LIMIT_MB", "lots", 1);
    try {
        read_image(dir.file("map.exr"));
        FAIL() << "read with a limit of 'lots'";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("IBLAB_MEMORY_LIMIT_MB: must be a number of MiB"),
                  std::string::npos)
            << e.what();
    }
}

TEST(bad_input, garbage_glb) {
    temp_dir dir;
    std::ofstream(dir.file("bad.glb")) << "garbage";
    expect_clean_failure(
        {"render", dir.file("bad.glb"), "--env", std::string(IBLAB_SCENES) + "/env/courtyard.exr"},
        dir.file("bad.glb"), dir);
}

TEST(bad_input, unknown_layer) {
    temp_dir dir;
    expect_clean_failure({"render", std::string(IBLAB_SCENES) + "/default.json", "--aov", "albedo,shadows"},
                         "unknown value 'shadows'", dir);
}

TEST(cli, render_writes_image_json_and_preview) {
    temp_dir dir;
    run_result r = run_iblab({"render", std::string(IBLAB_SCENES) + "/default.json", "--spp", "2", "--width",
                              "32", "--height", "24", "-q", "--aov", "ao,depth", "-o", dir.file("r.exr")},
                             dir);
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir.file("r.png")));
    image exr = read_image(dir.file("r.exr"));
    EXPECT_EQ(exr.channels, 5);  // R, G, B, ao.Y, depth.Y
    std::ifstream in(dir.file("r.exr.json"));
    json info = json::parse(in);
    EXPECT_EQ(info["spp"], 2);
    EXPECT_GT(info["rays_per_second"].get<double>(), 0);
    for (const char* key : {"scene", "options", "seed", "seconds", "rays", "version"})
        EXPECT_TRUE(info.contains(key)) << key;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()),
              4);  // + stderr.txt: no temp files
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

TEST(texture, uv_origin_is_the_top_left_of_the_image) {
    // glTF: uv (0, 0) is the first pixel of the image's first (top) row
    texture tex;
    tex.width = tex.height = 2;
    tex.texels = {
        {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};  // top-left, top-right, bottom-left, bottom-right
    tex.wrap_s = tex.wrap_t = texture::wrap::clamp;
    EXPECT_FLOAT_EQ(sample_texture(tex, {0.25f, 0.25f}).x, 1);
    EXPECT_FLOAT_EQ(sample_texture(tex, {0.75f, 0.25f}).y, 1);
    EXPECT_FLOAT_EQ(sample_texture(tex, {0.25f, 0.75f}).z, 1);
    // halfway between texel centres: the bilinear mean
    EXPECT_FLOAT_EQ(sample_texture(tex, {0.5f, 0.25f}).x, 0.5f);
    tex.wrap_s = texture::wrap::repeat;
    EXPECT_FLOAT_EQ(sample_texture(tex, {1.25f, 0.25f}).x, 1);
}

}  // namespace
}  // namespace iblab
