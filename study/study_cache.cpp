// The study's reference cache: a folder per key under the cache directory, holding the halves,
// the direct renders with their layers, the ladder and what was measured. Written to a temporary
// folder and renamed, so that a killed study never leaves half a reference under a key.
#include "study/study_cache.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/output_files.h"
#include "core/version.h"
#include "renderer/build_identity.h"

namespace iblab {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// FNV-1a, 64 bits: a cache key, not a cryptographic hash.
struct fnv1a {
    uint64_t state = 0xcbf29ce484222325ull;
    void add(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) state = (state ^ p[i]) * 0x100000001b3ull;
    }
    void add(const std::string& s) {
        add(s.data(), s.size());
        add("\0", 1);
    }
    void add_file(const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw error(path, "cannot read it to key the reference cache");
        std::vector<char> buffer(1 << 16);
        while (in) {
            in.read(buffer.data(), std::streamsize(buffer.size()));
            add(buffer.data(), size_t(in.gcount()));
        }
        add(path);
    }
};

// The files a .gltf names (buffers and images), relative to it; a .glb holds its own.
std::vector<std::string> gltf_files(const std::string& gltf) {
    std::vector<std::string> files{gltf};
    if (fs::path(gltf).extension() != ".gltf") return files;
    std::ifstream in(gltf);
    json j = json::parse(in, nullptr, false);
    if (!j.is_object()) return files;
    for (const char* key : {"buffers", "images"})
        for (const json& item : j.value(key, json::array()))
            if (item.is_object() && item.contains("uri") && item["uri"].is_string()) {
                std::string uri = item["uri"];
                if (!uri.starts_with("data:")) files.push_back((fs::path(gltf).parent_path() / uri).string());
            }
    return files;
}

}  // namespace

std::string default_cache_dir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return (fs::path(xdg) / "iblab" / "study").string();
    if (const char* home = std::getenv("HOME"); home && *home)
        return (fs::path(home) / ".cache" / "iblab" / "study").string();
    return "/tmp/iblab-cache/study";
}

std::string reference_cache_key(const std::string& card, const scene& s, const reference_options& o,
                                const std::vector<std::string>& farm_halves,
                                std::string_view build_identity) {
    fnv1a h;
    h.add_file(card);
    std::ifstream in(card);
    json j = json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("gltf") && j["gltf"].is_string())
        for (const std::string& f :
             gltf_files((fs::path(card).parent_path() / j["gltf"].get<std::string>()).string()))
            h.add_file(f);
    if (!s.env.file.empty() && fs::exists(s.env.file)) h.add_file(s.env.file);
    for (const std::string& f : farm_halves) h.add_file(f);
    h.add(fmt::format("{}x{} noise {} time {} depth {} direct {} max {} {} version {} renderer {}",
                      s.film.width, s.film.height, o.noise_target, o.time_budget, o.max_depth, o.direct_spp,
                      o.max_seconds, o.max_spp_per_half, IBLAB_VERSION, build_identity));
    return fmt::format("{:016x}", h.state);
}

namespace {

void write_direct(const std::string& path, const direct_half& d, const study_reference* ids) {
    std::vector<image_layer> layers{{"", &d.beauty},
                                    {"ao", &d.ao},
                                    {"irradiance", &d.irradiance},
                                    {"visible_irradiance", &d.visible_irradiance},
                                    {"albedo", &d.albedo}};
    if (ids) {
        layers.push_back({"material_id", &ids->material_id});
        layers.push_back({"mesh_id", &ids->mesh_id});
    }
    write_exr(path, layers);
}

image layer_of(const std::string& path, const std::string& name) {
    std::optional<image> img = read_layer(path, name);
    if (!img) throw error(path, "the cached reference has no layer '" + name + "'");
    return *img;
}

direct_half read_direct(const std::string& path) {
    return {layer_of(path, ""), layer_of(path, "ao"), layer_of(path, "irradiance"),
            layer_of(path, "visible_irradiance"), layer_of(path, "albedo")};
}

}  // namespace

std::optional<study_reference> read_cached_reference(const std::string& folder) {
    std::ifstream in(fs::path(folder) / "meta.json");
    if (!in) return std::nullopt;
    json meta = json::parse(in, nullptr, false);
    if (!meta.is_object() || meta.value("version", "") != IBLAB_VERSION ||
        meta.value("renderer_build", "") != renderer_build_identity())
        return std::nullopt;
    try {
        study_reference r;
        auto file = [&](const std::string& name) { return (fs::path(folder) / name).string(); };
        r.half_a = layer_of(file("path_a.exr"), "");
        r.half_b = layer_of(file("path_b.exr"), "");
        r.spp_per_half = meta.at("spp_per_half");
        r.seconds = meta.at("seconds");
        r.noise = meta.at("noise");
        r.direct_a = read_direct(file("direct_a.exr"));
        r.direct_b = read_direct(file("direct_b.exr"));
        r.material_id = layer_of(file("direct_a.exr"), "material_id");
        r.mesh_id = layer_of(file("direct_a.exr"), "mesh_id");
        r.direct_spp = meta.at("direct_spp");
        r.direct_seconds = meta.at("direct_seconds");
        r.farm_plan = meta.value("farm_plan", "");
        r.farm_halves = meta.value("farm_halves", std::vector<std::string>{});
        for (const json& step : meta.at("ladder"))
            r.ladder.push_back({step.at("spp"), step.at("seconds"),
                                layer_of(file(fmt::format("ladder_{}.exr", step.at("spp").get<int>())), "")});
        return r;
    } catch (const std::exception& e) {
        warn(fmt::format("{}: ignoring a damaged cached reference ({})", folder, e.what()));
        return std::nullopt;
    }
}

void write_cached_reference(const std::string& folder, const study_reference& r) {
    fs::path final_path(folder), temp = final_path;
    temp += fmt::format(".tmp{}", ::getpid());
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    fs::create_directories(temp);
    try {
        auto file = [&](const std::string& name) { return (temp / name).string(); };
        write_exr(file("path_a.exr"), {{"", &r.half_a}});
        write_exr(file("path_b.exr"), {{"", &r.half_b}});
        write_direct(file("direct_a.exr"), r.direct_a, &r);
        write_direct(file("direct_b.exr"), r.direct_b, nullptr);
        json ladder = json::array();
        for (const ladder_step& step : r.ladder) {
            write_exr(file(fmt::format("ladder_{}.exr", step.spp)), {{"", &step.beauty}});
            ladder.push_back({{"spp", step.spp}, {"seconds", step.seconds}});
        }
        json meta = {{"version", IBLAB_VERSION},
                     {"renderer_build", renderer_build_identity()},
                     {"key", r.cache_key},
                     {"spp_per_half", r.spp_per_half},
                     {"seconds", r.seconds},
                     {"noise", r.noise},
                     {"direct_spp", r.direct_spp},
                     {"direct_seconds", r.direct_seconds},
                     {"farm_plan", r.farm_plan},
                     {"farm_halves", r.farm_halves},
                     {"ladder", ladder}};
        write_text(file("meta.json"), meta.dump(2) + "\n");
        fs::remove_all(final_path, ignored);
        fs::rename(temp, final_path);
    } catch (const std::exception& e) {
        fs::remove_all(temp, ignored);
        warn(fmt::format("{}: could not cache the reference ({})", folder, e.what()));
    }
}

}  // namespace iblab
