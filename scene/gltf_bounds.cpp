// The glTF 2.0 bounds of every field iblab reads (gltf_bounds.h). The numbers are the Khronos
// schema files': specification/2.0/schema/*.schema.json, and each extension's schema/ folder
// (KHR_lights_punctual keeps the older form "minimum": 0 with "exclusiveMinimum": true, read here
// as an exclusive minimum). The rules between fields are the "MUST"s of the specification's
// text (specification/2.0/Specification.adoc, section named beside each) that bear on what
// iblab reads.
#include "scene/gltf_bounds.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string_view>

#include "core/error.h"

namespace iblab {

using json = nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;

const std::vector<enum_value> component_types = {{5120, "BYTE"},         {5121, "UNSIGNED_BYTE"},
                                                 {5122, "SHORT"},        {5123, "UNSIGNED_SHORT"},
                                                 {5125, "UNSIGNED_INT"}, {5126, "FLOAT"}};
const std::vector<enum_value> primitive_modes = {{0, "POINTS"},      {1, "LINES"},     {2, "LINE_LOOP"},
                                                 {3, "LINE_STRIP"},  {4, "TRIANGLES"}, {5, "TRIANGLE_STRIP"},
                                                 {6, "TRIANGLE_FAN"}};
const std::vector<enum_value> wrap_modes = {
    {33071, "CLAMP_TO_EDGE"}, {33648, "MIRRORED_REPEAT"}, {10497, "REPEAT"}};

std::vector<gltf_rule> make_rules() {
    using enum json_type;
    return {
        // buffers, views, accessors (buffer.schema.json, bufferView.schema.json, accessor.schema.json)
        {.path = "buffers", .type = array, .min_items = 1},
        {.path = "buffers[*]", .type = object},
        {.path = "buffers[*].byteLength", .type = integer, .required = true, .minimum = 1},
        {.path = "buffers[*].byteLength",
         .type = integer,
         .level = rule_level::should,
         .maximum = 9007199254740992.0,
         .why = "2^53: JSON readers may not keep a larger one exact"},
        {.path = "buffers[*].uri", .type = string},
        {.path = "bufferViews", .type = array, .min_items = 1},
        {.path = "bufferViews[*]", .type = object},
        {.path = "bufferViews[*].buffer", .type = integer, .required = true, .index_into = "buffers"},
        {.path = "bufferViews[*].byteOffset", .type = integer, .minimum = 0},
        {.path = "bufferViews[*].byteLength", .type = integer, .required = true, .minimum = 1},
        {.path = "bufferViews[*].byteStride",
         .type = integer,
         .minimum = 4,
         .maximum = 252,
         .multiple_of = 4},
        {.path = "accessors", .type = array, .min_items = 1},
        {.path = "accessors[*]", .type = object},
        {.path = "accessors[*].bufferView", .type = integer, .index_into = "bufferViews"},
        {.path = "accessors[*].byteOffset", .type = integer, .minimum = 0, .needs = "bufferView"},
        {.path = "accessors[*].componentType", .type = integer, .required = true, .one_of = component_types},
        {.path = "accessors[*].normalized", .type = boolean},
        {.path = "accessors[*].count", .type = integer, .required = true, .minimum = 1},
        {.path = "accessors[*].type",
         .type = string,
         .required = true,
         .one_of = {{"SCALAR"}, {"VEC2"}, {"VEC3"}, {"VEC4"}, {"MAT2"}, {"MAT3"}, {"MAT4"}}},
        {.path = "accessors[*].sparse", .type = object},

        // images, samplers, textures (image.schema.json, sampler.schema.json, texture.schema.json)
        {.path = "images", .type = array, .min_items = 1},
        {.path = "images[*]", .type = object},
        {.path = "images[*].uri", .type = string, .not_with = "bufferView"},
        {.path = "images[*].bufferView", .type = integer, .index_into = "bufferViews", .needs = "mimeType"},
        {.path = "samplers", .type = array, .min_items = 1},
        {.path = "samplers[*]", .type = object},
        {.path = "samplers[*].magFilter", .type = integer, .one_of = {{9728, "NEAREST"}, {9729, "LINEAR"}}},
        {.path = "samplers[*].minFilter",
         .type = integer,
         .one_of = {{9728, "NEAREST"},
                    {9729, "LINEAR"},
                    {9984, "NEAREST_MIPMAP_NEAREST"},
                    {9985, "LINEAR_MIPMAP_NEAREST"},
                    {9986, "NEAREST_MIPMAP_LINEAR"},
                    {9987, "LINEAR_MIPMAP_LINEAR"}}},
        {.path = "samplers[*].wrapS", .type = integer, .one_of = wrap_modes},
        {.path = "samplers[*].wrapT", .type = integer, .one_of = wrap_modes},
        {.path = "textures", .type = array, .min_items = 1},
        {.path = "textures[*]", .type = object},
        {.path = "textures[*].sampler", .type = integer, .index_into = "samplers"},
        {.path = "textures[*].source", .type = integer, .index_into = "images"},

        // materials (material.schema.json, material.pbrMetallicRoughness.schema.json,
        // textureInfo.schema.json, and the KHR_materials_* schemas)
        {.path = "materials", .type = array, .min_items = 1},
        {.path = "materials[*]", .type = object},
        {.path = "materials[*].pbrMetallicRoughness", .type = object},
        {.path = "materials[*].pbrMetallicRoughness.baseColorFactor",
         .type = array,
         .min_items = 4,
         .max_items = 4},
        {.path = "materials[*].pbrMetallicRoughness.baseColorFactor[*]",
         .type = number,
         .minimum = 0,
         .maximum = 1},
        {.path = "materials[*].pbrMetallicRoughness.metallicFactor",
         .type = number,
         .minimum = 0,
         .maximum = 1},
        {.path = "materials[*].pbrMetallicRoughness.roughnessFactor",
         .type = number,
         .minimum = 0,
         .maximum = 1},
        {.path = "materials[*].pbrMetallicRoughness.baseColorTexture", .type = object},
        {.path = "materials[*].pbrMetallicRoughness.baseColorTexture.index",
         .type = integer,
         .required = true,
         .index_into = "textures"},
        {.path = "materials[*].pbrMetallicRoughness.baseColorTexture.texCoord",
         .type = integer,
         .minimum = 0},
        {.path = "materials[*].pbrMetallicRoughness.metallicRoughnessTexture", .type = object},
        {.path = "materials[*].pbrMetallicRoughness.metallicRoughnessTexture.index",
         .type = integer,
         .required = true,
         .index_into = "textures"},
        {.path = "materials[*].pbrMetallicRoughness.metallicRoughnessTexture.texCoord",
         .type = integer,
         .minimum = 0},
        {.path = "materials[*].normalTexture", .type = object},
        {.path = "materials[*].normalTexture.index",
         .type = integer,
         .required = true,
         .index_into = "textures"},
        {.path = "materials[*].normalTexture.texCoord", .type = integer, .minimum = 0},
        {.path = "materials[*].occlusionTexture", .type = object},
        {.path = "materials[*].occlusionTexture.index",
         .type = integer,
         .required = true,
         .index_into = "textures"},
        {.path = "materials[*].occlusionTexture.texCoord", .type = integer, .minimum = 0},
        {.path = "materials[*].emissiveTexture", .type = object},
        {.path = "materials[*].emissiveTexture.index",
         .type = integer,
         .required = true,
         .index_into = "textures"},
        {.path = "materials[*].emissiveTexture.texCoord", .type = integer, .minimum = 0},
        {.path = "materials[*].emissiveFactor", .type = array, .min_items = 3, .max_items = 3},
        {.path = "materials[*].emissiveFactor[*]", .type = number, .minimum = 0, .maximum = 1},
        {.path = "materials[*].alphaMode", .type = string, .one_of = {{"OPAQUE"}, {"MASK"}, {"BLEND"}}},
        {.path = "materials[*].alphaCutoff", .type = number, .minimum = 0, .needs = "alphaMode"},
        {.path = "materials[*].extensions", .type = object},
        {.path = "materials[*].extensions.KHR_materials_transmission", .type = object},
        {.path = "materials[*].extensions.KHR_materials_transmission.transmissionFactor",
         .type = number,
         .minimum = 0,
         .maximum = 1},
        {.path = "materials[*].extensions.KHR_materials_ior", .type = object},
        // "oneOf": [{"minimum": 0, "maximum": 0}, {"minimum": 1}]: 0 is the specular-glossiness mode
        {.path = "materials[*].extensions.KHR_materials_ior.ior",
         .type = number,
         .minimum = 1,
         .one_of = {{0}}},
        {.path = "materials[*].extensions.KHR_materials_dispersion", .type = object},
        {.path = "materials[*].extensions.KHR_materials_dispersion.dispersion", .type = number, .minimum = 0},
        {.path = "materials[*].extensions.KHR_materials_volume", .type = object},
        {.path = "materials[*].extensions.KHR_materials_volume.thicknessFactor",
         .type = number,
         .minimum = 0},
        {.path = "materials[*].extensions.KHR_materials_volume.attenuationDistance",
         .type = number,
         .exclusive_minimum = 0},
        {.path = "materials[*].extensions.KHR_materials_specular", .type = object},
        {.path = "materials[*].extensions.KHR_materials_specular.specularFactor",
         .type = number,
         .minimum = 0,
         .maximum = 1},

        // meshes (mesh.schema.json, mesh.primitive.schema.json; the attribute formats of section
        // 3.7.2.1, the indices' of mesh.primitive.indices)
        {.path = "meshes", .type = array, .min_items = 1},
        {.path = "meshes[*]", .type = object},
        {.path = "meshes[*].primitives", .type = array, .required = true, .min_items = 1},
        {.path = "meshes[*].primitives[*]", .type = object},
        {.path = "meshes[*].primitives[*].attributes", .type = object, .required = true, .min_items = 1},
        {.path = "meshes[*].primitives[*].attributes.*", .type = integer, .index_into = "accessors"},
        {.path = "meshes[*].primitives[*].attributes.POSITION",
         .type = integer,
         .index_into = "accessors",
         .accessor_formats = {{"VEC3", 5126, false}}},
        {.path = "meshes[*].primitives[*].attributes.NORMAL",
         .type = integer,
         .index_into = "accessors",
         .accessor_formats = {{"VEC3", 5126, false}}},
        {.path = "meshes[*].primitives[*].attributes.TEXCOORD_0",
         .type = integer,
         .index_into = "accessors",
         .accessor_formats = {{"VEC2", 5126, false}, {"VEC2", 5121, true}, {"VEC2", 5123, true}}},
        {.path = "meshes[*].primitives[*].indices",
         .type = integer,
         .index_into = "accessors",
         .accessor_formats = {{"SCALAR", 5121, false}, {"SCALAR", 5123, false}, {"SCALAR", 5125, false}}},
        {.path = "meshes[*].primitives[*].material", .type = integer, .index_into = "materials"},
        {.path = "meshes[*].primitives[*].mode", .type = integer, .one_of = primitive_modes},
        {.path = "meshes[*].primitives[*].targets", .type = array, .min_items = 1},

        // cameras (camera.schema.json, camera.perspective.schema.json)
        {.path = "cameras", .type = array, .min_items = 1},
        {.path = "cameras[*]", .type = object},
        {.path = "cameras[*].type",
         .type = string,
         .required = true,
         .one_of = {{"perspective"}, {"orthographic"}}},
        {.path = "cameras[*].perspective", .type = object, .not_with = "orthographic"},
        {.path = "cameras[*].orthographic", .type = object},
        {.path = "cameras[*].perspective.yfov", .type = number, .required = true, .exclusive_minimum = 0},
        // the schema says yfov SHOULD be less than pi; iblab cannot render more
        {.path = "cameras[*].perspective.yfov",
         .type = number,
         .exclusive_maximum = pi,
         .why = "pi, as a pinhole camera cannot see half a turn or more"},

        // KHR_lights_punctual (glTF.KHR_lights_punctual.schema.json, light.schema.json,
        // light.spot.schema.json)
        {.path = "extensions", .type = object},
        {.path = "extensions.KHR_lights_punctual", .type = object},
        {.path = "extensions.KHR_lights_punctual.lights", .type = array, .required = true, .min_items = 1},
        {.path = "extensions.KHR_lights_punctual.lights[*]", .type = object},
        {.path = "extensions.KHR_lights_punctual.lights[*].type",
         .type = string,
         .required = true,
         .one_of = {{"directional"}, {"point"}, {"spot"}}},
        {.path = "extensions.KHR_lights_punctual.lights[*].color",
         .type = array,
         .min_items = 3,
         .max_items = 3},
        {.path = "extensions.KHR_lights_punctual.lights[*].color[*]",
         .type = number,
         .minimum = 0,
         .maximum = 1},
        {.path = "extensions.KHR_lights_punctual.lights[*].intensity", .type = number, .minimum = 0},
        {.path = "extensions.KHR_lights_punctual.lights[*].range", .type = number, .exclusive_minimum = 0},
        {.path = "extensions.KHR_lights_punctual.lights[*].spot", .type = object},
        {.path = "extensions.KHR_lights_punctual.lights[*].spot.innerConeAngle",
         .type = number,
         .minimum = 0,
         .exclusive_maximum = pi / 2},
        {.path = "extensions.KHR_lights_punctual.lights[*].spot.outerConeAngle",
         .type = number,
         .exclusive_minimum = 0,
         .maximum = pi / 2},

        // nodes (node.schema.json, node.KHR_lights_punctual.schema.json)
        {.path = "nodes", .type = array, .min_items = 1},
        {.path = "nodes[*]", .type = object},
        {.path = "nodes[*].children", .type = array, .min_items = 1, .unique_items = true},
        {.path = "nodes[*].children[*]", .type = integer, .index_into = "nodes"},
        {.path = "nodes[*].mesh", .type = integer, .index_into = "meshes"},
        {.path = "nodes[*].camera", .type = integer, .index_into = "cameras"},
        {.path = "nodes[*].skin", .type = integer, .index_into = "skins", .needs = "mesh"},
        {.path = "nodes[*].matrix", .type = array, .min_items = 16, .max_items = 16},
        {.path = "nodes[*].matrix[*]", .type = number},
        {.path = "nodes[*].translation", .type = array, .min_items = 3, .max_items = 3, .not_with = "matrix"},
        {.path = "nodes[*].translation[*]", .type = number},
        {.path = "nodes[*].rotation", .type = array, .min_items = 4, .max_items = 4, .not_with = "matrix"},
        {.path = "nodes[*].rotation[*]", .type = number, .minimum = -1, .maximum = 1},
        // section 3.5.3: "rotation is a unit quaternion" (no MUST); the loader normalizes it
        {.path = "nodes[*].rotation",
         .type = array,
         .level = rule_level::should,
         .unit_length = true,
         .why = "iblab normalizes it"},
        {.path = "nodes[*].scale", .type = array, .min_items = 3, .max_items = 3, .not_with = "matrix"},
        {.path = "nodes[*].scale[*]", .type = number},
        {.path = "nodes[*].extensions", .type = object},
        {.path = "nodes[*].extensions.KHR_lights_punctual", .type = object},
        {.path = "nodes[*].extensions.KHR_lights_punctual.light",
         .type = integer,
         .required = true,
         .index_into = "extensions.KHR_lights_punctual.lights"},

        // scenes (glTF.schema.json, scene.schema.json)
        {.path = "scenes", .type = array, .min_items = 1},
        {.path = "scenes[*]", .type = object},
        {.path = "scenes[*].nodes", .type = array, .min_items = 1, .unique_items = true},
        {.path = "scenes[*].nodes[*]", .type = integer, .index_into = "nodes"},
        {.path = "scene", .type = integer, .index_into = "scenes", .needs = "scenes"},
        {.path = "extensionsUsed", .type = array, .min_items = 1, .unique_items = true},
        {.path = "extensionsUsed[*]", .type = string},
        {.path = "extensionsRequired", .type = array, .min_items = 1, .unique_items = true},
        {.path = "extensionsRequired[*]", .type = string},
    };
}

// --- path patterns ---------------------------------------------------------------------------

struct step {
    enum class kind { key, each_item, each_member } what;
    std::string name;  // the key
};

std::vector<step> parse_pattern(std::string_view pattern) {
    std::vector<step> steps;
    size_t at = 0;
    while (at < pattern.size()) {
        if (pattern.compare(at, 3, "[*]") == 0) {
            steps.push_back({step::kind::each_item, ""});
            at += 3;
            continue;
        }
        if (pattern[at] == '.') ++at;
        size_t end = std::min(pattern.find_first_of(".[", at), pattern.size());
        std::string name(pattern.substr(at, end - at));
        steps.push_back({name == "*" ? step::kind::each_member : step::kind::key, name});
        at = end;
    }
    return steps;
}

std::string member_path(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
}

struct field {
    const json* value;
    const json* parent;  // the object or array that holds it; null for the document
    std::string path;
};

// Every field the steps reach; a step that meets the wrong kind of container reaches nothing
// (the container's own row refuses it).
std::vector<field> expand(const json& doc, const std::vector<step>& steps) {
    std::vector<field> at = {{&doc, nullptr, ""}};
    for (const step& s : steps) {
        std::vector<field> next;
        for (const field& f : at) {
            const json& v = *f.value;
            if (s.what == step::kind::key) {
                if (!v.is_object()) continue;
                if (auto it = v.find(s.name); it != v.end())
                    next.push_back({&*it, &v, member_path(f.path, s.name)});
            } else if (s.what == step::kind::each_item) {
                if (!v.is_array()) continue;
                for (size_t i = 0; i < v.size(); ++i)
                    next.push_back({&v[i], &v, fmt::format("{}[{}]", f.path, i)});
            } else {
                if (!v.is_object()) continue;
                for (auto it = v.begin(); it != v.end(); ++it)
                    next.push_back({&*it, &v, member_path(f.path, it.key())});
            }
        }
        at = std::move(next);
    }
    return at;
}

// --- messages --------------------------------------------------------------------------------

std::string shown(const json& value) {
    std::string text = value.dump();
    return text.size() > 48 ? text.substr(0, 45) + "..." : text;
}

std::string number_text(double x) {
    return fmt::format("{}", x);
}

std::string enum_text(const enum_value& e) {
    return e.name ? fmt::format("{} ({})", e.value.dump(), e.name) : e.value.dump();
}

// "a, b or c" (last = " or ")
std::string joined(const std::vector<std::string>& parts, const char* last) {
    std::string text;
    for (size_t i = 0; i < parts.size(); ++i)
        text += (i == 0 ? "" : i + 1 == parts.size() ? last : ", ") + parts[i];
    return text;
}

std::string enum_list(const std::vector<enum_value>& values) {
    std::vector<std::string> parts;
    for (const enum_value& e : values) parts.push_back(enum_text(e));
    return joined(parts, ", ");
}

const char* type_text(json_type type) {
    switch (type) {
        case json_type::integer: return "an integer";
        case json_type::number: return "a number";
        case json_type::boolean: return "true or false";
        case json_type::string: return "a string";
        case json_type::array: return "an array";
        case json_type::object: return "an object";
    }
    return "";
}

bool has_type(const json& v, json_type type) {
    switch (type) {
        case json_type::integer:
            return v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                             v.get<double>() == std::floor(v.get<double>()));
        case json_type::number: return v.is_number();
        case json_type::boolean: return v.is_boolean();
        case json_type::string: return v.is_string();
        case json_type::array: return v.is_array();
        case json_type::object: return v.is_object();
    }
    return false;
}

