// glTF 2.0 through tinygltf: every triangle primitive of the default scene in world space,
// with the materials of CONVENTIONS.md section 4. Anything else is ignored with one warning
// per kind.
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <fmt/core.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "scene/dispersion.h"
#include "scene/gltf_bounds.h"
#include "scene/scene.h"

namespace iblab {

namespace {

struct loader {
    const std::string& path;
    const tinygltf::Model& model;
    gltf_content out;
    std::map<std::string, int> ignored;   // kind -> count, reported once each
    std::map<int, int> texture_of_image;  // glTF texture index -> our texture index
    int default_material = -1;

    [[noreturn]] void fail(const std::string& problem) const { throw error(path, problem); }
    void ignore(const std::string& kind) { ++ignored[kind]; }

    // A view of an accessor's elements: base pointer, stride, count, component type.
    struct view {
        const unsigned char* data;
        size_t stride, count;
        int component_type;
        bool normalized;
    };

    view accessor_view(int index, int components, const char* what) const {
        if (index < 0 || size_t(index) >= model.accessors.size())
            fail(fmt::format("{}: accessor {} does not exist", what, index));
        const tinygltf::Accessor& a = model.accessors[size_t(index)];
        if (a.sparse.isSparse) fail(fmt::format("{}: sparse accessors are not supported", what));
        if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != components)
            fail(fmt::format("{}: accessor {} has {} components, expected {}", what, index,
                             tinygltf::GetNumComponentsInType(uint32_t(a.type)), components));
        if (a.bufferView < 0 || size_t(a.bufferView) >= model.bufferViews.size())
            fail(fmt::format("{}: accessor {} has no buffer view", what, index));
        const tinygltf::BufferView& bv = model.bufferViews[size_t(a.bufferView)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
            fail(fmt::format("{}: buffer view {} has no buffer", what, a.bufferView));
        const tinygltf::Buffer& buffer = model.buffers[size_t(bv.buffer)];
        size_t element =
            size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) * size_t(components);
        size_t stride = bv.byteStride ? bv.byteStride : element;
        size_t begin = bv.byteOffset + a.byteOffset;
        if (a.count > 0 && (begin + stride * (a.count - 1) + element > bv.byteOffset + bv.byteLength ||
                            bv.byteOffset + bv.byteLength > buffer.data.size()))
            fail(fmt::format("{}: accessor {} reads past the end of its buffer", what, index));
        return {buffer.data.data() + begin, stride, a.count, a.componentType, a.normalized};
    }

