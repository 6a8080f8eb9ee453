#include "renderer/render_command.h"

#include <fmt/core.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/memory_limit.h"
#include "core/output_files.h"
#include "core/version.h"
#include "renderer/build_identity.h"
#include "renderer/bvh.h"
#include "scene/dispersion.h"

namespace iblab {

namespace fs = std::filesystem;

image preview_image(const image& linear) {
    image out(linear.width, linear.height, 3);
    for (size_t i = 0; i < out.data.size(); ++i) {
        float c = std::clamp(linear.data[i], 0.0f, 1.0f);
        out.data[i] = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
    }
    return out;
}

std::pair<int, int> parse_sample_range(const std::string& text) {
    int a = -1, b = -1;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%d:%d%c", &a, &b, &tail) != 2 || a < 0 || b <= a)
        throw error("--sample-range", fmt::format("expected A:B with 0 <= A < B, not '{}'", text));
    return {a, b};
}

namespace {

// FNV-1a over bytes.
struct fingerprint {
    uint64_t h = 1469598103934665603ull;
    void add(const void* data, size_t size) {
        auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
    }
    template <typename T>
    void add(const std::vector<T>& v) {
        add(v.data(), v.size() * sizeof(T));
    }
};

}  // namespace

std::string scene_fingerprint(const scene& s) {
    fingerprint f;
    for (const mesh& m : s.meshes) {
        f.add(m.positions);
        f.add(m.normals);
        f.add(m.uvs);
        f.add(m.triangles);
        f.add(&m.material, sizeof m.material);
    }
    for (const material& m : s.materials) {
        f.add(&m.type, sizeof m.type);
        f.add(&m.base_color, sizeof m.base_color);
        f.add(&m.ior, sizeof m.ior);
        f.add(&m.abbe, sizeof m.abbe);
        f.add(&m.alpha, sizeof m.alpha);
    }
    for (const texture& t : s.textures) f.add(t.texels);
    for (const punctual_light& l : s.lights) {
        f.add(&l.intensity, sizeof l.intensity);
        f.add(&l.position, sizeof l.position);
        f.add(&l.direction, sizeof l.direction);
    }
    f.add(&s.camera.position, sizeof s.camera.position);
    f.add(&s.camera.yfov, sizeof s.camera.yfov);
    f.add(s.env.texels);
    f.add(&s.env.rotation_deg, sizeof s.env.rotation_deg);
    return fmt::format("{:016x}", f.h);
}

namespace {

nlohmann::json render_info(const scene& s, const render_command_options& options,
                           const render_result& result) {
    const render_options& r = options.render;
    nlohmann::json aovs = nlohmann::json::array();
    for (aov_kind k : r.aovs) aovs.push_back(to_string(k));
    size_t triangles = 0;
    for (const mesh& m : s.meshes) triangles += m.triangles.size();
    // what the mesh_id and material_id layers' values name
    nlohmann::json materials = nlohmann::json::array(), meshes = nlohmann::json::array();
    for (const material& m : s.materials) materials.push_back(m.name);
    for (const mesh& m : s.meshes) {
        if (m.gltf_mesh < 0) continue;
        while (int(meshes.size()) <= m.gltf_mesh) meshes.push_back("");
        meshes[size_t(m.gltf_mesh)] = m.name.substr(0, m.name.rfind('['));  // the primitive's "name[p]"
    }
    return {
        {"program", "iblab render"},
        {"version", IBLAB_VERSION},
        {"renderer_build", renderer_build_identity()},
        {"scene", options.scene.path},
        {"environment",
         {{"file", s.env.file},
          {"layout", to_string(s.env.layout)},
          {"width", s.env.width},
          {"height", s.env.height},
          {"rotation_deg", s.env.rotation_deg},
          {"clamped_negative_texels", s.env.clamped_texels}}},
        {"film", {{"width", s.film.width}, {"height", s.film.height}}},
        {"triangles", triangles},
        {"options",
         {{"integrator", to_string(r.integrator)},
          {"light_sampling", to_string(r.light)},
          {"spp",
           r.spp == std::numeric_limits<int>::max() ? nlohmann::json("unbounded") : nlohmann::json(r.spp)},
          {"time_budget_s", r.time_budget},
          {"threads", r.threads},
          {"max_depth", r.max_depth},
          {"ao_distance",
           std::isfinite(r.ao_distance) ? nlohmann::json(r.ao_distance) : nlohmann::json("infinite")},
          {"aov", aovs}}},
        {"seed", r.seed},
        {"spp", result.spp},
        {"seconds", result.seconds},
        {"rays", result.rays},
        {"rays_per_second", result.seconds > 0 ? double(result.rays) / result.seconds : 0.0},
        {"samples_per_second",
         result.seconds > 0 ? double(result.spp) * s.film.width * s.film.height / result.seconds : 0.0},
        {"nonfinite_samples", result.nonfinite_samples},
        {"dispersion_wavelengths_nm", channel_wavelengths_nm},
        {"layers",
         "beauty in R, G, B; extra layers as <layer>.R/G/B, or <layer>.Y for depth, ao, mesh_id and "
         "material_id"},
        {"ids",
         {{"materials", materials},
          {"meshes", meshes},
          {"background", id_background},
          {"mixed", id_mixed},
          {"meaning", "mesh_id and material_id hold the glTF index that every sample of the pixel hit"}}},
    };
}

std::atomic<bool> interrupted{false};

extern "C" void on_sigint(int) {
    interrupted = true;
}

}  // namespace

nlohmann::json render_identity(const scene& s, const render_command_options& options) {
    const render_options& r = options.render;
    nlohmann::json aovs = nlohmann::json::array();
    for (aov_kind k : r.aovs) aovs.push_back(to_string(k));
    std::error_code ec;
    nlohmann::json identity = {
        {"scene", fs::weakly_canonical(fs::absolute(options.scene.path), ec).string()},
        {"fingerprint", scene_fingerprint(s)},
        {"film", {s.film.width, s.film.height}},
        {"seed", r.seed},
        {"spp", r.spp},
        {"integrator", to_string(r.integrator)},
        {"max_depth", r.max_depth},
        {"ao_distance", std::isfinite(r.ao_distance) ? nlohmann::json(r.ao_distance) : "infinite"},
        {"aovs", aovs}};
    // only when not the default, so that the identities of earlier renders still match
    if (r.light != light_sampling::mis) identity["light_sampling"] = to_string(r.light);
    return identity;
}

std::string identity_difference(const nlohmann::json& a, const nlohmann::json& b) {
    for (const auto& [key, value] : a.items())
        if (!b.contains(key) || b[key] != value) return key;
    for (const auto& [key, value] : b.items())
        if (!a.contains(key)) return key;
    return "";
}

render_command_result run_render(const render_command_options& options, const render_hooks& given) {
    fs::path out_path(options.output);
    if (out_path.extension() != ".exr") throw error(options.output, "the output must be an .exr file");
    const render_options& r = options.render;
    if (r.sample_end >= 0 && (r.sample_begin < 0 || r.sample_end <= r.sample_begin || r.sample_end > r.spp))
        throw error("--sample-range", fmt::format("{}:{} is not within the {} samples of --spp",
                                                  r.sample_begin, r.sample_end, r.spp));
    if (r.sample_end >= 0 && r.time_budget > 0)
        throw error("--sample-range", "a sample range renders every sample of it: no --time");
    scene s = load_scene(options.scene);
    check_outputs_apart({options.output, options.output + ".json", options.checkpoint},
                        {options.scene.path, s.env.file});
    check_memory(options.scene.path, fmt::format("a {}x{} render", s.film.width, s.film.height),
                 render_memory_bytes(s.film.width, s.film.height, r));
    nlohmann::json identity = render_identity(s, options);
    render_hooks hooks = given;
    hooks.identity = identity.dump();
    render_state resumed;
    if (!options.resume.empty()) {
        resumed = read_render_state(options.resume);
        nlohmann::json theirs = nlohmann::json::parse(resumed.identity, nullptr, false);
        if (std::string key = identity_difference(identity, theirs); !key.empty())
            throw error(options.resume,
                        fmt::format("is a checkpoint of another render: its '{}' differs ({} here, "
                                    "{} there)",
                                    key, identity.value(key, nlohmann::json()).dump(),
                                    theirs.is_object() ? theirs.value(key, nlohmann::json()).dump() : "?"));
        int end = r.sample_end < 0 ? r.spp : r.sample_end;
        if (int(resumed.first_sample) != r.sample_begin || int(resumed.first_sample + resumed.samples) > end)
            throw error(options.resume,
                        fmt::format("holds samples {}..{}, not a start of {}..{}", resumed.first_sample,
                                    resumed.first_sample + resumed.samples, r.sample_begin, end));
        hooks.resume = &resumed;
    }
    bvh accel(s);
    render_command_result result;
    result.render = render(s, accel, r, hooks);
    int end = r.sample_end < 0 ? r.spp : r.sample_end;
    result.complete = int(result.render.state.first_sample + result.render.state.samples) == end ||
                      (r.time_budget > 0 && !(hooks.stop && hooks.stop->load()));
    result.info = render_info(s, options, result.render);
    result.info["identity"] = identity;
    if (r.sample_end >= 0) result.info["sample_range"] = {r.sample_begin, r.sample_end};
    if (!options.resume.empty()) result.info["resumed_from"] = options.resume;
    result.info["complete"] = result.complete;
    return result;
}

void render_command(const render_command_options& options) {
    std::string checkpoint = options.checkpoint.empty() ? options.resume : options.checkpoint;
    render_hooks hooks;
    auto last_checkpoint = std::chrono::steady_clock::now();
    auto write_checkpoint = [&](const render_state& state) {
        write_outputs({{checkpoint, [&](const std::string& p) { write_render_state(p, state); }}});
    };
    if (!checkpoint.empty())
        hooks.after_pass = [&](const render_state& state) {
            auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - last_checkpoint).count() < options.checkpoint_every)
                return;
            last_checkpoint = now;
            write_checkpoint(state);
        };
    // SIGINT: finish the pass in flight, then write what there is
    interrupted = false;
    hooks.stop = &interrupted;
    struct sigaction action = {}, previous = {};
    action.sa_handler = on_sigint;
    sigaction(SIGINT, &action, &previous);
    struct restore {
        struct sigaction* previous;
        ~restore() { sigaction(SIGINT, previous, nullptr); }
    } restore_sigint{&previous};

    render_command_result result = run_render(options, hooks);
    const render_result& r = result.render;
    if (r.nonfinite_samples > 0)
        warn(fmt::format("{} non-finite samples were dropped (a renderer bug)", r.nonfinite_samples));

    std::vector<output_file> files = render_outputs(options.output, r, result.info);
    if (options.render.sample_end >= 0)
        files.push_back(
            {options.output + ".state", [&](const std::string& p) { write_render_state(p, r.state); }});
    std::string saved = checkpoint;
    if (!result.complete && saved.empty()) saved = options.output + ".checkpoint";
    if (!saved.empty())
        files.push_back({saved, [&](const std::string& p) { write_render_state(p, r.state); }});
    write_outputs(files);
    if (!result.complete) {
        int end = options.render.sample_end < 0 ? options.render.spp : options.render.sample_end;
        fmt::print(stderr,
                   "iblab: interrupted after {} of {} samples per pixel; wrote {} and the checkpoint {} "
                   "(continue with --resume {})\n",
                   r.state.first_sample + r.state.samples, end, options.output, saved, saved);
    }
}

std::vector<output_file> render_outputs(const std::string& output, const render_result& result,
                                        const nlohmann::json& info) {
    return {{output,
             [&result](const std::string& p) {
                 std::vector<image_layer> layers{{"", &result.beauty}};
                 for (const auto& [kind, layer] : result.layers) layers.push_back({to_string(kind), &layer});
                 write_exr(p, layers);
             }},
            preview_output(output, result.beauty),
            {output + ".json", [text = info.dump(2) + "\n"](const std::string& p) { write_text(p, text); }}};
}

output_file preview_output(const std::string& output, const image& beauty) {
    namespace fs = std::filesystem;
    std::string description =
        "iblab preview, tone-mapped: linear radiance clamped to [0, 1], sRGB transfer "
        "function. The data is in " +
        fs::path(output).filename().string();
    return {fs::path(output).replace_extension(".png").string(),
            [preview = preview_image(beauty), description](const std::string& p) {
                write_png(p, preview, description);
            }};
}

}  // namespace iblab