const char* component_type_name(int type) {
    for (const enum_value& e : component_types)
        if (e.value == type) return e.name;
    return "an unknown type";
}

int component_size(int type) {
    switch (type) {
        case 5120:
        case 5121: return 1;
        case 5122:
        case 5123: return 2;
        case 5125:
        case 5126: return 4;
        default: return 0;
    }
}

// The bytes of one element, with the padding that starts every matrix column on 4 bytes
// (section 3.6.2.4, data alignment).
double element_size(const std::string& type, int component_type) {
    double size = component_size(component_type);
    if (type == "SCALAR") return size;
    if (type == "VEC2") return 2 * size;
    if (type == "VEC3") return 3 * size;
    if (type == "VEC4") return 4 * size;
    int rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : 0;
    return rows * 4 * std::ceil(rows * size / 4);
}

std::string format_text(const accessor_format& f) {
    return fmt::format("{}{} {}", f.normalized ? "normalized " : "", f.type,
                       component_type_name(f.component_type));
}

// --- the check -------------------------------------------------------------------------------

struct checker {
    const std::string& file;
    const json& doc;

    [[noreturn]] void fail(const std::string& path, const json& value, const std::string& problem) const {
        throw error(file, fmt::format("{} = {}: {}", path, shown(value), problem));
    }
    [[noreturn]] void fail_missing(const std::string& path, const std::string& problem) const {
        throw error(file, fmt::format("{}: {}", path, problem));
    }