    template <typename T>
    std::vector<T> read_floats(int index, const char* what) const {
        constexpr int n = sizeof(T) / sizeof(float);
        view v = accessor_view(index, n, what);
        std::vector<T> result(v.count);
        for (size_t i = 0; i < v.count; ++i) {
            const unsigned char* p = v.data + i * v.stride;
            float* dst = reinterpret_cast<float*>(&result[i]);
            for (int c = 0; c < n; ++c) {
                switch (v.component_type) {
                    case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&dst[c], p + 4 * c, 4); break;
                    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: dst[c] = float(p[c]) / 255.0f; break;
                    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                        uint16_t x;
                        std::memcpy(&x, p + 2 * c, 2);
                        dst[c] = float(x) / 65535.0f;
                        break;
                    }
                    default: fail(fmt::format("{}: unsupported component type {}", what, v.component_type));
                }
                if (!std::isfinite(dst[c])) fail(fmt::format("{}: element {} is not finite", what, i));
            }
        }
        return result;
    }

    // `where` names the primitive's indices by their JSON path (meshes[0].primitives[1].indices).
    std::vector<uint32_t> read_indices(int index, const std::string& where) const {
        view v = accessor_view(index, 1, "indices");
        std::vector<uint32_t> result(v.count);
        uint32_t restart = 0;  // the type's largest value, which glTF forbids in indices
        const char* type = "";
        for (size_t i = 0; i < v.count; ++i) {
            const unsigned char* p = v.data + i * v.stride;
            switch (v.component_type) {
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                    result[i] = p[0], restart = 0xff, type = "UNSIGNED_BYTE";
                    break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    uint16_t x;
                    std::memcpy(&x, p, 2);
                    result[i] = x, restart = 0xffff, type = "UNSIGNED_SHORT";
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                    std::memcpy(&result[i], p, 4);
                    restart = 0xffffffff, type = "UNSIGNED_INT";
                    break;
                default: fail(fmt::format("indices: unsupported component type {}", v.component_type));
            }
            // section 3.7.2.1: "indices accessor MUST NOT contain the maximum possible value"
            if (result[i] == restart)
                fail(fmt::format(
                    "{} = {}: element {} of accessors[{}] is {}, the primitive restart value of {}, "
                    "which indices must not hold",
                    where, index, i, index, restart, type));
        }
        return result;
    }

    static vec3 color3(const std::vector<double>& c, vec3 fallback) {
        return c.size() >= 3 ? vec3{float(c[0]), float(c[1]), float(c[2])} : fallback;
    }

    static double extension_number(const tinygltf::ExtensionMap& ext, const char* name, const char* key,
                                   double fallback) {
        auto it = ext.find(name);
        if (it == ext.end() || !it->second.Has(key)) return fallback;
        return it->second.Get(key).GetNumberAsDouble();
    }

    int load_texture(int gltf_texture) {
        if (auto it = texture_of_image.find(gltf_texture); it != texture_of_image.end()) return it->second;
        if (gltf_texture < 0 || size_t(gltf_texture) >= model.textures.size())
            fail(fmt::format("texture {} does not exist", gltf_texture));
        const tinygltf::Texture& t = model.textures[size_t(gltf_texture)];
        if (t.source < 0 || size_t(t.source) >= model.images.size())
            fail(fmt::format("texture {} has no image", gltf_texture));
        const tinygltf::Image& img = model.images[size_t(t.source)];
        if (img.width <= 0 || img.height <= 0 || img.image.empty())
            fail(fmt::format("image {} ('{}') could not be decoded", t.source, img.uri));
        texture tex;
        tex.width = img.width;
        tex.height = img.height;
        int channels = img.component, bytes = img.bits / 8;
        if (size_t(tex.width) * tex.height * channels * bytes != img.image.size())
            fail(fmt::format("image {} has an unexpected size", t.source));
        tex.texels.resize(size_t(tex.width) * tex.height);
        for (size_t i = 0; i < tex.texels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                size_t at = (i * channels + size_t(std::min(c, channels >= 3 ? c : 0))) * bytes;
                float encoded = bytes == 2 ? float(img.image[at] | (img.image[at + 1] << 8)) / 65535.0f
                                           : float(img.image[at]) / 255.0f;
                // base colour textures are sRGB-encoded
                tex.texels[i][c] =
                    encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
            }
        if (t.sampler >= 0 && size_t(t.sampler) < model.samplers.size()) {
            const tinygltf::Sampler& s = model.samplers[size_t(t.sampler)];
            auto wrap = [](int mode) {
                return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? texture::wrap::clamp
                       : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? texture::wrap::mirrored_repeat
                                                                       : texture::wrap::repeat;
            };
            tex.wrap_s = wrap(s.wrapS);
            tex.wrap_t = wrap(s.wrapT);
            tex.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
        }
        out.textures.push_back(std::move(tex));
        return texture_of_image[gltf_texture] = int(out.textures.size()) - 1;
    }

    material load_material(const tinygltf::Material& m) {
        material result;
        result.name = m.name;
        const auto& pbr = m.pbrMetallicRoughness;
        result.base_color = color3(pbr.baseColorFactor, vec3(1));
        if (pbr.baseColorTexture.index >= 0) {
            if (pbr.baseColorTexture.texCoord != 0)
                ignore("base colour textures on TEXCOORD_1+");
            else
                result.base_color_texture = load_texture(pbr.baseColorTexture.index);
        }
        if (pbr.metallicRoughnessTexture.index >= 0) ignore("metallicRoughnessTexture");
        if (m.normalTexture.index >= 0) ignore("normalTexture");
        if (m.occlusionTexture.index >= 0) ignore("occlusionTexture");
        if (m.emissiveTexture.index >= 0 || max_component(color3(m.emissiveFactor, vec3(0))) > 0)
            ignore("emission");
        if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty()) ignore("alphaMode " + m.alphaMode);
        for (const auto& [name, value] : m.extensions) {
            // A volume makes transmission a refracting solid, which is what we render; a
            // specular factor of 0 is what makes a non-metal purely Lambertian.
            bool understood = name == "KHR_materials_transmission" || name == "KHR_materials_ior" ||
                              name == "KHR_materials_dispersion" ||
                              (name == "KHR_materials_volume" && !value.Has("attenuationDistance")) ||
                              (name == "KHR_materials_specular" && value.Has("specularFactor") &&
                               value.Get("specularFactor").GetNumberAsDouble() == 0);
            if (!understood) ignore(name);
        }
        double transmission =
            extension_number(m.extensions, "KHR_materials_transmission", "transmissionFactor", 0);
        result.ior = float(extension_number(m.extensions, "KHR_materials_ior", "ior", 1.5));
        result.abbe = abbe_from_dispersion(
            float(extension_number(m.extensions, "KHR_materials_dispersion", "dispersion", 0)));
        if (!std::isfinite(result.ior) || result.ior <= 0)
            fail(fmt::format("material '{}': ior {} is not a positive number", m.name, result.ior));
        if (transmission > 0) {
            result.type = material_type::dielectric;
            if (result.ior < 1) fail(fmt::format("material '{}': ior {} is below 1", m.name, result.ior));
            if (result.ior == 1) result.abbe = 0;
        } else if (pbr.metallicFactor >= 0.5) {
            result.type = pbr.roughnessFactor > 0 ? material_type::glossy : material_type::mirror;
            float roughness = float(std::min(pbr.roughnessFactor, 1.0));
            result.alpha = roughness * roughness;
        }
        return result;
    }

    int default_material_index() {
        if (default_material < 0) {
            material m;
            m.name = "(no material)";
            out.materials.push_back(m);
            default_material = int(out.materials.size()) - 1;
        }
        return default_material;
    }

    void add_primitive(const tinygltf::Primitive& prim, const mat4& world, const std::string& name,
                       int gltf_mesh, int gltf_primitive) {
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
            ignore(fmt::format("primitives of mode {} (only triangles are rendered)", prim.mode));
            return;
        }
        auto attribute = [&](const char* key) {
            auto it = prim.attributes.find(key);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        if (attribute("POSITION") < 0) fail(name + ": primitive without POSITION");
        if (!prim.targets.empty()) ignore("morph targets");
        for (const auto& [key, accessor] : prim.attributes)
            if (key != "POSITION" && key != "NORMAL" && key != "TEXCOORD_0" &&
                key != "_AO")  // _AO: for approx
                ignore("attribute " + key);

        mesh m;
        m.name = name;
        m.gltf_mesh = gltf_mesh;
        m.gltf_primitive = gltf_primitive;
        for (vec3 p : read_floats<vec3>(attribute("POSITION"), "POSITION"))
            m.positions.push_back(transform_point(world, p));
        if (attribute("NORMAL") >= 0) {
            for (vec3 n : read_floats<vec3>(attribute("NORMAL"), "NORMAL")) {
                vec3 w = transform_normal(world, n);
                float len = length(w);
                m.normals.push_back(len > 0 ? w / len : vec3(0));
            }
            if (m.normals.size() != m.positions.size()) fail(name + ": NORMAL and POSITION differ in count");
        }
        if (attribute("TEXCOORD_0") >= 0) {
            for (vec2 uv : read_floats<vec2>(attribute("TEXCOORD_0"), "TEXCOORD_0")) m.uvs.push_back(uv);
            if (m.uvs.size() != m.positions.size()) fail(name + ": TEXCOORD_0 and POSITION differ in count");
        }
        std::vector<uint32_t> indices;
        if (prim.indices >= 0) {
            indices = read_indices(
                prim.indices, fmt::format("meshes[{}].primitives[{}].indices", gltf_mesh, gltf_primitive));
        } else {
            indices.resize(m.positions.size());
            for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
        }
        if (indices.size() % 3 != 0) fail(name + ": triangle list length is not a multiple of 3");
        for (vec3 p : m.positions)
            if (!is_finite(p)) fail(name + ": a vertex is not finite in world space (its node's transform)");
        bool mirrored = determinant3(world) < 0;  // keep counter-clockwise = front
        for (size_t i = 0; i < indices.size(); i += 3) {
            for (size_t k = 0; k < 3; ++k)
                if (indices[i + k] >= m.positions.size())
                    fail(fmt::format("{}: index {} out of range ({} vertices)", name, indices[i + k],
                                     m.positions.size()));
            // a triangle without area has no surface to hit: skipped, counted in a warning
            vec3 a = m.positions[indices[i]], b = m.positions[indices[i + 1]],
                 c = m.positions[indices[i + 2]];
            if (!(length(cross(b - a, c - a)) > 0)) {
                ++out.degenerate_triangles;
                continue;
            }
            if (mirrored)
                m.triangles.push_back({indices[i], indices[i + 2], indices[i + 1]});
            else
                m.triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
        }
        if (m.triangles.empty()) return;  // nothing but degenerate triangles
        if (prim.material >= 0) {
            if (size_t(prim.material) >= model.materials.size()) fail(name + ": material does not exist");
            m.material = prim.material;
        } else {
            m.material = default_material_index();
        }
        out.meshes.push_back(std::move(m));
    }

    static mat4 local_transform(const tinygltf::Node& node) {
        mat4 m;
        if (node.matrix.size() == 16) {
            for (int i = 0; i < 16; ++i) m.m[size_t(i)] = node.matrix[size_t(i)];
            return m;
        }
        mat4 t, r, s;
        if (node.translation.size() == 3)
            for (int i = 0; i < 3; ++i) t(i, 3) = node.translation[size_t(i)];
        if (node.rotation.size() == 4) {
            double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
            double len = std::sqrt(x * x + y * y + z * z + w * w);
            if (len > 0) x /= len, y /= len, z /= len, w /= len;
            r(0, 0) = 1 - 2 * (y * y + z * z), r(0, 1) = 2 * (x * y - z * w), r(0, 2) = 2 * (x * z + y * w);
            r(1, 0) = 2 * (x * y + z * w), r(1, 1) = 1 - 2 * (x * x + z * z), r(1, 2) = 2 * (y * z - x * w);
            r(2, 0) = 2 * (x * z - y * w), r(2, 1) = 2 * (y * z + x * w), r(2, 2) = 1 - 2 * (x * x + y * y);
        }
        if (node.scale.size() == 3)
            for (int i = 0; i < 3; ++i) s(i, i) = node.scale[size_t(i)];
        return t * r * s;
    }

    void add_light(const tinygltf::Node& node, const mat4& world) {
        auto it = node.extensions.find("KHR_lights_punctual");
        if (it == node.extensions.end() || !it->second.Has("light")) return;
        int index = it->second.Get("light").GetNumberAsInt();
        if (index < 0 || size_t(index) >= model.lights.size())
            fail(fmt::format("light {} does not exist", index));
        const tinygltf::Light& l = model.lights[size_t(index)];
        punctual_light light;
        light.intensity = color3(l.color, vec3(1)) * float(l.intensity);
        if (l.type == "directional") {
            light.type = punctual_light::kind::directional;
            light.direction = normalize(transform_vector(world, {0, 0, -1}));
        } else if (l.type == "point") {
            light.type = punctual_light::kind::point;
            light.position = transform_point(world, {0, 0, 0});
        } else {
            ignore("lights of type " + l.type);
            return;
        }
        if (l.range > 0) ignore("light range");
        out.lights.push_back(light);
    }

    // The node's meshes, camera and light; returns its world transform.
    mat4 add_node(int index, const mat4& parent) {
        if (index < 0 || size_t(index) >= model.nodes.size())
            fail(fmt::format("node {} does not exist", index));
        const tinygltf::Node& node = model.nodes[size_t(index)];
        mat4 world = parent * local_transform(node);
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model.meshes.size())
                fail(fmt::format("mesh {} does not exist", node.mesh));
            const tinygltf::Mesh& gm = model.meshes[size_t(node.mesh)];
            for (size_t p = 0; p < gm.primitives.size(); ++p)
                add_primitive(gm.primitives[p], world,
                              fmt::format("{}[{}]", gm.name.empty() ? node.name : gm.name, p), node.mesh,
                              int(p));
        }
        if (node.skin >= 0) ignore("skins");
        if (node.camera >= 0 && size_t(node.camera) < out.cameras.size()) {
            const tinygltf::Camera& c = model.cameras[size_t(node.camera)];
            if (c.type == "perspective") {
                vec3 eye = transform_point(world, {0, 0, 0});
                vec3 forward = transform_vector(world, {0, 0, -1});
                vec3 up = transform_vector(world, {0, 1, 0});
                out.cameras[size_t(node.camera)] = look_at(eye, eye + forward, up, float(c.perspective.yfov));
            } else {
                ignore("orthographic cameras");
            }
        }
        add_light(node, world);
        return world;
    }

    // A scene's nodes and their children, depth first, each node before its children and
    // children in their order. The hierarchy is a set of trees (check_gltf_bounds held it to
    // that), however deep: the walk keeps its own stack, not the call stack.
    void add_scene(const std::vector<int>& roots) {
        std::vector<std::pair<int, mat4>> stack;
        for (auto root = roots.rbegin(); root != roots.rend(); ++root) stack.push_back({*root, mat4{}});
        for (size_t visits = 0; !stack.empty(); ++visits) {
            if (visits == model.nodes.size()) fail("the node hierarchy is not a set of trees");
            auto [index, parent] = stack.back();
            stack.pop_back();
            mat4 world = add_node(index, parent);
            const std::vector<int>& children = model.nodes[size_t(index)].children;
            for (auto child = children.rbegin(); child != children.rend(); ++child)
                stack.push_back({*child, world});
        }
    }
};

