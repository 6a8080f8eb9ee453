// The path tracer's ray rate against bare Embree traversal of the very same rays, in one run.
// It renders the default scene, records every ray the renderer traced, replays them through
// plain rtcIntersect1 / rtcOccluded1 (bvh::replay), and prints both rates and their ratio.
// Goal: the path tracer reaches at least 60% of the bare rate. BENCH_SCENE=CARD benchmarks
// another scene card instead of scenes/default.json.
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

#include "renderer/bvh.h"
#include "renderer/render.h"

namespace {

using namespace iblab;

struct fixture {
    scene s;
    std::unique_ptr<bvh> accel;
    render_options options;
    std::vector<std::vector<logged_ray>> rays;  // the recorded stream, in chunks, in the order traced
    size_t ray_count = 0;
    std::vector<double> path_rates, bare_rates;

    fixture() {
        scene_request request;
        request.path =
            getenv("BENCH_SCENE") ? getenv("BENCH_SCENE") : std::string(IBLAB_SCENES) + "/default.json";
        request.width = 320;
        request.height = 240;
        s = load_scene(request);
        accel = std::make_unique<bvh>(s);
        options.spp = 4;
        options.quiet = true;
        // Record the rays of one render (untimed: logging costs time of its own).
        render_options recording = options;
        recording.threads = 1;  // one thread: the log is one stream in the renderer's order
        std::vector<logged_ray> log;
        bvh::log_rays_on_this_thread(&log);
        // The renderer runs in its own arena; with one thread its work runs on this thread.
        render(s, *accel, recording);
        bvh::log_rays_on_this_thread(nullptr);
        // Split into chunks that the replay spreads over every core, as the renderer's tiles are.
        constexpr size_t chunk = 1 << 14;
        for (size_t i = 0; i < log.size(); i += chunk)
            rays.emplace_back(log.begin() + long(i), log.begin() + long(std::min(log.size(), i + chunk)));
        ray_count = log.size();
    }
};

fixture& data() {
    static fixture f;
    return f;
}

double render_seconds(fixture& f, uint64_t& rays) {
    render_result r = render(f.s, *f.accel, f.options);
    rays += r.rays;
    return r.seconds - r.setup_seconds;  // the passes: shading on top of traversal
}

double replay_seconds(fixture& f) {
    auto start = std::chrono::steady_clock::now();
    tbb::enumerable_thread_specific<size_t> hits(0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, f.rays.size(), 1),
                      [&](const tbb::blocked_range<size_t>& range) {
                          for (size_t i = range.begin(); i != range.end(); ++i)
                              hits.local() += f.accel->replay(f.rays[i]);
                      });
    size_t total = 0;
    for (size_t h : hits) total += h;
    benchmark::DoNotOptimize(total);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Each iteration renders, then replays the same rays at once: on a noisy machine the two
// see the same conditions, and their ratio is what the goal is about.
void path_tracer_vs_bare_traversal(benchmark::State& state) {
    fixture& f = data();
    uint64_t rays = 0;
    double path = 0, bare = 0;
    for (auto _ : state) {
        path += render_seconds(f, rays);
        bare += replay_seconds(f);
    }
    double n = double(state.iterations());
    f.path_rates.push_back(double(rays) / path);
    f.bare_rates.push_back(double(f.ray_count) * n / bare);
    state.counters["path_Mrays_per_s"] = f.path_rates.back() * 1e-6;
    state.counters["bare_Mrays_per_s"] = f.bare_rates.back() * 1e-6;
    state.counters["ratio"] = f.path_rates.back() / f.bare_rates.back();
}

BENCHMARK(path_tracer_vs_bare_traversal)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->Repetitions(9)
    ->UseRealTime();

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    fixture& f = data();
    std::vector<double> ratios;
    for (size_t i = 0; i < f.path_rates.size(); ++i) ratios.push_back(f.path_rates[i] / f.bare_rates[i]);
    if (!ratios.empty()) {
        size_t triangles = 0;
        for (const mesh& m : f.s.meshes) triangles += m.triangles.size();
        fmt::print("\ndefault scene, {}x{}, {} spp: {} rays per render, {} triangles\n", f.s.film.width,
                   f.s.film.height, f.options.spp, f.ray_count, triangles);
        fmt::print("path tracer     {:8.3f} Mrays/s (median of {})\n", median(f.path_rates) * 1e-6,
                   ratios.size());
        fmt::print("bare traversal  {:8.3f} Mrays/s (median of {})\n", median(f.bare_rates) * 1e-6,
                   ratios.size());
        fmt::print("ratio           {:8.3f} (median of the per-repetition ratios; goal: at least 0.60)\n",
                   median(ratios));
    }
    return 0;
}