    // A table row's finding: `bound` follows the verb ("be at least 0").
    void report(const gltf_rule& rule, const std::string& path, const json& value,
                const std::string& bound) const {
        std::string problem = fmt::format("{} {}{}", rule.level == rule_level::must ? "must" : "should",
                                          bound, rule.why ? fmt::format(" ({})", rule.why) : "");
        if (rule.level == rule_level::must) fail(path, value, problem);
        warn(fmt::format("{}: {} = {}: {}", file, path, shown(value), problem));
    }

    const json& array_at(const std::string& path) const {
        static const json empty = json::array();
        std::vector<field> found = expand(doc, parse_pattern(path));
        return found.size() == 1 && found[0].value->is_array() ? *found[0].value : empty;
    }

    static double number(const json& object, const char* key, double fallback) {
        auto it = object.find(key);
        return it != object.end() && it->is_number() ? it->get<double>() : fallback;
    }
    static size_t index(const json& object, const char* key) { return size_t(number(object, key, 0)); }

    void check_rule(const gltf_rule& rule) const {
        std::vector<step> steps = parse_pattern(rule.path);
        if (rule.required) {
            std::vector<step> parent(steps.begin(), steps.end() - 1);
            for (const field& f : expand(doc, parent))
                if (f.value->is_object() && !f.value->contains(steps.back().name)) {
                    std::string path = member_path(f.path, steps.back().name);
                    if (rule.level == rule_level::must) fail_missing(path, "must be given");
                    warn(fmt::format("{}: {}: should be given", file, path));
                }
        }
        for (const field& f : expand(doc, steps)) check_field(rule, f);
    }

