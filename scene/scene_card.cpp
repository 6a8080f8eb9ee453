// The scene card of CONVENTIONS.md section 5, or a glTF with --env.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "scene/scene.h"

namespace iblab {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

bool is_gltf(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    return ext == ".gltf" || ext == ".glb";
}

void reject_unknown_keys(const std::string& path, const json& object, const std::set<std::string>& known,
                         const std::string& where) {
    std::string unknown;
    for (const auto& [key, value] : object.items())
        if (!known.count(key)) unknown += (unknown.empty() ? "" : ", ") + ("'" + key + "'");
    if (!unknown.empty())
        throw error(path, fmt::format("unknown key{} {}{}", unknown.find(',') != std::string::npos ? "s" : "",
                                      unknown, where));
}

template <typename T>
T get(const std::string& path, const json& object, const char* key, T fallback, const char* where) {
    if (!object.contains(key)) return fallback;
    if constexpr (std::is_same_v<T, int>) {  // not 3.5, not 1e12 (out of int's range)
        const json& v = object.at(key);
        if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<uint64_t>() > INT32_MAX) ||
            (!v.is_number_unsigned() && (v.get<int64_t>() > INT32_MAX || v.get<int64_t>() < INT32_MIN)))
            throw error(path, fmt::format("'{}'{} must be an integer", key, where));
    }
    try {
        return object.at(key).get<T>();
    } catch (const json::exception&) {
        throw error(path, fmt::format("'{}'{} has the wrong type", key, where));
    }
}

vec3 get_vec3(const std::string& path, const json& object, const char* key, vec3 fallback) {
    auto v = get<std::vector<float>>(path, object, key, {fallback.x, fallback.y, fallback.z}, " in camera");
    if (v.size() != 3) throw error(path, fmt::format("camera '{}' needs three numbers", key));
    return {v[0], v[1], v[2]};
}

camera default_camera(const scene& s) {
    // Frame the bounds from +Z, looking down -Z, with a 40 degree field of view.
    auto [lo, hi] = scene_bounds(s);
    vec3 centre = (lo + hi) * 0.5f;
    float radius = length(hi - lo) * 0.5f, yfov = 40 * pi / 180;
    float distance = radius / std::sin(yfov / 2);
    return look_at(centre + vec3{0, 0, distance}, centre, {0, 1, 0}, yfov);
}

camera card_camera(const std::string& path, const json& card, const gltf_content& content, const scene& s) {
    if (!card.contains("camera")) return content.cameras.empty() ? default_camera(s) : content.cameras[0];
    const json& c = card["camera"];
    if (c.is_number_integer()) {
        int64_t index64 = c.is_number_unsigned() ? int64_t(std::min<uint64_t>(c.get<uint64_t>(), INT32_MAX))
                                                 : c.get<int64_t>();
        int index = int(std::clamp<int64_t>(index64, -1, INT32_MAX));
        if (index < 0 || size_t(index) >= content.cameras.size())
            throw error(path, fmt::format("camera {} does not exist ({} in the glTF)", index,
                                          content.cameras.size()));
        return content.cameras[size_t(index)];
    }
    if (!c.is_object()) throw error(path, "'camera' must be a glTF camera index or an object");
    reject_unknown_keys(path, c, {"eye", "target", "up", "yfov_deg"}, " in camera");
    if (!c.contains("eye") || !c.contains("target")) throw error(path, "camera needs 'eye' and 'target'");
    vec3 eye = get_vec3(path, c, "eye", {}), target = get_vec3(path, c, "target", {});
    vec3 up = get_vec3(path, c, "up", {0, 1, 0});
    float yfov = get<float>(path, c, "yfov_deg", 40, " in camera");
    if (!(yfov > 0 && yfov < 180)) throw error(path, "camera 'yfov_deg' must be in (0, 180)");
    if (length(cross(target - eye, up)) == 0) throw error(path, "camera 'up' is parallel to the view");
    return look_at(eye, target, up, yfov * pi / 180);
}

}  // namespace

std::array<vec3, 2> mesh_bounds(const mesh& m) {
    vec3 lo(INFINITY), hi(-INFINITY);
    for (vec3 p : m.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    return {lo, hi};
}

std::array<vec3, 2> scene_bounds(const scene& s) {
    vec3 lo(INFINITY), hi(-INFINITY);
    for (const mesh& m : s.meshes) {
        auto [mlo, mhi] = mesh_bounds(m);
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], mlo[k]), hi[k] = std::max(hi[k], mhi[k]);
    }
    return {lo, hi};
}

scene load_scene(const scene_request& request) {
    const std::string& path = request.path;
    if (!fs::exists(path)) throw error(path, "no such file");
    json card = json::object();
    fs::path base = fs::path(path).parent_path();
    std::string gltf_path = path;
    if (!is_gltf(path)) {
        std::ifstream in(path);
        try {
            card = json::parse(in);
        } catch (const json::exception& e) {
            throw error(path, fmt::format("not a scene card (JSON): {}", e.what()));
        }
        if (!card.is_object()) throw error(path, "a scene card is a JSON object");
        reject_unknown_keys(path, card, {"gltf", "environment", "camera", "film"}, "");
        if (!card.contains("gltf")) throw error(path, "the card needs 'gltf'");
        gltf_path = (base / get<std::string>(path, card, "gltf", "", "")).string();
        if (!fs::exists(gltf_path)) throw error(path, "glTF file '" + gltf_path + "' does not exist");
    }

    scene s;
    s.source = path;
    gltf_content content = load_gltf(gltf_path);
    s.meshes = std::move(content.meshes);
    s.materials = std::move(content.materials);
    s.textures = std::move(content.textures);
    s.lights = std::move(content.lights);
    s.camera = card_camera(path, card, content, s);

    json film = card.value("film", json::object());
    if (!film.is_object()) throw error(path, "'film' must be an object");
    reject_unknown_keys(path, film, {"width", "height"}, " in film");
    s.film.width = request.width.value_or(get<int>(path, film, "width", 640, " in film"));
    s.film.height = request.height.value_or(get<int>(path, film, "height", 480, " in film"));
    if (s.film.width <= 0 || s.film.height <= 0 || s.film.width > 16384 || s.film.height > 16384)
        throw error(path, fmt::format("film size {}x{} is out of range", s.film.width, s.film.height));

    json env = card.value("environment", json::object());
    if (!env.is_object()) throw error(path, "'environment' must be an object");
    reject_unknown_keys(path, env, {"file", "format", "intensity", "rotation_deg"}, " in environment");
    std::string env_file = request.env_file;
    if (env_file.empty()) {
        if (!env.contains("file"))
            throw error(
                path, is_gltf(path) ? "a glTF scene needs --env FILE" : "the card has no environment 'file'");
        env_file = (base / get<std::string>(path, env, "file", "", " in environment")).string();
    }
    float intensity = get<float>(path, env, "intensity", 1, " in environment");
    float rotation = get<float>(path, env, "rotation_deg", 0, " in environment");
    if (!std::isfinite(intensity) || intensity < 0) throw error(path, "environment 'intensity' must be >= 0");
    if (!std::isfinite(rotation)) throw error(path, "environment 'rotation_deg' must be finite");
    s.env = load_envmap(env_file, get<std::string>(path, env, "format", "auto", " in environment"), intensity,
                        rotation);
    return s;
}

}  // namespace iblab