namespace fs = std::filesystem;

// The files a glTF may read: those inside its own folder (a scene may not read ../../etc/passwd).
// tinygltf tries a URI against more than one folder; a candidate outside is never read, and named
// in the error if no candidate inside was found.
struct scene_folder {
    fs::path root;        // canonical
    std::string refused;  // the first existing file outside the folder that a URI named

    bool inside(const std::string& file) const {
        std::error_code ec;
        fs::path p = fs::weakly_canonical(fs::absolute(file), ec);
        if (ec) return false;
        auto [end, _] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
        return end == root.end();
    }
    static bool exists(const std::string& file, void* user) {
        auto* self = static_cast<scene_folder*>(user);
        if (!tinygltf::FileExists(file, nullptr)) return false;
        if (self->inside(file)) return true;
        if (self->refused.empty()) self->refused = file;
        return false;
    }
    static std::string expand(const std::string& file, void*) { return file; }  // no ~, no $VAR
    static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& file, void* user) {
        auto* self = static_cast<scene_folder*>(user);
        if (!self->inside(file)) {
            if (self->refused.empty()) self->refused = file;
            if (err) *err += "refused to read '" + file + "' outside the scene's folder\n";
            return false;
        }
        return tinygltf::ReadWholeFile(out, err, file, nullptr);
    }
    static bool write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
        return false;
    }
};

