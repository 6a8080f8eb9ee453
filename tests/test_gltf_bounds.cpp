// The glTF bounds table and the spec's rules between fields (scene/gltf_bounds.h), on small JSON
// documents in memory: each kind of bound accepted at its edge and refused just past it, the
// wording of a message, a "should" that warns, the node hierarchy; and the loader's data checks
// that the JSON cannot hold (the primitive restart value) and its walk of a deep hierarchy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/error.h"
#include "scene/gltf_bounds.h"
#include "scene/scene.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

using json = nlohmann::json;

// A triangle: POSITION and uint16 indices in one buffer, one node, one scene.
json triangle() {
    return json::parse(R"({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3},
            {"bufferView": 1, "componentType": 5123, "type": "SCALAR", "count": 3}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "buffers": [{"byteLength": 44}]
    })");
}

// Every field the table has a row for, each within its bounds.
json every_field() {
    return json::parse(R"({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                           "KHR_materials_dispersion", "KHR_materials_volume", "KHR_materials_specular"],
        "extensionsRequired": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 2, "range": 10,
             "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.7}}]}},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"children": [1, 2], "translation": [1, 2, 3], "rotation": [0, 0, 0, 1], "scale": [1, 2, 1]},
            {"mesh": 0, "skin": 0, "matrix": [2, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 5, 6, 7, 1]},
            {"camera": 0, "extensions": {"KHR_lights_punctual": {"light": 0}}}],
        "skins": [{"joints": [1]}],
        "cameras": [
            {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}},
            {"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "zfar": 10, "znear": 0}}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0,
            "mode": 4, "targets": [{"POSITION": 0}]}]}],
        "materials": [{
            "pbrMetallicRoughness": {
                "baseColorFactor": [1, 0.5, 0, 1], "metallicFactor": 0, "roughnessFactor": 0.5,
                "baseColorTexture": {"index": 0, "texCoord": 0},
                "metallicRoughnessTexture": {"index": 0, "texCoord": 0}},
            "normalTexture": {"index": 0, "texCoord": 0},
            "occlusionTexture": {"index": 0, "texCoord": 0},
            "emissiveTexture": {"index": 0, "texCoord": 0},
            "emissiveFactor": [0, 0, 0], "alphaMode": "MASK", "alphaCutoff": 0.5,
            "extensions": {
                "KHR_materials_transmission": {"transmissionFactor": 1},
                "KHR_materials_ior": {"ior": 1.5},
                "KHR_materials_dispersion": {"dispersion": 0.1},
                "KHR_materials_volume": {"thicknessFactor": 0, "attenuationDistance": 1},
                "KHR_materials_specular": {"specularFactor": 0}}}],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33071}],
        "images": [{"uri": "texture.png"}, {"bufferView": 3, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "type": "VEC3", "count": 3},
            {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "type": "VEC3", "count": 3},
            {"bufferView": 1, "componentType": 5123, "normalized": true, "type": "VEC2", "count": 3},
            {"bufferView": 2, "componentType": 5121, "type": "SCALAR", "count": 3},
            {"componentType": 5126, "type": "MAT4", "count": 1, "sparse": {"count": 1,
             "indices": {"bufferView": 2, "componentType": 5121}, "values": {"bufferView": 3}}}],
        "bufferViews": [
            {"buffer": 0, "byteLength": 72, "byteStride": 24},
            {"buffer": 0, "byteOffset": 72, "byteLength": 12},
            {"buffer": 0, "byteOffset": 84, "byteLength": 3},
            {"buffer": 0, "byteOffset": 88, "byteLength": 16}],
        "buffers": [{"byteLength": 104, "uri": "data.bin"}]
    })");
}

// What check_gltf_bounds says of doc: "" when it passes, else its one line.
std::string refusal(const json& doc) {
    try {
        check_gltf_bounds("t.gltf", doc);
        return "";
    } catch (const error& e) {
        return e.what();
    }
}