    void check_field(const gltf_rule& rule, const field& f) const {
        const json& v = *f.value;
        if (!has_type(v, rule.type))
            return report(rule, f.path, v, fmt::format("be {}", type_text(rule.type)));
        if (rule.needs && f.parent && !f.parent->contains(rule.needs))
            return report(rule, f.path, v, fmt::format("be given only with {}", rule.needs));
        if (rule.not_with && f.parent && f.parent->contains(rule.not_with))
            return report(rule, f.path, v, fmt::format("not be given with {}", rule.not_with));
        bool in_enum = std::any_of(rule.one_of.begin(), rule.one_of.end(),
                                   [&](const enum_value& e) { return e.value == v; });
        std::string range = v.is_number() ? broken_range(rule, v.get<double>()) : "";
        if (!range.empty() && !in_enum)
            return report(rule, f.path, v,
                          rule.one_of.empty()
                              ? "be " + range
                              : fmt::format("be {} or {}", enum_list(rule.one_of), range_text(rule)));
        if (!rule.one_of.empty() && !in_enum && !has_range(rule))
            return report(rule, f.path, v, "be one of " + enum_list(rule.one_of));
        if (rule.multiple_of && std::fmod(v.get<double>(), *rule.multiple_of) != 0)
            return report(rule, f.path, v, "be a multiple of " + number_text(*rule.multiple_of));
        if (v.is_array() || v.is_object()) {
            const char* things = v.is_array() ? "elements" : "members";
            if (rule.min_items && rule.min_items == rule.max_items && v.size() != *rule.min_items)
                return report(rule, f.path, v, fmt::format("have {} {}", *rule.min_items, things));
            if (rule.min_items && v.size() < *rule.min_items)
                return report(rule, f.path, v,
                              *rule.min_items == 1
                                  ? "not be empty"
                                  : fmt::format("have at least {} {}", *rule.min_items, things));
            if (rule.max_items && v.size() > *rule.max_items)
                return report(rule, f.path, v, fmt::format("have at most {} {}", *rule.max_items, things));
        }
        if (rule.unique_items) {
            std::map<json, size_t> seen;  // value -> where it came first
            for (size_t j = 0; j < v.size(); ++j)
                if (auto [it, fresh] = seen.try_emplace(v[j], j); !fresh)
                    return report(rule, fmt::format("{}[{}]", f.path, j), v[j],
                                  fmt::format("not repeat {}[{}]", f.path, it->second));
        }
        if (rule.unit_length) {
            double sum = 0;
            for (const json& x : v) sum += x.is_number() ? x.get<double>() * x.get<double>() : 0;
            // more than rounding to a few digits: 0.7071 twice is 1 within 2e-5
            if (std::abs(std::sqrt(sum) - 1) > 1e-3)
                return report(rule, f.path, v, fmt::format("be of unit length, not {:.6g}", std::sqrt(sum)));
        }
        if (rule.index_into) check_index(rule, f);
    }

