// iblab against Blender Cycles (issue 13.5): the same scene, film, spp and machine, both renderers'
// wall times and their relMSE over object pixels against iblab's own long reference, and the
// efficiency 1 / (relMSE x seconds), for `path` and for `direct` (tools/cycles_reference.py
// --direct: no diffuse bounces, and a path from a rough glossy bounce ends at the next surface).
// Goal: iblab at least 2x Cycles' efficiency.
//
// Per scene and integrator:
// - the reference: two iblab renders of REF_SPP / 2 each (seeds 1001, 1002), cached under the build
//   folder by the scene's content (iblab_key: delete the cache after a change to the renderer); their mean is
//   the reference, their difference its noise, taken out of every error (compare/noise_floor.h: the
//   "corrected" relMSE); the object pixels are those its mesh_id layer does not mark as background;
// - the check that the two renderers agree: two Cycles renders of CHECK_SPP / 2 each (also cached,
//   by the scene, the script and Blender's version: cycles_key)
//   against iblab's halves, over the object pixels and per mesh (bench/efficiency.h: their squared
//   difference with both references' noise taken out, against 3 standard errors);
// - REPS repetitions of iblab and Cycles at 64 and 256 spp, interleaved (the order swaps every
//   repetition) so that a noisy machine treats both alike; each figure is a median, each ratio
//   the median of the per-repetition ratios. Where the references differ beyond their noise, that
//   difference is part of Cycles' relMSE against iblab's reference: the per-sample ratio is also
//   given with it taken out.
// Seconds: iblab's BVH build and render call (environment sampler, every sample); Cycles' render
// call (scene sync, BVH, the world's importance map, every sample). Neither counts loading the
// scene or writing the image. Both use every core. Beside them, the whole command as a user runs
// it, by its wall time from start to exit: `iblab render CARD ... -o OUT.exr` (start-up, loading
// the card, glTF and map, BVH, render, writing the EXR and its preview) and Blender running
// tools/cycles_reference.py (Blender's start-up, the glTF import, the render, writing the EXR). On a shared
// machine the wall time depends on what else runs; the CPU time (user + system of every thread, getrusage for
// iblab, the script's time.process_time() for Cycles) much less, so the efficiency is given by both. The last
// line of each scene takes the fixed setup out: the seconds per sample from the 256 and 64 spp times, what a
// long render pays.
//
// Without Blender (BLENDER=PATH, or `blender` on PATH) it says so in one line and exits 0.
// Environment: BENCH_CYCLES_SIZE=WxH (160x120), BENCH_CYCLES_REF_SPP (4096),
// BENCH_CYCLES_CHECK_SPP (1024), BENCH_CYCLES_REPS (3), BENCH_CYCLES_SCENES (comma-separated
// cards; default: scenes/diffuse_sunlit.json, glass_sphere.json, mirror_suzanne.json and
// glossy_metal.json: diffuse under a sun, glass, a mirror, and rough metal).
#include <fmt/core.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "bench/bench_common.h"
#include "bench/cycles_reference.h"
#include "bench/efficiency.h"
#include "compare/noise_floor.h"
#include "core/error.h"
#include "core/image.h"
#include "core/process.h"
#include "renderer/render.h"
#include "renderer/render_command.h"

namespace {

using namespace iblab;
namespace fs = std::filesystem;

struct settings {
    int width = 160, height = 120, ref_spp = 4096, check_spp = 1024, reps = 3;
    std::string blender, blender_version;
    std::string script_text;  // tools/cycles_reference.py, which Cycles' references depend on
    std::vector<std::string> cards;
    fs::path cache = fs::path(IBLAB_BUILD_DIR) / "cycles_bench";
};

constexpr std::array timed_spps = {64, 256};

// The first line of `blender --version`.
std::string blender_version(const std::string& blender) {
    std::string out = run_process({.argv = {blender, "--version"}, .out = to_pipe(), .err = to_null()}).out;
    std::string line = out.substr(0, out.find('\n'));
    while (!line.empty() && line.back() == '\r') line.pop_back();
    return line.empty() ? "Blender (version unknown)" : line;
}

std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string one, five, fifteen;
    in >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
}