// The warnings check_gltf_bounds prints for doc (which it must accept).
std::string warnings(const json& doc) {
    ::testing::internal::CaptureStderr();
    std::string refused = refusal(doc);
    std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(refused, "");
    return err;
}

// doc with one field set (a JSON pointer: "/cameras/0/perspective/yfov").
json with(json doc, const std::string& pointer, const json& value) {
    doc[json::json_pointer(pointer)] = value;
    return doc;
}
json without(json doc, const std::string& pointer) {
    json::json_pointer p(pointer);
    doc[p.parent_pointer()].erase(p.back());
    return doc;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// Misses: a rule whose path pattern has a typo and so never applies; a rule that refuses a
// value inside its bounds.
TEST(gltf_bounds, every_rule_reaches_a_field_of_a_valid_document_and_passes_it) {
    json doc = every_field();
    for (const gltf_rule& rule : gltf_rules())
        EXPECT_FALSE(gltf_fields(doc, rule.path).empty()) << rule.path << " matches nothing";
    EXPECT_EQ(warnings(doc), "");
    EXPECT_EQ(warnings(triangle()), "");
}

TEST(gltf_bounds, path_patterns_name_every_element_and_member) {
    json doc = every_field();
    EXPECT_EQ(gltf_fields(doc, "nodes[*].children[*]"),
              (std::vector<std::string>{"nodes[0].children[0]", "nodes[0].children[1]"}));
    EXPECT_EQ(gltf_fields(doc, "meshes[*].primitives[*].attributes.*"),
              (std::vector<std::string>{"meshes[0].primitives[0].attributes.NORMAL",
                                        "meshes[0].primitives[0].attributes.POSITION",
                                        "meshes[0].primitives[0].attributes.TEXCOORD_0"}));
    EXPECT_EQ(gltf_fields(doc, "meshes[*].primitives[*].attributes.TEXCOORD_0"),
              (std::vector<std::string>{"meshes[0].primitives[0].attributes.TEXCOORD_0"}));
    EXPECT_EQ(gltf_fields(doc, "scene"), (std::vector<std::string>{"scene"}));
    EXPECT_TRUE(gltf_fields(doc, "cameras[*].perspective.aspectRatio").empty());
}

// Misses: a message without the file, the JSON path, the value or the bound.
TEST(gltf_bounds, a_message_names_the_file_the_path_the_value_and_the_bound) {
    json doc =
        with(triangle(), "/cameras", json::parse(R"([{"type": "perspective", "perspective": {"yfov": 0}}])"));
    EXPECT_EQ(refusal(doc), "t.gltf: cameras[0].perspective.yfov = 0: must be greater than 0");
    EXPECT_EQ(refusal(with(triangle(), "/nodes/0/mesh", 5)),
              "t.gltf: nodes[0].mesh = 5: must be the index of one of the 1 meshes");
    EXPECT_EQ(refusal(without(triangle(), "/accessors/0/count")),
              "t.gltf: accessors[0].count: must be given");
}

// Misses: an exclusive minimum checked as inclusive, or an inclusive one as exclusive.
TEST(gltf_bounds, exclusive_minimum_refuses_its_bound_and_inclusive_accepts_it) {
    json camera = json::parse(R"([{"type": "perspective", "perspective": {"yfov": 0.5}}])");
    json doc = with(triangle(), "/cameras", camera);
    // the smallest normal double: a denormal would read as 0 in a process that has set the CPU's
    // denormals-are-zero flag (Embree does)
    const double tiny = std::numeric_limits<double>::min();
    EXPECT_EQ(refusal(with(doc, "/cameras/0/perspective/yfov", tiny)), "");
    EXPECT_TRUE(contains(refusal(with(doc, "/cameras/0/perspective/yfov", 0.0)), "must be greater than 0"));
    EXPECT_TRUE(contains(refusal(with(doc, "/cameras/0/perspective/yfov", -tiny)), "must be greater than 0"));

    json volume =
        with(triangle(), "/materials", json::parse(R"([{"extensions": {"KHR_materials_volume": {}}}])"));
    const std::string thickness = "/materials/0/extensions/KHR_materials_volume/thicknessFactor";
    const std::string distance = "/materials/0/extensions/KHR_materials_volume/attenuationDistance";
    EXPECT_EQ(refusal(with(volume, thickness, 0)), "");
    EXPECT_TRUE(contains(refusal(with(volume, thickness, -tiny)),
                         "thicknessFactor = -2.2250738585072014e-308: must be at least 0"));
    EXPECT_TRUE(contains(refusal(with(volume, distance, 0)), "must be greater than 0"));
    EXPECT_EQ(refusal(with(volume, distance, tiny)), "");

    EXPECT_EQ(refusal(with(triangle(), "/accessors/0/count", 1)), "");
    EXPECT_TRUE(contains(refusal(with(triangle(), "/accessors/0/count", 0)),
                         "accessors[0].count = 0: must be at least 1"));
}

// Misses: a maximum off by one way or the other, or yfov's pi let through.
TEST(gltf_bounds, maximum_accepts_its_bound_and_exclusive_maximum_refuses_it) {
    json pbr = with(triangle(), "/materials", json::parse(R"([{"pbrMetallicRoughness": {}}])"));
    const std::string roughness = "/materials/0/pbrMetallicRoughness/roughnessFactor";
    EXPECT_EQ(refusal(with(pbr, roughness, 1)), "");
    EXPECT_TRUE(contains(refusal(with(pbr, roughness, std::nextafter(1.0, 2.0))), "must be at most 1"));

    json camera = json::parse(R"([{"type": "perspective", "perspective": {"yfov": 0.5}}])");
    json doc = with(triangle(), "/cameras", camera);
    const double pi = std::numbers::pi;
    EXPECT_EQ(refusal(with(doc, "/cameras/0/perspective/yfov", std::nextafter(pi, 0.0))), "");
    std::string at_pi = refusal(with(doc, "/cameras/0/perspective/yfov", pi));
    EXPECT_TRUE(contains(at_pi, "cameras[0].perspective.yfov = 3.14")) << at_pi;
    EXPECT_TRUE(contains(at_pi, "must be less than 3.14")) << at_pi;
    EXPECT_TRUE(contains(at_pi, "pinhole")) << at_pi;

    json spot = with(triangle(), "/extensions",
                     json::parse(R"({"KHR_lights_punctual": {"lights": [{"type": "spot", "spot": {}}]}})"));
    const std::string inner = "/extensions/KHR_lights_punctual/lights/0/spot/innerConeAngle";
    const std::string outer = "/extensions/KHR_lights_punctual/lights/0/spot/outerConeAngle";
    EXPECT_EQ(refusal(with(spot, outer, pi / 2)), "");
    EXPECT_TRUE(contains(refusal(with(spot, outer, std::nextafter(pi / 2, 2.0))), "must be at most"));
    EXPECT_TRUE(contains(refusal(with(with(spot, outer, pi / 2), inner, pi / 2)), "must be less than 1.57"));
}

// Misses: KHR_materials_ior's "0, or at least 1" read as either bound alone.
TEST(gltf_bounds, ior_is_zero_or_at_least_one) {
    json doc = with(triangle(), "/materials", json::parse(R"([{"extensions": {"KHR_materials_ior": {}}}])"));
    const std::string ior = "/materials/0/extensions/KHR_materials_ior/ior";
    EXPECT_EQ(refusal(with(doc, ior, 0)), "");
    EXPECT_EQ(refusal(with(doc, ior, 1)), "");
    EXPECT_EQ(refusal(with(doc, ior, 2.4)), "");
    EXPECT_EQ(refusal(with(doc, ior, std::nextafter(1.0, 0.0))),
              "t.gltf: materials[0].extensions.KHR_materials_ior.ior = 0.9999999999999999: must be 0 or at "
              "least 1");
    EXPECT_TRUE(contains(refusal(with(doc, ior, -1.5)), "must be 0 or at least 1"));
}

// Misses: an enum that lets another value through, or refuses one of its own.
TEST(gltf_bounds, enums_accept_their_values_and_nothing_else) {
    for (int mode = 0; mode <= 6; ++mode) {
        json doc = with(triangle(), "/meshes/0/primitives/0/mode", mode);
        // 3 indices make a triangle, a strip, a fan, points, a line strip or loop; LINES need 2n
        if (mode != 1) {
            EXPECT_EQ(refusal(doc), "") << "mode " << mode;
        }
    }
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/meshes/0/primitives/0/mode", 7)), "must be one of 0 (POINTS)"));
    json material = with(triangle(), "/materials", json::parse(R"([{"alphaMode": "MASK"}])"));
    EXPECT_EQ(refusal(material), "");
    EXPECT_EQ(refusal(with(material, "/materials/0/alphaMode", "mask")),
              R"(t.gltf: materials[0].alphaMode = "mask": must be one of "OPAQUE", "MASK", "BLEND")");
    std::string type = refusal(with(triangle(), "/accessors/1/componentType", 5124));
    EXPECT_TRUE(contains(type, "accessors[1].componentType = 5124: must be one of 5120 (BYTE)")) << type;
    EXPECT_TRUE(contains(type, "5126 (FLOAT)")) << type;
    json sampler = with(triangle(), "/samplers", json::parse(R"([{"wrapS": 33648}])"));
    EXPECT_EQ(refusal(sampler), "");
    EXPECT_TRUE(contains(refusal(with(sampler, "/samplers/0/wrapS", 33649)), "samplers[0].wrapS = 33649"));
}

// Misses: an array length checked as at least (or at most) instead of exactly, an empty array
// or object let through.
TEST(gltf_bounds, array_lengths_are_held_at_both_ends) {
    json pbr = with(triangle(), "/materials", json::parse(R"([{"pbrMetallicRoughness": {}}])"));
    const std::string factor = "/materials/0/pbrMetallicRoughness/baseColorFactor";
    EXPECT_EQ(refusal(with(pbr, factor, {1, 1, 1, 1})), "");
    EXPECT_TRUE(
        contains(refusal(with(pbr, factor, {1, 1, 1})), "baseColorFactor = [1,1,1]: must have 4 elements"));
    EXPECT_TRUE(contains(refusal(with(pbr, factor, {1, 1, 1, 1, 1})), "must have 4 elements"));
    EXPECT_TRUE(
        contains(refusal(with(pbr, factor, {1, 1, 2, 1})), "baseColorFactor[2] = 2: must be at most 1"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/nodes/0/children", json::array())),
                         "nodes[0].children = []: must not be empty"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/meshes/0/primitives/0/attributes", json::object())),
                         "attributes = {}: must not be empty"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/nodes/0/matrix", std::vector<double>(15, 0.0))),
                         "must have 16 elements"));
}

// Misses: an index compared with <= instead of <, a negative index let through, an index into
// the wrong array.
TEST(gltf_bounds, indices_point_into_their_arrays) {
    json doc = triangle();
    EXPECT_TRUE(contains(refusal(with(doc, "/meshes/0/primitives/0/indices", 2)),
                         "indices = 2: must be the index of one of the 2 accessors"));
    EXPECT_TRUE(contains(refusal(with(doc, "/nodes/0/mesh", -1)), "nodes[0].mesh = -1: must be the index"));
    EXPECT_TRUE(
        contains(refusal(with(doc, "/nodes/0/camera", 0)),
                 "nodes[0].camera = 0: must be the index of one of the cameras, and the file has none"));
    EXPECT_TRUE(contains(refusal(with(doc, "/bufferViews/1/buffer", 1)), "bufferViews[1].buffer = 1"));
    json lights = with(
        doc, "/extensions",
        json::parse(R"({"KHR_lights_punctual": {"lights": [{"type": "point"}, {"type": "directional"}]}})"));
    EXPECT_EQ(refusal(with(lights, "/nodes/0/extensions/KHR_lights_punctual/light", 1)), "");
    EXPECT_TRUE(contains(refusal(with(lights, "/nodes/0/extensions/KHR_lights_punctual/light", 2)),
                         "light = 2: must be the index of one of the 2 lights"));
    EXPECT_TRUE(
        contains(refusal(with(doc, "/scene", 1)), "scene = 1: must be the index of one of the 1 scenes"));
}

// Misses: an integer with a fraction let through, or glTF's 3.0 for 3 refused; a multipleOf or
// a uniqueItems not checked.
TEST(gltf_bounds, types_multiples_and_unique_items) {
    EXPECT_EQ(refusal(with(triangle(), "/accessors/0/count", 3.0)), "");
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/accessors/0/count", 3.5)), "count = 3.5: must be an integer"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/accessors/0/type", 3)), "type = 3: must be a string"));
    EXPECT_EQ(refusal(with(triangle(), "/bufferViews/0/byteStride", 12)), "");
    json wide = with(with(triangle(), "/bufferViews/0/byteLength", 516), "/buffers/0/byteLength", 600);
    EXPECT_EQ(refusal(with(wide, "/bufferViews/0/byteStride", 252)), "");  // 252 + 252 + 12 bytes
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/bufferViews/0/byteStride", 14)), "must be a multiple of 4"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/bufferViews/0/byteStride", 256)), "must be at most 252"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/bufferViews/0/byteStride", 0)), "must be at least 4"));
    EXPECT_TRUE(contains(refusal(with(triangle(), "/scenes/0/nodes", {0, 0})),
                         "scenes[0].nodes[1] = 0: must not repeat scenes[0].nodes[0]"));
}