    static bool has_range(const gltf_rule& rule) {
        return rule.minimum || rule.exclusive_minimum || rule.maximum || rule.exclusive_maximum;
    }

    // The bound that x breaks ("at least 0"), or "" when it keeps them all.
    static std::string broken_range(const gltf_rule& rule, double x) {
        if (rule.minimum && !(x >= *rule.minimum)) return "at least " + number_text(*rule.minimum);
        if (rule.exclusive_minimum && !(x > *rule.exclusive_minimum))
            return "greater than " + number_text(*rule.exclusive_minimum);
        if (rule.maximum && !(x <= *rule.maximum)) return "at most " + number_text(*rule.maximum);
        if (rule.exclusive_maximum && !(x < *rule.exclusive_maximum))
            return "less than " + number_text(*rule.exclusive_maximum);
        return "";
    }

    static std::string range_text(const gltf_rule& rule) {
        std::vector<std::string> parts;
        if (rule.minimum) parts.push_back("at least " + number_text(*rule.minimum));
        if (rule.exclusive_minimum) parts.push_back("greater than " + number_text(*rule.exclusive_minimum));
        if (rule.maximum) parts.push_back("at most " + number_text(*rule.maximum));
        if (rule.exclusive_maximum) parts.push_back("less than " + number_text(*rule.exclusive_maximum));
        return joined(parts, " and ");
    }

