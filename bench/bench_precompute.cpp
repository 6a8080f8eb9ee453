// The approximations' costs (issue 13.6): the 9-term SH projection of a 1024 x 512 map (goal
// <= 10 ms), the brute-force irradiance convolution to 128 x 64 (<= 2 s), the glossy prefilter
// (<= 1 s) and one approximate frame of the default scene at 640 x 480, 1 spp, shading only
// (<= 30 ms). Each fast version runs beside its plain reference where one exists (the SH
// projection's texel-by-texel loop), so that the ratio is measured in one run on a noisy
// machine. BENCH_SCENE=CARD benchmarks another scene card (its map, its frame).
#include <fmt/core.h>

#include "approx/approx_render.h"
#include "approx/glossy_prefilter.h"
#include "approx/irradiance_convolve.h"
#include "approx/sh9.h"
#include "bench/bench_common.h"

namespace {

using namespace iblab;

struct fixture {
    scene s;
    std::unique_ptr<bvh> accel;
    approx_options options;
    approx_precomputation pre;

    fixture()
        : s(load_scene({bench::scene_path(), "", 640, 480})),
          accel(std::make_unique<bvh>(s)),
          pre(precompute_approx(s, *accel, options)) {}
};

fixture& data() {
    static fixture f;
    return f;
}

void sh9_projection(benchmark::State& state) {
    const envmap& env = data().s.env;
    for (auto _ : state) benchmark::DoNotOptimize(project_sh9(env));
    state.counters["texels"] = double(env.texel_count());
}
BENCHMARK(sh9_projection)->Unit(benchmark::kMillisecond)->Repetitions(5)->UseRealTime();

void sh9_projection_plain_reference(benchmark::State& state) {
    const envmap& env = data().s.env;
    for (auto _ : state) benchmark::DoNotOptimize(project_sh9_reference(env));
}
BENCHMARK(sh9_projection_plain_reference)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->UseRealTime();

void irradiance_convolution_128x64(benchmark::State& state) {
    const envmap& env = data().s.env;
    for (auto _ : state) benchmark::DoNotOptimize(convolve_irradiance(env, 128, 64));
}
BENCHMARK(irradiance_convolution_128x64)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->UseRealTime();

// The gold material's lobe of the default scene (roughness 0.35).
void glossy_prefilter_128x64(benchmark::State& state) {
    const envmap& env = data().s.env;
    for (auto _ : state) benchmark::DoNotOptimize(prefilter_glossy(env, 0.35f * 0.35f, 128, 64));
}
BENCHMARK(glossy_prefilter_128x64)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->UseRealTime();

// Of which: the box reduction of the source to 256 x 128 (convert_envmap).
void glossy_prefilter_source_reduction(benchmark::State& state) {
    const envmap& env = data().s.env;
    for (auto _ : state) benchmark::DoNotOptimize(glossy_prefilter_source(env));
}
BENCHMARK(glossy_prefilter_source_reduction)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->UseRealTime();

// One frame as render_approx shades it, the precomputation done once ahead.
void approx_frame_640x480(benchmark::State& state) {
    fixture& f = data();
    image beauty(f.s.film.width, f.s.film.height, 3);
    for (auto _ : state) {
        approx_frame frame = begin_frame(f.s, *f.accel, f.options, f.pre);
        render_frame(frame, beauty);
        benchmark::DoNotOptimize(beauty.data.data());
    }
}
BENCHMARK(approx_frame_640x480)->Unit(benchmark::kMillisecond)->Repetitions(5)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    benchmark::AddCustomContext("cpu_model", cpu_model());
    fmt::print(
        "bench_precompute on {}; goals: SH projection <= 10 ms, convolution <= 2 s, glossy prefilter "
        "<= 1 s, frame <= 30 ms\n",
        cpu_model());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