// Misses: a "should" that refuses, or a rounded quaternion that warns.
TEST(gltf_bounds, a_rotation_of_another_length_warns_and_passes) {
    std::string err = warnings(with(triangle(), "/nodes/0/rotation", {0, 0, 0, 0.5}));
    EXPECT_TRUE(
        contains(err, "warning: t.gltf: nodes[0].rotation = [0,0,0,0.5]: should be of unit length, not 0.5"))
        << err;
    EXPECT_EQ(warnings(with(triangle(), "/nodes/0/rotation", {0, 0.7071, 0, 0.7071})), "");
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/nodes/0/rotation", {0, 0, 0, 1.5})), "must be at most 1"));
}

json with_hierarchy(const json& nodes, const json& roots) {
    json doc = triangle();
    doc["nodes"] = nodes;
    doc["scenes"][0]["nodes"] = roots;
    return doc;
}

// Misses: a node with two parents (drawn twice), a cycle (an endless walk), a scene root that
// is someone's child.
TEST(gltf_bounds, the_node_hierarchy_is_a_set_of_trees) {
    EXPECT_EQ(refusal(with_hierarchy(json::parse(R"([{"children": [1, 2]}, {"mesh": 0}, {}])"), {0})), "");
    EXPECT_EQ(
        refusal(
            with_hierarchy(json::parse(R"([{"children": [2]}, {"children": [2]}, {"mesh": 0}])"), {0, 1})),
        "t.gltf: nodes[1].children[0] = 2: node 2 is already a child of node 0, and a node has at most one "
        "parent");
    EXPECT_EQ(
        refusal(with_hierarchy(json::parse(R"([{"mesh": 0}, {"children": [2]}, {"children": [1]}])"), {0})),
        "t.gltf: nodes[2].children[0] = 1: makes a cycle of children, 1 > 2 > 1; the node hierarchy must be "
        "trees");
    EXPECT_TRUE(
        contains(refusal(with_hierarchy(json::parse(R"([{"mesh": 0, "children": [0]}, {}, {}])"), {0})),
                 "nodes[0].children[0] = 0: makes the node its own child, a cycle"));
    EXPECT_EQ(
        refusal(with_hierarchy(json::parse(R"([{"children": [1]}, {"mesh": 0}, {}])"), {0, 1})),
        "t.gltf: scenes[0].nodes[1] = 1: node 1 is a child of node 0, and a scene lists only root nodes");
}