struct timed_render {
    image beauty;
    double seconds = 0;          // wall
    double cpu_seconds = 0;      // user + system, every thread: what the render asked of the machine
    double command_seconds = 0;  // the whole command's wall time (Cycles': Blender's)
};

// This process's CPU time so far, every thread.
double process_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    auto seconds = [](timeval t) { return double(t.tv_sec) + double(t.tv_usec) * 1e-6; };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
}

timed_render render_iblab(const scene& s, integrator_type integrator, int spp, uint64_t seed,
                          image* mesh_ids = nullptr) {
    auto start = stopwatch_clock::now();
    double cpu_start = process_cpu_seconds();
    bvh accel(s);
    double bvh_seconds = seconds_since(start);
    render_options o;
    o.integrator = integrator;
    o.spp = spp;
    o.seed = seed;
    o.quiet = true;
    if (mesh_ids) o.aovs = {aov_kind::mesh_id};
    render_result r = render(s, accel, o);
    if (mesh_ids) *mesh_ids = r.layers[0].second;
    return {std::move(r.beauty), bvh_seconds + r.seconds, process_cpu_seconds() - cpu_start};
}

timed_render render_cycles(const settings& set, const std::string& card, integrator_type integrator, int spp,
                           uint64_t seed, const fs::path& output) {
    fs::path log = output.string() + ".log", stats = output.string() + ".stats.json";
    std::vector<std::string> arguments = {
        "--width", std::to_string(set.width), "--height", std::to_string(set.height),
        "--spp",   std::to_string(spp),       "--seed",   std::to_string(seed),
        "-o",      output.string(),           "--stats",  stats.string()};
    if (integrator == integrator_type::direct) arguments.push_back("--direct");
    auto start = stopwatch_clock::now();
    int status = bench::run_cycles_reference(set.blender, card, arguments, log.string());
    double command_seconds = seconds_since(start);
    if (status != 0)
        throw error(
            card, fmt::format("Blender failed rendering {} (its output: {})", output.string(), log.string()));
    nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
    std::optional<image> beauty = read_layer(output.string(), "");
    if (!beauty || beauty->channels != 3) throw error(output.string(), "no RGB image in Cycles' output");
    return {std::move(*beauty), j.at("render_seconds").get<double>(),
            j.at("render_cpu_seconds").get<double>(), command_seconds};
}

// `iblab render` as a user runs it, timed from start to exit; its image must be the library's.
double iblab_command_seconds(const std::string& card, const settings& set, integrator_type integrator,
                             int spp, uint64_t seed, const fs::path& output, const image& same_as) {
    std::vector<std::string> argv = {IBLAB_BINARY,
                                     "render",
                                     card,
                                     "--width",
                                     std::to_string(set.width),
                                     "--height",
                                     std::to_string(set.height),
                                     "--spp",
                                     std::to_string(spp),
                                     "--seed",
                                     std::to_string(seed),
                                     "--integrator",
                                     std::string(to_string(integrator)),
                                     "-q",
                                     "-o",
                                     output.string()};
    auto start = stopwatch_clock::now();
    int status = run_process({.argv = argv, .out = to_null(), .err = to_null()}).status;
    double seconds = seconds_since(start);
    if (status != 0) throw error(card, fmt::format("iblab render failed (exit status {})", status));
    if (read_image(output.string()).data != same_as.data)
        throw error(output.string(),
                    "iblab render's image differs from the library's render of the same seed");
    return seconds;
}

struct halves {
    image a, b;
};

