// The path tracer's ray rate against bare Embree traversal of the very same rays, in one run.
// It renders the default scene, records every ray the renderer traced, replays them through
// plain rtcIntersect1 / rtcOccluded1 (bvh::replay), and prints both rates and their ratio.
// Goal: the path tracer reaches at least 60% of the bare rate. BENCH_SCENE=CARD benchmarks
// another scene card instead of scenes/default.json.
//
// The same pair again with the scene's map reduced to a 64 x 32 lat-long map (convert_envmap,
// flux-conserving), whose sampling tables and texels (48 KiB) stay in cache: the difference of
// the two ratios is what the environment map's memory costs on this machine (for a large map the
// texel lookups and the importance sampling's tables miss the cache); the rest of the gap is
// shading.
#include <fmt/core.h>

#include "approx/envconvert.h"
#include "bench/bench_common.h"
#include "core/huge_pages.h"
#include "renderer/render.h"

namespace {

using namespace iblab;

struct fixture {
    scene s;
    std::unique_ptr<bvh> accel;
    render_options options;
    bench::recorded_rays rays;
    bench::rate_pairs rates;

    explicit fixture(scene loaded) : s(std::move(loaded)), accel(std::make_unique<bvh>(s)), rays(record()) {}

    bench::recorded_rays record() {
        options.spp = 4;
        options.quiet = true;
        render_options recording = options;
        recording.threads = 1;  // the renderer's own one-thread arena runs on this thread
        return bench::record_rays([&] { render(s, *accel, recording); });
    }
};

scene bench_scene() {
    return load_scene({bench::scene_path(), "", 320, 240});
}

fixture& data() {
    static fixture f(bench_scene());
    return f;
}

fixture& small_map_data() {
    static fixture f([] {
        scene s = bench_scene();
        s.env = convert_envmap(s.env, env_layout::latlong, 64, 32);
        return s;
    }());
    return f;
}

// Each iteration renders, then replays the same rays at once: on a noisy machine the two
// see the same conditions, and their ratio is what the goal is about.
void measure(benchmark::State& state, fixture& f) {
    uint64_t rays = 0;
    double path = 0, bare = 0;
    for (auto _ : state) {
        render_result r = render(f.s, *f.accel, f.options);
        rays += r.rays;
        path += r.seconds - r.setup_seconds;  // the passes: shading on top of traversal
        bare += bench::replay_seconds(*f.accel, f.rays);
    }
    f.rates.add(state, "path", double(rays) / path, double(f.rays.count) * double(state.iterations()) / bare);
}

// The fixtures the benchmarks ran (a filter may skip either).
fixture *full_map_run = nullptr, *small_map_run = nullptr;

void path_tracer_vs_bare_traversal(benchmark::State& state) {
    measure(state, *(full_map_run = &data()));
}

void path_tracer_vs_bare_traversal_small_map(benchmark::State& state) {
    measure(state, *(small_map_run = &small_map_data()));
}

// main runs their repetitions interleaved, so that a noisy machine treats both alike.
BENCHMARK(path_tracer_vs_bare_traversal)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->Repetitions(9)
    ->UseRealTime();
BENCHMARK(path_tracer_vs_bare_traversal_small_map)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->Repetitions(9)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    advise_heap_as_huge_pages();  // as iblab's main does: both sides of the ratio share the heap
    benchmark::AddCustomContext("cpu_model", cpu_model());
    std::vector<char*> args(argv, argv + argc);
    std::string interleave = "--benchmark_enable_random_interleaving=true";
    args.insert(args.begin() + 1, interleave.data());  // a flag given later overrides it
    int n = int(args.size());
    benchmark::Initialize(&n, args.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    const fixture* full = full_map_run && !full_map_run->rates.rates.empty() ? full_map_run : nullptr;
    const fixture* small = small_map_run && !small_map_run->rates.rates.empty() ? small_map_run : nullptr;
    if (!full && !small) return 0;
    const fixture& f = full ? *full : *small;
    size_t triangles = 0;
    for (const mesh& m : f.s.meshes) triangles += m.triangles.size();
    fmt::print("\n{}: {}, {}x{}, {} spp: {} rays per render, {} triangles; Embree's packets of {}\n",
               cpu_model(), bench::scene_path(), f.s.film.width, f.s.film.height, f.options.spp, f.rays.count,
               triangles, f.accel->packet_width());
    if (full) {
        fmt::print("with its {}x{} map:\n", full->s.env.width, full->s.env.height);
        full->rates.print("path tracer", "bare traversal", "; goal: at least 0.60");
    }
    if (small) {
        fmt::print("with the map reduced to {}x{} (its tables in cache):\n", small->s.env.width,
                   small->s.env.height);
        small->rates.print("path tracer", "bare traversal", "");
    }
    if (full && small)
        fmt::print("{:<18} {:8.3f} of the ratio: what the {}x{} map's memory costs\n", "difference",
                   small->rates.median_ratio() - full->rates.median_ratio(), full->s.env.width,
                   full->s.env.height);
    return 0;
}
