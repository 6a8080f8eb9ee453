// The path tracer's ray rate against bare Embree traversal of the very same rays, in one run.
// It renders the default scene, records every ray the renderer traced, replays them through
// plain rtcIntersect1 / rtcOccluded1 (bvh::replay), and prints both rates and their ratio.
// Goal: the path tracer reaches at least 60% of the bare rate. BENCH_SCENE=CARD benchmarks
// another scene card instead of scenes/default.json.
//
// The same pair again with the scene's lat-long map box-filtered to 64 x 32, whose sampling
// tables and texels (48 KiB) stay in cache: the difference of the two ratios is what the
// environment map's memory costs on this machine (the texel lookups and the importance
// sampling's tables miss the cache for a large map), the rest of the gap is shading.
#include <fmt/core.h>

#include "bench/bench_common.h"
#include "renderer/render.h"

namespace {

using namespace iblab;

// A lat-long map box-filtered by 2 x 2 texels until it is `width` wide.
envmap box_filtered(envmap env, int width) {
    while (env.width > width && env.width % 2 == 0 && env.height % 2 == 0) {
        std::vector<vec3> half(env.texels.size() / 4);
        int w = env.width / 2;
        for (int y = 0; y < env.height / 2; ++y)
            for (int x = 0; x < w; ++x) {
                auto at = [&](int dx, int dy) {
                    return env.texels[size_t((2 * y + dy) * env.width + 2 * x + dx)];
                };
                half[size_t(y * w + x)] = (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1)) * 0.25f;
            }
        env.texels = std::move(half);
        env.width = w;
        env.height /= 2;
    }
    return env;
}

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

constexpr int small_map_width = 64;

bool has_latlong_map() {
    return data().s.env.layout == env_layout::latlong && data().s.env.width > small_map_width;
}

fixture& small_map_data() {
    static fixture f([] {
        scene s = bench_scene();
        s.env = box_filtered(std::move(s.env), small_map_width);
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
    if (!has_latlong_map()) {
        state.SkipWithError("the scene's map is not a lat-long map wider than 64 texels");
        return;
    }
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
    benchmark::AddCustomContext("cpu_model", bench::cpu_model());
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
    fmt::print("\n{}: {}, {}x{}, {} spp: {} rays per render, {} triangles\n", bench::cpu_model(),
               bench::scene_path(), f.s.film.width, f.s.film.height, f.options.spp, f.rays.count, triangles);
    if (full) {
        fmt::print("with its {}x{} map:\n", full->s.env.width, full->s.env.height);
        full->rates.print("path tracer", "bare traversal", "; goal: at least 0.60");
    }
    if (small) {
        fmt::print("with the map box-filtered to {}x{} (its tables in cache):\n", small->s.env.width,
                   small->s.env.height);
        small->rates.print("path tracer", "bare traversal", "");
    }
    if (full && small)
        fmt::print("{:<18} {:8.3f} of the ratio: what the {}x{} map's memory costs\n", "difference",
                   small->rates.median_ratio() - full->rates.median_ratio(), full->s.env.width,
                   full->s.env.height);
    return 0;
}