// 8 hex digits of a text's hash (libstdc++'s, the same from run to run).
std::string text_hash(const std::string& text) {
    size_t h = std::hash<std::string>{}(text);
    return fmt::format("{:08x}", uint32_t(h ^ (h >> 32)));
}

// What the cached references depend on besides their name, film, spp and seed, in their file
// names: the scene's content (scene_fingerprint) for both; for Cycles' also the script and
// Blender's version. A change to iblab's renderer is not seen: delete the cache after one.
std::string iblab_key(const std::string& fingerprint) {
    return text_hash(fingerprint);
}
std::string cycles_key(const settings& set, const std::string& fingerprint) {
    return text_hash(fingerprint + set.script_text + set.blender_version);
}

// The two halves of a long render, cached under the build folder; `what` names the render and
// its key.
template <class render_fn>
halves cached_halves(const settings& set, const std::string& what, int spp, render_fn render_half) {
    fs::create_directories(set.cache);
    halves h;
    for (uint64_t seed : {1001, 1002}) {
        fs::path file =
            set.cache / fmt::format("{}_{}x{}_{}spp_seed{}.exr", what, set.width, set.height, spp, seed);
        if (!fs::exists(file)) {
            fmt::print("  rendering {} at {} spp, seed {} (cached as {})\n", what, spp, seed, file.string());
            std::fflush(stdout);
            std::string tmp = file.string() + ".tmp.exr";
            render_half(seed, tmp);
            fs::rename(tmp, file);
        }
        (seed == 1001 ? h.a : h.b) = *read_layer(file.string(), "");
    }
    return h;
}

void print_agreement(const std::string& where, const bench::agreement& g) {
    fmt::print(
        "  {:<22} {:>6} px  difference {:>10.3e} +- {:.1e} (measured {:.3e}, noise {:.3e}, ratio {:.2f}): "
        "{}\n",
        where, g.pixels, g.difference, g.standard_error, g.measured, g.noise, g.ratio(),
        g.within_noise() ? "within noise" : "DIFFER");
}

struct named_mask {
    std::string name;
    pixel_mask mask;
};

// The pixels of each mesh, by the reference's mesh_id layer, and the edges (mixed ids).
std::vector<named_mask> mesh_masks(const scene& s, const image& mesh_ids) {
    std::map<int, pixel_mask> per_id;
    for (size_t p = 0; p < mesh_ids.data.size(); ++p) {
        int id = int(mesh_ids.data[p]);
        if (float(id) == id_background) continue;
        pixel_mask& m = per_id[id];
        if (m.empty()) m.resize(mesh_ids.data.size());
        m[p] = 1;
    }
    std::vector<named_mask> out;
    for (auto& [id, mask] : per_id) {
        std::string name = "edges (mixed)";
        for (const mesh& m : s.meshes)
            if (m.gltf_mesh == id) name = "mesh " + m.name;
        out.push_back({name, std::move(mask)});
    }
    return out;
}

// Where the renderers' references differ: printed over the object pixels, then per mesh and at
// the edges; the object pixels' agreement is returned.
bench::agreement check_agreement(const halves& iblab_ref, const halves& cycles_ref,
                                 const std::vector<named_mask>& meshes, const pixel_mask& objects) {
    fmt::print("agreement, iblab's reference against Cycles' (relMSE units):\n");
    bench::agreement all =
        bench::references_agree(iblab_ref.a, iblab_ref.b, cycles_ref.a, cycles_ref.b, objects);
    print_agreement("object pixels", all);
    for (const named_mask& m : meshes)
        print_agreement(
            m.name, bench::references_agree(iblab_ref.a, iblab_ref.b, cycles_ref.a, cycles_ref.b, m.mask));
    return all;
}

struct measurement {
    std::vector<double> seconds, cpu_seconds, command_seconds, relmse;
    std::vector<std::vector<double>> mesh_relmse;  // [mesh][repetition]
};

