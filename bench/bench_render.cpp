// The path tracer's ray rate against bare Embree traversal of the very same rays, in one run.
// It renders the default scene, records every ray the renderer traced, replays them through
// plain rtcIntersect1 / rtcOccluded1 (bvh::replay), and prints both rates and their ratio.
// Goal: the path tracer reaches at least 60% of the bare rate.
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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
    std::vector<std::vector<logged_ray>> rays;  // per recording thread, in the order traced
    size_t ray_count = 0;
    std::vector<double> path_rates, bare_rates;

    fixture() {
        scene_request request;
        request.path = std::string(IBLAB_SCENES) + "/default.json";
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

void path_tracer(benchmark::State& state) {
    fixture& f = data();
    uint64_t rays = 0;
    double seconds = 0;
    for (auto _ : state) {
        render_result r = render(f.s, *f.accel, f.options);
        rays += r.rays;
        seconds += r.seconds - r.setup_seconds;  // the passes: shading on top of traversal
    }
    double rate = double(rays) / seconds;
    f.path_rates.push_back(rate);
    state.counters["rays_per_second"] = rate;
}

void bare_traversal(benchmark::State& state) {
    fixture& f = data();
    uint64_t rays = 0;
    double seconds = 0;
    for (auto _ : state) {
        auto start = std::chrono::steady_clock::now();
        size_t hits = 0;
        tbb::enumerable_thread_specific<size_t> per_thread(0);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, f.rays.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
            for (size_t i = range.begin(); i != range.end(); ++i) per_thread.local() += f.accel->replay(f.rays[i]);
        });
        for (size_t h : per_thread) hits += h;
        benchmark::DoNotOptimize(hits);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        rays += f.ray_count;
    }
    double rate = double(rays) / seconds;
    f.bare_rates.push_back(rate);
    state.counters["rays_per_second"] = rate;
}

BENCHMARK(path_tracer)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(5)->UseRealTime();
BENCHMARK(bare_traversal)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(5)->UseRealTime();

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
    double path = median(f.path_rates), bare = median(f.bare_rates);
    if (path > 0 && bare > 0) {
        fmt::print("\ndefault scene, 320x240, {} spp, {} rays per render ({} triangles in {} meshes)\n", f.options.spp,
                   f.ray_count, [&] { size_t n = 0; for (auto& m : f.s.meshes) n += m.triangles.size(); return n; }(),
                   f.s.meshes.size());
        fmt::print("path tracer     {:8.3f} Mrays/s (median of {})\n", path * 1e-6, f.path_rates.size());
        fmt::print("bare traversal  {:8.3f} Mrays/s (median of {})\n", bare * 1e-6, f.bare_rates.size());
        fmt::print("ratio           {:8.3f} (goal: at least 0.60)\n", path / bare);
    }
    return 0;
}