    void check_index(const gltf_rule& rule, const field& f) const {
        const json& v = *f.value;
        const json& target = array_at(rule.index_into);
        std::string noun = rule.index_into;
        noun = noun.substr(noun.rfind('.') + 1);
        double i = v.get<double>();
        if (!(i >= 0 && i < double(target.size())))
            return report(rule, f.path, v,
                          target.empty()
                              ? fmt::format("be the index of one of the {}, and the file has none", noun)
                              : fmt::format("be the index of one of the {} {}", target.size(), noun));
        if (rule.accessor_formats.empty()) return;
        const json& a = target[size_t(i)];
        std::string type = a.value("type", "");
        int component_type = int(number(a, "componentType", 0));
        bool normalized = a.value("normalized", false);
        for (const accessor_format& allowed : rule.accessor_formats)
            if (type == allowed.type && component_type == allowed.component_type &&
                normalized == allowed.normalized)
                return;
        std::vector<std::string> formats;
        for (const accessor_format& allowed : rule.accessor_formats) formats.push_back(format_text(allowed));
        report(rule, f.path, v,
               fmt::format("be an accessor of {}, and accessors[{}] is {}", joined(formats, " or "),
                           size_t(i), format_text({type.c_str(), component_type, normalized})));
    }

    // --- the spec's rules between fields ---

    // camera.schema.json: "either the camera's perspective or orthographic property MUST be defined"
    void check_camera_projections() const {
        const json& cameras = array_at("cameras");
        for (size_t i = 0; i < cameras.size(); ++i) {
            std::string type = cameras[i].value("type", "");
            if ((type == "perspective" || type == "orthographic") && !cameras[i].contains(type))
                fail(fmt::format("cameras[{}].type", i), cameras[i]["type"],
                     fmt::format("the camera must then have cameras[{}].{}", i, type));
        }
    }

    // section 3.6.1: a buffer view is a segment of its buffer
    void check_views_in_buffers() const {
        const json& views = array_at("bufferViews");
        const json& buffers = array_at("buffers");
        for (size_t v = 0; v < views.size(); ++v) {
            size_t b = index(views[v], "buffer");
            double end = number(views[v], "byteOffset", 0) + number(views[v], "byteLength", 0);
            double length = number(buffers[b], "byteLength", 0);
            if (end > length)
                fail(fmt::format("bufferViews[{}].byteLength", v), views[v]["byteLength"],
                     fmt::format("the view ends at byte {}, past the {} bytes of buffers[{}]",
                                 number_text(end), number_text(length), b));
        }
    }

    // section 3.6.2.4 (data alignment) and accessor.schema.json
    void check_accessor_layouts() const {
        const json& accessors = array_at("accessors");
        const json& views = array_at("bufferViews");
        for (size_t a = 0; a < accessors.size(); ++a) {
            const json& acc = accessors[a];
            int type = int(number(acc, "componentType", 0));
            int size = component_size(type);
            if (acc.value("normalized", false) && (type == 5126 || type == 5125))
                fail(fmt::format("accessors[{}].normalized", a), true,
                     fmt::format("must not be true for componentType {} ({})", type,
                                 component_type_name(type)));
            if (!acc.contains("bufferView")) continue;
            size_t v = index(acc, "bufferView");
            double offset = number(acc, "byteOffset", 0), view_offset = number(views[v], "byteOffset", 0);
            if (std::fmod(offset, size) != 0)
                fail(fmt::format("accessors[{}].byteOffset", a), acc["byteOffset"],
                     fmt::format("must be a multiple of {}, the size of its components ({})", size,
                                 component_type_name(type)));
            if (std::fmod(offset + view_offset, size) != 0)
                fail(fmt::format("bufferViews[{}].byteOffset", v), views[v]["byteOffset"],
                     fmt::format(
                         "accessors[{}] then starts at byte {} of its buffer, which must be a multiple of "
                         "{}, the size of its components ({})",
                         a, number_text(offset + view_offset), size, component_type_name(type)));
            double element = element_size(acc.value("type", ""), type);
            double stride = number(views[v], "byteStride", element);
            double end = offset + stride * (number(acc, "count", 1) - 1) + element;
            double length = number(views[v], "byteLength", 0);
            if (end > length)
                fail(fmt::format("accessors[{}].count", a), acc["count"],
                     fmt::format("the accessor then ends at byte {}, past the {} bytes of bufferViews[{}]",
                                 number_text(end), number_text(length), v));
        }
    }