void run(const settings& set, const std::string& card, integrator_type integrator) {
    std::string name = fs::path(card).stem().string() + "_" + std::string(to_string(integrator));
    scene s = load_scene({card, "", set.width, set.height});
    fmt::print("\n{}: {}, {}x{}, load average {}\n", fs::path(card).filename().string(),
               to_string(integrator), set.width, set.height, load_average());
    image mesh_ids;
    const std::string fingerprint = scene_fingerprint(s);
    const std::string iblab_what = "iblab_" + name + "_" + iblab_key(fingerprint);
    halves ref = cached_halves(set, iblab_what, set.ref_spp / 2, [&](uint64_t seed, const std::string& tmp) {
        timed_render r = render_iblab(s, integrator, set.ref_spp / 2, seed, &mesh_ids);
        write_exr(tmp, {{"", &r.beauty}, {"mesh_id", &mesh_ids}});
    });
    fs::path ids_file = set.cache / fmt::format("{}_{}x{}_{}spp_seed1001.exr", iblab_what, set.width,
                                                set.height, set.ref_spp / 2);
    mesh_ids = *read_layer(ids_file.string(), "mesh_id");
    pixel_mask objects(mesh_ids.data.size());
    for (size_t p = 0; p < objects.size(); ++p) objects[p] = mesh_ids.data[p] != id_background;
    noise_floor_report own = noise_floor(ref.a, ref.a, ref.b, objects);
    fmt::print("reference: iblab, 2 x {} spp, {} object pixels, its own relMSE {:.3e}\n", set.ref_spp / 2,
               own.pixels, own.relmse.floor);

    halves cycles_ref = cached_halves(set, "cycles_" + name + "_" + cycles_key(set, fingerprint),
                                      set.check_spp / 2, [&](uint64_t seed, const std::string& tmp) {
                                          render_cycles(set, card, integrator, set.check_spp / 2, seed, tmp);
                                      });
    std::vector<named_mask> meshes = mesh_masks(s, mesh_ids);
    bench::agreement agreement = check_agreement(ref, cycles_ref, meshes, objects);

    // [renderer][spp index]
    std::array<std::array<measurement, timed_spps.size()>, 2> m;
    fs::path scratch = set.cache / "scratch.exr";
    for (int rep = 0; rep < set.reps; ++rep)
        for (size_t k = 0; k < timed_spps.size(); ++k)
            for (int turn = 0; turn < 2; ++turn) {
                int which = (turn + rep) % 2;  // 0 iblab, 1 Cycles; who goes first swaps every repetition
                uint64_t seed = 7 + uint64_t(rep) * 100 + k;
                timed_render r = which == 0
                                     ? render_iblab(s, integrator, timed_spps[k], seed)
                                     : render_cycles(set, card, integrator, timed_spps[k], seed, scratch);
                if (which == 0)
                    r.command_seconds =
                        iblab_command_seconds(card, set, integrator, timed_spps[k], seed, scratch, r.beauty);
                m[size_t(which)][k].seconds.push_back(r.seconds);
                m[size_t(which)][k].command_seconds.push_back(r.command_seconds);
                m[size_t(which)][k].cpu_seconds.push_back(r.cpu_seconds);
                measurement& mk = m[size_t(which)][k];
                mk.relmse.push_back(noise_floor(r.beauty, ref.a, ref.b, objects).relmse.corrected);
                mk.mesh_relmse.resize(meshes.size());
                for (size_t i = 0; i < meshes.size(); ++i)
                    mk.mesh_relmse[i].push_back(
                        noise_floor(r.beauty, ref.a, ref.b, meshes[i].mask).relmse.corrected);
            }
    for (const char* suffix : {"", ".json"}) fs::remove(scratch.string() + suffix);
    fs::remove(fs::path(scratch).replace_extension(".png"));

    fmt::print("{:<8} {:>5} {:>10} {:>10} {:>10} {:>12} {:>13} {:>13} {:>13}   (medians of {})\n", "renderer",
               "spp", "seconds", "CPU s", "command s", "relMSE", "efficiency", "eff. by CPU", "eff. command",
               set.reps);
    for (size_t which = 0; which < 2; ++which)
        for (size_t k = 0; k < timed_spps.size(); ++k) {
            double seconds = bench::median(m[which][k].seconds), cpu = bench::median(m[which][k].cpu_seconds),
                   command = bench::median(m[which][k].command_seconds),
                   relmse = bench::median(m[which][k].relmse);
            fmt::print("{:<8} {:>5} {:>10.3f} {:>10.3f} {:>10.3f} {:>12.4e} {:>13.4g} {:>13.4g} {:>13.4g}\n",
                       which == 0 ? "iblab" : "Cycles", timed_spps[k], seconds, cpu, command, relmse,
                       bench::efficiency(relmse, seconds), bench::efficiency(relmse, cpu),
                       bench::efficiency(relmse, command));
        }
    for (size_t which = 0; which < 2; ++which)
        fmt::print("slope of log relMSE vs log spp, 64 to 256, {:<6}: {:.3f}\n",
                   which == 0 ? "iblab" : "Cycles",
                   bench::log_log_slope(64, bench::median(m[which][0].relmse), 256,
                                        bench::median(m[which][1].relmse)));
    for (size_t k = 0; k < timed_spps.size(); ++k) {
        std::vector<double> error_ratio, speed_ratio, efficiency_ratio, cpu_efficiency_ratio, command_ratio;
        for (size_t r = 0; r < size_t(set.reps); ++r) {
            double ei = m[0][k].relmse[r], ec = m[1][k].relmse[r], ti = m[0][k].seconds[r],
                   tc = m[1][k].seconds[r];
            error_ratio.push_back(ei / ec);
            speed_ratio.push_back(tc / ti);
            efficiency_ratio.push_back(bench::efficiency(ei, ti) / bench::efficiency(ec, tc));
            cpu_efficiency_ratio.push_back(bench::efficiency(ei, m[0][k].cpu_seconds[r]) /
                                           bench::efficiency(ec, m[1][k].cpu_seconds[r]));
            command_ratio.push_back(bench::efficiency(ei, m[0][k].command_seconds[r]) /
                                    bench::efficiency(ec, m[1][k].command_seconds[r]));
        }
        fmt::print(
            "{:>4} spp: iblab/Cycles relMSE per sample {:.3f}, Cycles/iblab seconds {:.3f}, "
            "efficiency iblab/Cycles {:.3f}, by CPU time {:.3f}, by the whole command's wall time {:.3f} "
            "(goal >= 2)\n",
            timed_spps[k], bench::median(error_ratio), bench::median(speed_ratio),
            bench::median(efficiency_ratio), bench::median(cpu_efficiency_ratio),
            bench::median(command_ratio));
        // Where the two renderers differ, Cycles' relMSE against iblab's reference holds the
        // difference besides its noise, and flatters iblab's per-sample ratio: the same without it.
        if (agreement.within_noise()) continue;
        std::vector<double> noise_ratio;
        for (size_t r = 0; r < size_t(set.reps); ++r)
            if (m[1][k].relmse[r] > agreement.difference)
                noise_ratio.push_back(m[0][k].relmse[r] / (m[1][k].relmse[r] - agreement.difference));
        fmt::print(
            "{:>4} spp: the references differ by {:.3e}; with it taken out of Cycles' relMSE, iblab/Cycles "
            "relMSE per sample {}\n",
            timed_spps[k], agreement.difference,
            noise_ratio.size() == size_t(set.reps) ? fmt::format("{:.3f}", bench::median(noise_ratio))
                                                   : std::string("n/a (the difference is most of it)"));
    }
    // Where the per-sample error differs
    std::string by_mesh;
    for (size_t i = 0; i < meshes.size(); ++i) {
        std::vector<double> ratio;
        for (size_t r = 0; r < size_t(set.reps); ++r)
            ratio.push_back(m[0][1].mesh_relmse[i][r] / m[1][1].mesh_relmse[i][r]);
        by_mesh += fmt::format("{}{} {:.3f}", i ? ", " : "", meshes[i].name, bench::median(ratio));
    }
    fmt::print(" 256 spp, iblab/Cycles relMSE per sample by mesh: {}\n", by_mesh);
    // What a long render costs: the seconds of one more sample, without the fixed setup.
    std::vector<double> marginal_i, marginal_c, marginal_ratio;
    for (size_t r = 0; r < size_t(set.reps); ++r) {
        double ti = bench::seconds_per_sample(64, m[0][0].seconds[r], 256, m[0][1].seconds[r]);
        double tc = bench::seconds_per_sample(64, m[1][0].seconds[r], 256, m[1][1].seconds[r]);
        marginal_i.push_back(ti);
        marginal_c.push_back(tc);
        marginal_ratio.push_back(bench::efficiency(m[0][1].relmse[r], ti) /
                                 bench::efficiency(m[1][1].relmse[r], tc));
    }
    fmt::print(
        "seconds per sample past the setup (256 - 64 spp): iblab {:.4f}, Cycles {:.4f}; efficiency "
        "iblab/Cycles at 256 spp with these {:.3f}\n",
        bench::median(marginal_i), bench::median(marginal_c), bench::median(marginal_ratio));
    std::fflush(stdout);
}

}  // namespace

