// The AO bake's ray rate against bare Embree traversal of the very same rays, in one run: it
// bakes every mesh of the default scene, records the bake's occlusion rays, replays them through
// plain rtcOccluded1 (bvh::replay) and prints both rates and their ratio. BENCH_SCENE=CARD bakes
// another scene card instead of scenes/default.json.
#include <fmt/core.h>
#include <tbb/task_arena.h>

#include "approx/ao_bake.h"
#include "bench/bench_common.h"

namespace {

using namespace iblab;

struct fixture {
    scene s;
    std::unique_ptr<bvh> accel;
    ao_bake_options options;
    bench::recorded_rays rays;
    bench::rate_pairs rates;

    fixture()
        : s(load_scene({bench::scene_path(), "", {}, {}})), accel(std::make_unique<bvh>(s)), rays(record()) {}

    bench::recorded_rays record() {
        options.rays = 64;
        return bench::record_rays([&] { tbb::task_arena(1).execute([&] { bake_all(); }); });
    }
    void bake_all() const {
        for (int m = 0; m < int(s.meshes.size()); ++m)
            benchmark::DoNotOptimize(bake_vertex_ao(s, *accel, m, options));
    }
};

fixture& data() {
    static fixture f;
    return f;
}

// Each iteration bakes, then replays the same rays at once.
void ao_bake_vs_bare_occlusion(benchmark::State& state) {
    fixture& f = data();
    double bake = 0, bare = 0;
    for (auto _ : state) {
        auto start = stopwatch_clock::now();
        f.bake_all();
        bake += seconds_since(start);
        bare += bench::replay_seconds(*f.accel, f.rays);
    }
    double rays = double(f.rays.count) * double(state.iterations());
    f.rates.add(state, "bake", rays / bake, rays / bare);
}

BENCHMARK(ao_bake_vs_bare_occlusion)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(7)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::AddCustomContext("cpu_model", cpu_model());
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    fixture& f = data();
    if (f.rates.rates.empty()) return 0;
    size_t vertices = 0;
    for (const mesh& m : f.s.meshes) vertices += m.positions.size();
    fmt::print("\n{}: AO bake of every mesh, {} vertices x {} rays: {} occlusion rays\n", cpu_model(),
               vertices, f.options.rays, f.rays.count);
    f.rates.print("AO bake", "bare rtcOccluded1", "");
    return 0;
}