// The glTF's own JSON (a .glb's first chunk), or null when it cannot be read: tinygltf then
// reports what is wrong.
nlohmann::json gltf_json(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
        uint32_t length;
        std::memcpy(&length, bytes.data() + 12, 4);
        if (length > bytes.size() - 20) return nullptr;
        bytes = bytes.substr(20, length);
    }
    return nlohmann::json::parse(bytes, nullptr, false);
}

std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uri[i + 1]) && std::isxdigit(uri[i + 2])) {
            out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

// Refuses a buffer or image URI that names a file outside the scene's folder, before reading any.
void check_uris(const std::string& path, const nlohmann::json& doc, const scene_folder& folder) {
    if (!doc.is_object()) return;
    for (const char* key : {"buffers", "images"}) {
        if (!doc.contains(key) || !doc[key].is_array()) continue;
        for (const nlohmann::json& item : doc[key]) {
            if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
            std::string uri = item["uri"];
            if (uri.rfind("data:", 0) == 0) continue;
            fs::path file(percent_decoded(uri));
            if (file.is_absolute() || !folder.inside((folder.root / file).string()))
                throw error(path, fmt::format("refused to read '{}': a buffer or image URI may not leave the "
                                              "scene's folder",
                                              uri));
        }
    }
}

// The extensions whose meaning iblab renders (or whose absence changes nothing it renders).
const std::set<std::string> supported_extensions = {"KHR_materials_transmission", "KHR_materials_ior",
                                                    "KHR_materials_dispersion",   "KHR_materials_volume",
                                                    "KHR_materials_specular",     "KHR_lights_punctual"};

}  // namespace