    // section 3.7.2.1: the primitive's attributes and indices
    void check_primitives() const {
        const json& meshes = array_at("meshes");
        const json& accessors = array_at("accessors");
        const json& views = array_at("bufferViews");
        const json& materials = array_at("materials");
        std::map<size_t, std::string> view_kind;             // view -> "vertex attributes" or "indices"
        std::map<size_t, std::set<size_t>> attribute_users;  // view -> the attribute accessors on it
        auto use_view = [&](size_t v, const char* kind, const std::string& path, const json& value) {
            auto [it, fresh] = view_kind.try_emplace(v, kind);
            if (!fresh && it->second != kind)
                fail(path, value,
                     fmt::format(
                         "reads {} from bufferViews[{}], which also holds {}: a view holds one kind of data",
                         kind, v, it->second));
        };
        for (size_t m = 0; m < meshes.size(); ++m) {
            const json& primitives = meshes[m]["primitives"];
            for (size_t p = 0; p < primitives.size(); ++p) {
                const json& prim = primitives[p];
                std::string where = fmt::format("meshes[{}].primitives[{}]", m, p);
                double vertices = -1;
                std::string first;
                for (auto it = prim["attributes"].begin(); it != prim["attributes"].end(); ++it) {
                    std::string path = where + ".attributes." + it.key();
                    size_t a = size_t(it->get<double>());
                    const json& acc = accessors[a];
                    if (acc.contains("bufferView")) {
                        // section 3.6.2.4: vertex attribute elements start on 4 bytes in their view
                        if (std::fmod(number(acc, "byteOffset", 0), 4) != 0)
                            fail(path, *it,
                                 fmt::format(
                                     "accessors[{}].byteOffset is {}, and a vertex attribute's must be "
                                     "a multiple of 4",
                                     a, number_text(number(acc, "byteOffset", 0))));
                        size_t v = index(acc, "bufferView");
                        double element =
                            element_size(acc.value("type", ""), int(number(acc, "componentType", 0)));
                        if (!views[v].contains("byteStride") && std::fmod(element, 4) != 0)
                            fail(path, *it,
                                 fmt::format(
                                     "accessors[{}] packs elements of {} bytes without a byteStride, and "
                                     "a vertex attribute's elements must start on multiples of 4",
                                     a, number_text(element)));
                        use_view(v, "vertex attributes", path, *it);
                        attribute_users[v].insert(a);
                    }
                    double count = number(acc, "count", 0);
                    if (vertices < 0) {
                        vertices = count, first = it.key();
                    } else if (count != vertices) {
                        fail(path, *it,
                             fmt::format("accessors[{}] has {} elements and {}'s has {}: the attributes of a "
                                         "primitive must have the same count",
                                         a, number_text(count), first, number_text(vertices)));
                    }
                }
                double n = vertices;
                std::string counted = where + ".attributes." + first;
                const char* what = "vertices";
                if (prim.contains("indices")) {
                    counted = where + ".indices", what = "indices";
                    size_t a = index(prim, "indices");
                    n = number(accessors[a], "count", 0);
                    if (accessors[a].contains("bufferView")) {
                        size_t v = index(accessors[a], "bufferView");
                        use_view(v, "indices", counted, prim["indices"]);
                        // section 3.6.1: only vertex attributes' views may have a byteStride
                        if (views[v].contains("byteStride"))
                            fail(fmt::format("bufferViews[{}].byteStride", v), views[v]["byteStride"],
                                 fmt::format("must not be given for a view of indices ({})", counted));
                    }
                }
                check_topology(counted,
                               prim.contains("indices") ? prim["indices"] : prim["attributes"][first], n,
                               what, int(number(prim, "mode", 4)));
                if (prim.contains("material")) check_texture_coordinates(where, prim, materials);
            }
        }
        // section 3.6.2.4: "When two or more vertex attribute accessors use the same bufferView,
        // its byteStride MUST be defined."
        for (const auto& [v, users] : attribute_users)
            if (users.size() >= 2 && !views[v].contains("byteStride"))
                fail_missing(
                    fmt::format("bufferViews[{}].byteStride", v),
                    fmt::format("must be given, as accessors {} and {} (vertex attributes) share the view",
                                *users.begin(), *std::next(users.begin())));
    }

    // section 3.7.2.1: the number of vertex indices a topology needs
    void check_topology(const std::string& path, const json& value, double n, const char* what,
                        int mode) const {
        const char* need = nullptr;
        if (mode == 4 && std::fmod(n, 3) != 0) need = "a multiple of 3 (TRIANGLES)";
        if (mode == 1 && std::fmod(n, 2) != 0) need = "a multiple of 2 (LINES)";
        if ((mode == 2 || mode == 3) && n < 2) need = "at least 2 (LINE_LOOP, LINE_STRIP)";
        if ((mode == 5 || mode == 6) && n < 3) need = "at least 3 (TRIANGLE_STRIP, TRIANGLE_FAN)";
        if (need)
            fail(path, value, fmt::format("{} {}: their number must be {}", number_text(n), what, need));
    }

    // textureInfo.schema.json: "A mesh primitive MUST have the corresponding texture coordinate
    // attributes for the material to be applicable to it."
    void check_texture_coordinates(const std::string& where, const json& prim, const json& materials) const {
        size_t m = index(prim, "material");
        for (const char* info :
             {"pbrMetallicRoughness.baseColorTexture", "pbrMetallicRoughness.metallicRoughnessTexture",
              "normalTexture", "occlusionTexture", "emissiveTexture"}) {
            std::vector<field> found = expand(materials[m], parse_pattern(info));
            if (found.empty()) continue;
            int set = int(number(*found[0].value, "texCoord", 0));
            std::string attribute = fmt::format("TEXCOORD_{}", set);
            if (!prim["attributes"].contains(attribute))
                fail(where + ".material", prim["material"],
                     fmt::format("materials[{}].{} reads {}, which the primitive does not have", m, info,
                                 attribute));
        }
    }

    // section 3.5.3: "When matrix is defined, it MUST be decomposable to TRS properties."
    void check_node_matrices() const {
        const json& nodes = array_at("nodes");
        for (size_t n = 0; n < nodes.size(); ++n) {
            if (!nodes[n].contains("matrix")) continue;
            const json& matrix = nodes[n]["matrix"];
            std::vector<double> m;  // column-major
            for (const json& x : matrix) m.push_back(x.get<double>());
            std::string path = fmt::format("nodes[{}].matrix", n);
            if (m[3] != 0 || m[7] != 0 || m[11] != 0 || m[15] != 1)
                fail(path, matrix,
                     fmt::format(
                         "must be decomposable into translation, rotation and scale, and its last row "
                         "is {}, {}, {}, {}, not 0, 0, 0, 1",
                         number_text(m[3]), number_text(m[7]), number_text(m[11]), number_text(m[15])));
            for (int i = 0; i < 3; ++i)
                for (int j = i + 1; j < 3; ++j) {
                    double dot = 0, ii = 0, jj = 0;
                    for (int r = 0; r < 3; ++r) {
                        dot += m[size_t(4 * i + r)] * m[size_t(4 * j + r)];
                        ii += m[size_t(4 * i + r)] * m[size_t(4 * i + r)];
                        jj += m[size_t(4 * j + r)] * m[size_t(4 * j + r)];
                    }
                    if (std::abs(dot) > 1e-4 * std::sqrt(ii * jj))
                        fail(path, matrix,
                             fmt::format("must be decomposable into translation, rotation and scale, and its "
                                         "columns {} and {} are not perpendicular (a shear)",
                                         i, j));
                }
        }
    }