// Misses: a node matrix used as is when glTF forbids it (a projection, a shear), TRS beside
// a matrix, a sibling a field needs.
TEST(gltf_bounds, siblings_and_matrices) {
    json m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    EXPECT_EQ(refusal(with(triangle(), "/nodes/0/matrix", m)), "");
    EXPECT_TRUE(contains(refusal(with(with(triangle(), "/nodes/0/matrix", m), "/nodes/0/scale", {1, 1, 1})),
                         "nodes[0].scale = [1,1,1]: must not be given with matrix"));
    m[3] = 0.5;
    EXPECT_TRUE(contains(refusal(with(triangle(), "/nodes/0/matrix", m)), "its last row is 0.5, 0, 0, 1"));
    m[3] = 0, m[4] = 0.5;  // column 1 leans along x
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/nodes/0/matrix", m)), "columns 0 and 1 are not perpendicular"));
    json material = with(triangle(), "/materials", json::parse(R"([{"alphaCutoff": 0.5}])"));
    EXPECT_TRUE(
        contains(refusal(material), "materials[0].alphaCutoff = 0.5: must be given only with alphaMode"));
    EXPECT_EQ(refusal(with(material, "/materials/0/alphaMode", "MASK")), "");
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/cameras", json::parse(R"([{"type": "perspective"}])"))),
                 R"(cameras[0].type = "perspective": the camera must then have cameras[0].perspective)"));
    json required = with(triangle(), "/extensionsRequired", {"KHR_materials_ior"});
    EXPECT_TRUE(contains(refusal(required), "must also be listed in extensionsUsed"));
    EXPECT_EQ(refusal(with(required, "/extensionsUsed", {"KHR_materials_ior"})), "");
}

