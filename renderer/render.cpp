#include "renderer/render.h"

#include <fmt/core.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_scheduler_observer.h>
#include <xmmintrin.h>

#include <array>
#include <chrono>
#include <thread>

#include "core/error.h"
#include "core/stopwatch.h"

namespace iblab {

namespace {

constexpr int tile_size = 16;
// A tile is traced a block at a time: one ray packet per bounce of the block's paths.
constexpr int block_size = 4;
static_assert(block_size * block_size == bvh::packet_size && tile_size % block_size == 0 &&
              bvh::packet_size <= sampler::batch_size);
constexpr uint64_t aov_stream = 0x5a0f5eedull;

void set_flush_to_zero() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// Flush-to-zero and denormals-are-zero on every worker that joins the arena.
class flush_to_zero_observer : public tbb::task_scheduler_observer {
  public:
    explicit flush_to_zero_observer(tbb::task_arena& arena) : tbb::task_scheduler_observer(arena) {
        observe(true);
    }
    ~flush_to_zero_observer() override { observe(false); }
    void on_scheduler_entry(bool) override { set_flush_to_zero(); }
};

// Per-pixel running sums, in double, in the fixed order of the passes.
using accumulator = render_state;

// Adds one sample to pixel p's sums (a non-finite radiance is dropped and counted: a bug);
// inv_n is 1 / (the sample's index + 1). Returns 1 for a dropped sample. An id layer holds the
// first sample's id until a sample disagrees (id_mixed).
int add_sample(accumulator& acc, size_t p, const sample_result& sample, double inv_n,
               const std::vector<aov_kind>& aovs) {
    vec3 L = sample.radiance;
    bool finite = is_finite(L);
    if (!finite) L = vec3(0);
    for (int c = 0; c < 3; ++c) {  // Welford's running mean and M2
        double& mean = acc.mean[p * 3 + size_t(c)];
        double delta = double(L[c]) - mean;
        mean += delta * inv_n;
        acc.m2[p * 3 + size_t(c)] += delta * (double(L[c]) - mean);
    }
    const first_hit& f = sample.first;
    for (size_t l = 0; l < aovs.size(); ++l) {
        double* sums = acc.layer_sums[l].data();
        auto add = [&](vec3 v) {
            for (int c = 0; c < 3; ++c) sums[p * 3 + size_t(c)] += double(v[c]);
        };
        switch (aovs[l]) {
            case aov_kind::albedo: add(f.albedo); break;
            case aov_kind::normal: add(f.normal); break;
            case aov_kind::irradiance: add(f.irradiance); break;
            case aov_kind::visible_irradiance: add(f.visible_irradiance); break;
            case aov_kind::depth: sums[p] += double(f.depth); break;
            case aov_kind::ao: sums[p] += double(f.ao); break;
            case aov_kind::variance: break;
            case aov_kind::mesh_id:
            case aov_kind::material_id: {
                double id = !f.hit                         ? double(id_background)
                            : aovs[l] == aov_kind::mesh_id ? f.gltf_mesh
                                                           : f.material;
                sums[p] = inv_n == 1 || sums[p] == id ? id : double(id_mixed);
                break;
            }
        }
    }
    return finite ? 0 : 1;
}

std::string format_duration(double seconds) {
    if (!std::isfinite(seconds)) return "?";
    int s = int(seconds + 0.5);
    return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                     : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

int aov_channels(aov_kind kind) {
    return kind == aov_kind::depth || kind == aov_kind::ao || kind == aov_kind::mesh_id ||
                   kind == aov_kind::material_id
               ? 1
               : 3;
}

std::vector<aov_kind> parse_aovs(const std::string& list) {
    return parse_enum_list<aov_kind>(list, "--aov");
}

double render_memory_bytes(int width, int height, const render_options& options) {
    double channels = 3;
    for (aov_kind k : options.aovs) channels += k == aov_kind::variance ? 3 : aov_channels(k);
    // double sums (beauty twice: mean and M2), float images, and the EXR's interleaved copy
    return double(width) * double(height) * ((channels + 3) * 8 + channels * 4 * 2);
}

render_result render(const scene& s, const bvh& accel, const render_options& options,
                     const render_hooks& hooks) {
    IBLAB_CHECK(options.spp > 0);
    const int sample_end = options.sample_end < 0 ? options.spp : options.sample_end;
    IBLAB_CHECK(0 <= options.sample_begin && options.sample_begin <= sample_end && sample_end <= options.spp);
    const int width = s.film.width, height = s.film.height;
    const size_t pixels = size_t(width) * height;
    auto start = stopwatch_clock::now();
    env_sampler env(s.env);
    render_context ctx{s, accel, env};
    auto wants = [&](aov_kind k) {
        return std::find(options.aovs.begin(), options.aovs.end(), k) != options.aovs.end();
    };
    trace_options trace;
    trace.integrator = options.integrator;
    trace.max_depth = options.max_depth;
    trace.light = options.light;
    trace.ao_distance = options.ao_distance;
    trace.ao = wants(aov_kind::ao);
    trace.irradiance = wants(aov_kind::irradiance);
    trace.visible_irradiance = wants(aov_kind::visible_irradiance);
    const float tan_half_fov = std::tan(s.camera.yfov / 2);
    const bool first_hit_layers = trace.ao || trace.irradiance || trace.visible_irradiance;

    accumulator acc = hooks.resume ? *hooks.resume : empty_render_state(width, height, options.aovs);
    if (!hooks.resume) acc.first_sample = uint32_t(options.sample_begin);
    if (!hooks.identity.empty()) acc.identity = hooks.identity;
    IBLAB_CHECK(acc.width == width && acc.height == height && acc.aovs == options.aovs);
    const uint64_t rays_before = acc.rays, nonfinite_before = acc.nonfinite_samples;
    const double seconds_before = acc.seconds;
    int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
    tbb::task_arena arena(std::max(threads, 1));
    flush_to_zero_observer observer(arena);
    struct counters {
        uint64_t rays = 0, nonfinite = 0;
    };
    tbb::enumerable_thread_specific<counters> per_thread;

    // The samples of a block of pixels, traced together, added to their pixels' sums.
    auto count_block = [&](int bx, int by, uint32_t pass, double inv_n, counters& count) {
        std::array<sampler, bvh::packet_size> beauty, aov;
        std::array<camera_sample, bvh::packet_size> samples;
        std::array<uint64_t, bvh::packet_size> pixel;  // pixel_stream()
        std::array<sample_result, bvh::packet_size> results;
        size_t n = 0;
        for (int y = by; y < std::min(by + block_size, height); ++y)
            for (int x = bx; x < std::min(bx + block_size, width); ++x)
                pixel[n++] = pixel_stream(x, y, width);
        sampler::make_batch(options.seed, std::span(pixel).first(n), pass, beauty);
        if (first_hit_layers)
            sampler::make_batch(hash(options.seed, aov_stream), std::span(pixel).first(n), pass, aov);
        for (size_t i = 0; i < n; ++i) {
            int x = int(pixel[i] % uint64_t(width)), y = int(pixel[i] / uint64_t(width));
            ray r = camera_ray(s, beauty[i], x, y, tan_half_fov);
            samples[i] = {r, &beauty[i], first_hit_layers ? &aov[i] : &beauty[i]};  // no layer: no aov draws
        }
        trace_samples(ctx, trace, std::span(samples).first(n), results);
        for (size_t i = 0; i < n; ++i) {
            count.rays += results[i].rays;
            count.nonfinite += add_sample(acc, pixel[i], results[i], inv_n, options.aovs);
        }
    };
    const int tiles_x = (width + tile_size - 1) / tile_size, tiles_y = (height + tile_size - 1) / tile_size;
    auto render_pass = [&](uint32_t pass) {
        const double inv_n = 1.0 / (double(pass - acc.first_sample) + 1);
        tbb::parallel_for(
            tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& range) {
                counters& count = per_thread.local();
                for (int tile = range.begin(); tile != range.end(); ++tile) {
                    int x0 = (tile % tiles_x) * tile_size, y0 = (tile / tiles_x) * tile_size;
                    for (int by = y0; by < std::min(y0 + tile_size, height); by += block_size)
                        for (int bx = x0; bx < std::min(x0 + tile_size, width); bx += block_size)
                            count_block(bx, by, pass, inv_n, count);
                }
            });
    };

    const double setup_seconds = seconds_since(start);
    double last_print = -1;
    int spp = 0;  // passes of this run
    const int todo = sample_end - int(acc.first_sample + acc.samples);
    auto totals = [&] {
        counters all;
        for (const counters& c : per_thread) all.rays += c.rays, all.nonfinite += c.nonfinite;
        return all;
    };
    set_flush_to_zero();
    arena.execute([&] {
        while (spp < todo && !(hooks.stop && hooks.stop->load())) {
            double elapsed = seconds_since(start);
            // whole passes only: stop before a pass that would overrun the budget
            if (options.time_budget > 0 && spp > 0 &&
                elapsed + (elapsed - setup_seconds) / spp > options.time_budget)
                break;
            render_pass(acc.first_sample + acc.samples);
            ++acc.samples;
            ++spp;
            elapsed = seconds_since(start);
            counters all = totals();
            acc.rays = rays_before + all.rays;
            acc.nonfinite_samples = nonfinite_before + all.nonfinite;
            acc.seconds = seconds_before + elapsed;
            if (hooks.after_pass) hooks.after_pass(acc);
            if (!options.quiet && (elapsed - last_print > 0.5 || spp == todo)) {
                last_print = elapsed;
                double eta = options.time_budget > 0 ? std::max(0.0, options.time_budget - elapsed)
                                                     : (elapsed - setup_seconds) / spp * (todo - spp);
                if (options.time_budget > 0 && options.spp < std::numeric_limits<int>::max())
                    eta = std::min(eta, (elapsed - setup_seconds) / spp * (todo - spp));
                fmt::print(stderr, "\rrender: {} spp{}  {:.2f} Msamples/s  {:.2f} Mrays/s  ETA {}   ",
                           acc.samples,
                           options.spp < std::numeric_limits<int>::max()
                               ? fmt::format("/{}", sample_end - acc.first_sample)
                               : "",
                           double(spp) * double(pixels) / elapsed * 1e-6, double(all.rays) / elapsed * 1e-6,
                           format_duration(eta));
            }
        }
    });
    if (!options.quiet) fmt::print(stderr, "\n");

    render_result result = result_from_state(std::move(acc));
    result.seconds = seconds_since(start);
    result.setup_seconds = setup_seconds;
    return result;
}

render_result result_from_state(render_state state) {
    render_result result;
    const int width = state.width, height = state.height;
    const size_t pixels = size_t(width) * size_t(height);
    const double spp = state.samples;
    result.spp = int(state.samples);
    result.rays = state.rays;
    result.nonfinite_samples = state.nonfinite_samples;
    result.seconds = state.seconds;
    result.beauty = image(width, height, 3);
    for (size_t i = 0; i < pixels * 3; ++i) result.beauty.data[i] = float(state.mean[i]);
    for (size_t l = 0; l < state.aovs.size(); ++l) {
        aov_kind k = state.aovs[l];
        image layer(width, height, aov_channels(k));
        for (size_t i = 0; i < layer.data.size(); ++i)
            layer.data[i] =
                k == aov_kind::variance
                    ? (spp > 1 ? float(state.m2[i] / (spp - 1) / spp) : 0.0f)  // variance of the mean
                : k == aov_kind::mesh_id || k == aov_kind::material_id ? float(state.layer_sums[l][i])
                : spp > 0                                              ? float(state.layer_sums[l][i] / spp)
                                                                       : 0.0f;
        result.layers.emplace_back(k, std::move(layer));
    }
    result.state = std::move(state);
    return result;
}

}  // namespace iblab