    // section 3.5.2: "The node hierarchy MUST be a set of disjoint strict trees. That is node
    // hierarchy MUST NOT contain cycles and each node MUST have zero or one parent node."
    // Section 3.5.1: "All nodes listed in scene.nodes array MUST be root nodes".
    void check_node_hierarchy() const {
        const json& nodes = array_at("nodes");
        std::vector<long> parent(nodes.size(), -1);
        for (size_t n = 0; n < nodes.size(); ++n) {
            if (!nodes[n].contains("children")) continue;
            const json& children = nodes[n]["children"];
            for (size_t k = 0; k < children.size(); ++k) {
                size_t c = size_t(children[k].get<double>());
                if (parent[c] >= 0)
                    fail(fmt::format("nodes[{}].children[{}]", n, k), children[k],
                         fmt::format(
                             "node {} is already a child of node {}, and a node has at most one parent", c,
                             parent[c]));
                parent[c] = long(n);
            }
        }
        // each node has at most one parent: a cycle is a walk up the parents that comes back
        std::vector<int> state(nodes.size(), 0);  // 0 not seen, 1 on this walk, 2 done
        for (size_t start = 0; start < nodes.size(); ++start) {
            std::vector<size_t> walk;
            long v = long(start);
            while (v >= 0 && state[size_t(v)] == 0) {
                state[size_t(v)] = 1;
                walk.push_back(size_t(v));
                v = parent[size_t(v)];
            }
            if (v >= 0 && state[size_t(v)] == 1) {
                size_t first = size_t(std::find(walk.begin(), walk.end(), size_t(v)) - walk.begin());
                std::string chain = std::to_string(v);  // from a node to its child, and on to itself
                for (size_t i = walk.size(); i-- > first;) chain += " > " + std::to_string(walk[i]);
                size_t p = size_t(parent[size_t(v)]);
                const json& children = nodes[p]["children"];
                size_t k = size_t(std::find(children.begin(), children.end(), json(v)) - children.begin());
                fail(fmt::format("nodes[{}].children[{}]", p, k), children[k],
                     p == size_t(v)
                         ? "makes the node its own child, a cycle; the node hierarchy must be trees"
                         : fmt::format("makes a cycle of children, {}; the node hierarchy must be trees",
                                       chain));
            }
            for (size_t w : walk) state[w] = 2;
        }
        const json& scenes = array_at("scenes");
        for (size_t s = 0; s < scenes.size(); ++s) {
            if (!scenes[s].contains("nodes")) continue;
            const json& roots = scenes[s]["nodes"];
            for (size_t k = 0; k < roots.size(); ++k) {
                size_t r = size_t(roots[k].get<double>());
                if (parent[r] >= 0)
                    fail(fmt::format("scenes[{}].nodes[{}]", s, k), roots[k],
                         fmt::format("node {} is a child of node {}, and a scene lists only root nodes", r,
                                     parent[r]));
            }
        }
    }

    // KHR_lights_punctual README: innerConeAngle "Must be ... less than outerConeAngle"
    void check_spot_cones() const {
        const json& lights = array_at("extensions.KHR_lights_punctual.lights");
        for (size_t i = 0; i < lights.size(); ++i) {
            if (!lights[i].contains("spot")) continue;
            const json& spot = lights[i]["spot"];
            double inner = number(spot, "innerConeAngle", 0), outer = number(spot, "outerConeAngle", pi / 4);
            if (!(inner < outer))
                fail(fmt::format("extensions.KHR_lights_punctual.lights[{}].spot.innerConeAngle", i),
                     spot.value("innerConeAngle", json(0)),
                     fmt::format("must be less than outerConeAngle, {}", number_text(outer)));
        }
    }

    // section 3.12: "All values in extensionsRequired MUST also exist in extensionsUsed."
    void check_required_extensions() const {
        const json& required = array_at("extensionsRequired");
        const json& used = array_at("extensionsUsed");
        for (size_t i = 0; i < required.size(); ++i)
            if (std::find(used.begin(), used.end(), required[i]) == used.end())
                fail(fmt::format("extensionsRequired[{}]", i), required[i],
                     "must also be listed in extensionsUsed");
    }
};

}  // namespace

const std::vector<gltf_rule>& gltf_rules() {
    static const std::vector<gltf_rule> rules = make_rules();
    return rules;
}

std::vector<std::string> gltf_fields(const json& doc, const std::string& pattern) {
    std::vector<std::string> paths;
    for (const field& f : expand(doc, parse_pattern(pattern))) paths.push_back(f.path);
    return paths;
}

void check_gltf_bounds(const std::string& file, const json& doc) {
    if (!doc.is_object()) return;
    checker c{file, doc};
    // the table first: the rules between fields read only fields it has passed
    for (const gltf_rule& rule : gltf_rules()) c.check_rule(rule);
    c.check_camera_projections();
    c.check_views_in_buffers();
    c.check_accessor_layouts();
    c.check_primitives();
    c.check_node_matrices();
    c.check_node_hierarchy();
    c.check_spot_cones();
    c.check_required_extensions();
}

}  // namespace iblab