gltf_content load_gltf(const std::string& path) {
    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    std::string err, warning;
    scene_folder folder;
    {
        std::error_code ec;
        folder.root = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec);
    }
    // before tinygltf reads anything: the URIs, then every field's bounds (a JSON that does not
    // parse is left to tinygltf, which names what is wrong)
    nlohmann::json doc = gltf_json(path);
    check_uris(path, doc, folder);
    check_gltf_bounds(path, doc);
    gltf.SetFsCallbacks(
        {&scene_folder::exists, &scene_folder::expand, &scene_folder::read, &scene_folder::write, &folder});
    bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
    bool ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warning, path)
                     : gltf.LoadASCIIFromFile(&model, &err, &warning, path);
    if (!ok && !folder.refused.empty())
        throw error(path, fmt::format("refused to read '{}': a buffer or image URI may not leave the "
                                      "scene's folder",
                                      folder.refused));
    if (!ok) {
        std::string message = err.empty() ? "cannot load glTF" : err;
        while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
        for (char& c : message)
            if (c == '\n') c = ' ';
        throw error(path, message);
    }
    for (const std::string& name : model.extensionsRequired)
        if (!supported_extensions.count(name))
            throw error(
                path, fmt::format("the file requires the extension {}, which iblab does not support", name));
    loader l{path, model, {}, {}, {}};
    for (const tinygltf::Material& m : model.materials) l.out.materials.push_back(l.load_material(m));
    l.out.cameras.resize(model.cameras.size());
    for (size_t i = 0; i < model.cameras.size(); ++i)
        if (model.cameras[i].type == "perspective")
            l.out.cameras[i].yfov = float(model.cameras[i].perspective.yfov);
    if (model.scenes.empty()) throw error(path, "the file has no scene");
    int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (size_t(scene) >= model.scenes.size()) throw error(path, "the default scene does not exist");
    l.add_scene(model.scenes[size_t(scene)].nodes);
    if (l.out.degenerate_triangles > 0)
        warn(fmt::format("{}: skipped {} degenerate triangles (no area)", path, l.out.degenerate_triangles));
    if (l.out.meshes.empty()) throw error(path, "the default scene has no triangles");
    for (const auto& [kind, count] : l.ignored) warn(fmt::format("{}: ignored {} ({}x)", path, kind, count));
    return std::move(l.out);
}

}  // namespace iblab
