// What both speed benchmarks share: the recorded rays in chunks, their bare replay through plain
// rtcIntersect1 / rtcOccluded1 on every core, and the medians they print.
#pragma once

#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/cpu_model.h"
#include "core/stopwatch.h"
#include "renderer/bvh.h"

namespace iblab::bench {

/// The scene a benchmark runs on: BENCH_SCENE=CARD, or the bundled default scene.
inline std::string scene_path() {
    return getenv("BENCH_SCENE") ? getenv("BENCH_SCENE") : std::string(IBLAB_SCENES) + "/default.json";
}

/// A recorded stream of rays, split into chunks that the replay spreads over every core.
struct recorded_rays {
    std::vector<std::vector<logged_ray>> chunks;  // in the order traced
    size_t count = 0;

    explicit recorded_rays(const std::vector<logged_ray>& log) : count(log.size()) {
        constexpr size_t chunk = 1 << 14;
        for (size_t i = 0; i < log.size(); i += chunk)
            chunks.emplace_back(log.begin() + long(i), log.begin() + long(std::min(log.size(), i + chunk)));
    }
};

/// Runs `work` on this thread alone with every query it traces recorded (untimed: logging costs
/// time of its own). The renderer and the bake run in TBB; in a one-thread arena their work runs
/// on the calling thread, so the log is one stream in their order.
template <class work_fn>
recorded_rays record_rays(work_fn work) {
    std::vector<logged_ray> log;
    bvh::log_rays_on_this_thread(&log);
    work();
    bvh::log_rays_on_this_thread(nullptr);
    return recorded_rays(log);
}

/// Seconds to trace every recorded ray through bare traversal, on every core.
inline double replay_seconds(const bvh& accel, const recorded_rays& rays) {
    auto start = stopwatch_clock::now();
    tbb::enumerable_thread_specific<size_t> hits(0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.chunks.size(), 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i)
                              hits.local() += accel.replay(rays.chunks[i]);
                      });
    size_t total = 0;
    for (size_t h : hits) total += h;
    benchmark::DoNotOptimize(total);
    return seconds_since(start);
}

/// The rates of one repetition, each pair measured back to back so that a noisy machine treats
/// both alike; the ratio that matters is the median of the per-repetition ratios.
struct rate_pairs {
    std::vector<double> rates, bare_rates;

    void add(benchmark::State& state, const char* name, double rate, double bare_rate) {
        rates.push_back(rate);
        bare_rates.push_back(bare_rate);
        state.counters[std::string(name) + "_Mrays_per_s"] = rate * 1e-6;
        state.counters["bare_Mrays_per_s"] = bare_rate * 1e-6;
        state.counters["ratio"] = rate / bare_rate;
    }
    static double median(std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0 : v[v.size() / 2];
    }
    double median_rate() const { return median(rates); }
    double median_bare_rate() const { return median(bare_rates); }
    /// The medians, a line each, `what` naming this side, `bare` the replay's.
    void print(const char* what, const char* bare, const char* ratio_note) const {
        fmt::print("{:<18} {:8.3f} Mrays/s (median of {})\n", what, median_rate() * 1e-6, rates.size());
        fmt::print("{:<18} {:8.3f} Mrays/s\n", bare, median_bare_rate() * 1e-6);
        fmt::print("{:<18} {:8.3f} (median of the per-repetition ratios{})\n", "ratio", median_ratio(),
                   ratio_note);
    }
    double median_ratio() const {
        std::vector<double> ratios;
        for (size_t i = 0; i < rates.size(); ++i) ratios.push_back(rates[i] / bare_rates[i]);
        return median(ratios);
    }
};

}  // namespace iblab::bench