// Misses: an attribute or the indices read in a format glTF does not allow for them.
TEST(gltf_bounds, attributes_and_indices_have_their_formats) {
    std::string vec2 = refusal(with(triangle(), "/accessors/0/type", "VEC2"));
    EXPECT_EQ(
        vec2,
        "t.gltf: meshes[0].primitives[0].attributes.POSITION = 0: must be an accessor of VEC3 FLOAT, and "
        "accessors[0] is VEC2 FLOAT");
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/accessors/1/componentType", 5126)), "indices = 1: must be an"));
    EXPECT_TRUE(
        contains(refusal(with(triangle(), "/accessors/1/normalized", true)), "indices = 1: must be an"));
    // TEXCOORD_0 as unsigned bytes (a view of its own after the indices'): only normalized
    json uv = with(triangle(), "/buffers/0/byteLength", 56);
    uv["accessors"].push_back({{"bufferView", 2}, {"componentType", 5121}, {"type", "VEC2"}, {"count", 3}});
    uv["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 6}});
    uv["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
    EXPECT_TRUE(contains(refusal(uv),
                         "attributes.TEXCOORD_0 = 2: must be an accessor of VEC2 FLOAT, normalized "
                         "VEC2 UNSIGNED_BYTE or normalized VEC2 UNSIGNED_SHORT"));
    json normalized = with(uv, "/accessors/2/normalized", true);
    EXPECT_TRUE(contains(refusal(normalized), "accessors[2] packs elements of 2 bytes without a byteStride"));
    EXPECT_EQ(
        refusal(with(with(normalized, "/bufferViews/2/byteStride", 4), "/bufferViews/2/byteLength", 10)), "");
    // an accessor no primitive reads: normalized floats are refused all the same
    json spare = triangle();
    spare["accessors"].push_back(
        {{"componentType", 5126}, {"type", "SCALAR"}, {"count", 1}, {"normalized", true}});
    EXPECT_EQ(refusal(spare),
              "t.gltf: accessors[2].normalized = true: must not be true for componentType 5126 (FLOAT)");
}

// Misses: an offset the component type cannot start at, an accessor past its view, a view past
// its buffer, a topology count, a shared view without a stride, a texture's missing TEXCOORD.
TEST(gltf_bounds, accessors_fit_and_align) {
    json doc = triangle();
    EXPECT_TRUE(contains(refusal(with(doc, "/accessors/0/byteOffset", 2)),
                         "accessors[0].byteOffset = 2: must be a multiple of 4"));
    EXPECT_TRUE(contains(refusal(with(doc, "/bufferViews/1/byteOffset", 37)),
                         "bufferViews[1].byteOffset = 37: accessors[1] then starts at byte 37"));
    EXPECT_EQ(refusal(with(doc, "/bufferViews/0/byteLength", 36)), "");  // exactly its 3 x 12 bytes
    EXPECT_TRUE(contains(refusal(with(doc, "/bufferViews/0/byteLength", 35)),
                         "accessors[0].count = 3: the accessor then ends at byte 36, past the 35 bytes"));
    EXPECT_TRUE(
        contains(refusal(with(doc, "/buffers/0/byteLength", 41)),
                 "bufferViews[1].byteLength = 6: the view ends at byte 42, past the 41 bytes of buffers[0]"));
    json four = with(with(doc, "/accessors/1/count", 4), "/bufferViews/1/byteLength", 8);
    EXPECT_TRUE(contains(refusal(four), "indices = 1: 4 indices: their number must be a multiple of 3"));
    json strided = with(with(doc, "/bufferViews/1/byteLength", 10), "/buffers/0/byteLength", 48);
    EXPECT_EQ(refusal(strided), "");
    EXPECT_TRUE(contains(refusal(with(strided, "/bufferViews/1/byteStride", 4)),
                         "bufferViews[1].byteStride = 4: must not be given for a view of indices"));
    // POSITION and NORMAL on one view need its stride
    json shared = with(doc, "/meshes/0/primitives/0/attributes/NORMAL", 2);
    shared["accessors"].push_back(
        {{"bufferView", 0}, {"componentType", 5126}, {"type", "VEC3"}, {"count", 3}});
    EXPECT_EQ(
        refusal(shared),
        "t.gltf: bufferViews[0].byteStride: must be given, as accessors 0 and 2 (vertex attributes) share "
        "the view");
    EXPECT_EQ(refusal(with(shared, "/bufferViews/0/byteStride", 12)), "");
    EXPECT_TRUE(contains(refusal(with(doc, "/meshes/0/primitives/0/attributes/NORMAL", 1)),
                         "attributes.NORMAL = 1: must be an accessor of VEC3 FLOAT"));
    json textured = doc;
    textured["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])");
    textured["textures"] = json::parse(R"([{"source": 0}])");
    textured["images"] = json::parse(R"([{"uri": "t.png"}])");
    textured["meshes"][0]["primitives"][0]["material"] = 0;
    EXPECT_EQ(
        refusal(textured),
        "t.gltf: meshes[0].primitives[0].material = 0: materials[0].pbrMetallicRoughness.baseColorTexture "
        "reads TEXCOORD_0, which the primitive does not have");
}

// The glTF file of a mesh of `vertices` points along x and unsigned byte indices.
std::string write_gltf(const testing::temp_dir& dir, size_t vertices, const std::vector<uint8_t>& indices) {
    std::vector<unsigned char> bytes(vertices * 12);
    for (size_t v = 0; v < vertices; ++v) {
        float p[3] = {float(v), float(v % 2), 0};
        std::memcpy(&bytes[v * 12], p, 12);
    }
    bytes.insert(bytes.end(), indices.begin(), indices.end());
    std::ofstream(dir.file("data.bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    json doc = triangle();
    doc["buffers"] = {{{"byteLength", bytes.size()}, {"uri", "data.bin"}}};
    doc["bufferViews"] = {{{"buffer", 0}, {"byteLength", vertices * 12}},
                          {{"buffer", 0}, {"byteOffset", vertices * 12}, {"byteLength", indices.size()}}};
    doc["accessors"][0]["count"] = vertices;
    doc["accessors"][0]["min"] = {0, 0, 0};
    doc["accessors"][0]["max"] = {double(vertices - 1), 1, 0};
    doc["accessors"][1] = {
        {"bufferView", 1}, {"componentType", 5121}, {"type", "SCALAR"}, {"count", indices.size()}};
    std::ofstream(dir.file("t.gltf")) << doc.dump();
    return dir.file("t.gltf");
}

// Misses: the primitive restart value (the type's largest) read as a vertex, or its neighbour
// refused.
TEST(gltf_bounds, indices_never_hold_the_primitive_restart_value) {
    testing::temp_dir dir;
    EXPECT_EQ(load_gltf(write_gltf(dir, 255, {0, 1, 254})).meshes.size(), 1u);
    try {
        load_gltf(write_gltf(dir, 256, {0, 1, 255}));
        FAIL() << "index 255 of unsigned bytes was read";
    } catch (const error& e) {
        EXPECT_TRUE(contains(e.what(),
                             "t.gltf: meshes[0].primitives[0].indices = 1: element 2 of accessors[1] is "
                             "255, the primitive restart value of UNSIGNED_BYTE"))
            << e.what();
    }
}

// Misses: the loader's walk of the nodes recursing (a deep tree overflows the stack), or
// leaving the glTF's depth-first order (meshes renumbered).
TEST(gltf_bounds, the_loader_walks_a_deep_tree_depth_first) {
    testing::temp_dir dir;
    write_gltf(dir, 3, {0, 1, 2});
    json doc = json::parse(std::ifstream(dir.file("t.gltf")));
    // roots 0 and 1; node 0 has children 2 and 3; node 2 a chain of 100000 nodes down to the last
    const size_t chain = 100000;
    json nodes = json::array();
    nodes.push_back({{"name", "a"}, {"mesh", 0}, {"children", {2, 3}}});
    nodes.push_back({{"name", "d"}, {"mesh", 0}});
    nodes.push_back({{"name", "b"}, {"children", {4}}});
    nodes.push_back({{"name", "c"}, {"mesh", 0}});
    for (size_t i = 0; i < chain; ++i) {
        json node = {{"translation", {0, 0, 1e-4}}};
        if (i + 1 < chain) {
            node["children"] = {4 + i + 1};
        } else {
            node["mesh"] = 0;
            node["name"] = "deep";
        }
        nodes.push_back(node);
    }
    doc["nodes"] = nodes;
    doc["scenes"][0]["nodes"] = {0, 1};
    std::ofstream(dir.file("t.gltf")) << doc.dump();
    gltf_content c = load_gltf(dir.file("t.gltf"));
    ASSERT_EQ(c.meshes.size(), 4u);
    // a mesh without a name takes its node's
    EXPECT_EQ(c.meshes[0].name, "a[0]");
    EXPECT_EQ(c.meshes[1].name, "deep[0]");
    EXPECT_EQ(c.meshes[2].name, "c[0]");
    EXPECT_EQ(c.meshes[3].name, "d[0]");
    EXPECT_NEAR(c.meshes[1].positions[1].z, float(chain) * 1e-4f, 0.1);
}

}  // namespace
}  // namespace iblab