int main() {
    settings set;
    set.blender = bench::find_blender();
    if (set.blender.empty()) {
        fmt::print(
            "bench_cycles: Blender not found (BLENDER or `blender` on PATH; make bench-deps installs it): "
            "skipped\n");
        return 0;
    }
    set.blender_version = blender_version(set.blender);
    std::ifstream script(std::string(IBLAB_SOURCE_DIR) + "/tools/cycles_reference.py");
    set.script_text.assign(std::istreambuf_iterator<char>(script), std::istreambuf_iterator<char>());
    if (const char* size = getenv("BENCH_CYCLES_SIZE")) std::sscanf(size, "%dx%d", &set.width, &set.height);
    if (const char* spp = getenv("BENCH_CYCLES_REF_SPP")) set.ref_spp = std::max(2, std::atoi(spp));
    if (const char* spp = getenv("BENCH_CYCLES_CHECK_SPP")) set.check_spp = std::max(2, std::atoi(spp));
    if (const char* reps = getenv("BENCH_CYCLES_REPS")) set.reps = std::max(1, std::atoi(reps));
    std::stringstream cards(getenv("BENCH_CYCLES_SCENES") ? getenv("BENCH_CYCLES_SCENES") : "");
    for (std::string card; std::getline(cards, card, ',');)
        if (!card.empty()) set.cards.push_back(card);
    if (set.cards.empty())
        for (const char* card :
             {"diffuse_sunlit.json", "glass_sphere.json", "mirror_suzanne.json", "glossy_metal.json"})
            set.cards.push_back(std::string(IBLAB_SCENES) + "/" + card);
    fmt::print(
        "bench_cycles on {}, {} threads, {} Cycles on the CPU, reference 2 x {} spp, Cycles' check "
        "2 x {} spp, {} repetitions\n",
        cpu_model(), std::thread::hardware_concurrency(), set.blender_version, set.ref_spp / 2,
        set.check_spp / 2, set.reps);
    try {
        for (const std::string& card : set.cards)
            for (integrator_type integrator : {integrator_type::path, integrator_type::direct})
                run(set, card, integrator);
    } catch (const std::exception& e) {
        fmt::print(stderr, "bench_cycles: {}\n", e.what());
        return 1;
    }
    fmt::print("\nload average at the end: {}\n", load_average());
    return 0;
}
