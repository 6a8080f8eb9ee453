// The sampling sweep: the ground truth's own stability. A Lambertian ball on Lambertian ground
// under the lit sweeps' map, its sun cut out and painted back in at a radius shrinking from 32
// to 0.5 degrees (1 with --quick, where BSDF sampling would hit a smaller sun too rarely for its
// mean to be tested), its radiance raised so that radiance x solid angle stays fixed (the same
// energy). The path tracer renders it with each light_sampling strategy at the same spp, as two
// halves of independent seeds: the squared difference of the halves gives each pixel's variance
// of the mean whatever the samples' stratification, and the halves' mean is the image. Per
// strategy and sun: the image mean with its standard error, the variance per sample and per
// second of rendering (both relative to the mean squared), and the fireflies (pixels over 10
// times the median of their 8 neighbours).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "core/error.h"
#include "renderer/bvh.h"
#include "renderer/render.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double sun_irradiance_over_sky = 10;  // the sun's irradiance facing it / (pi x map mean)
constexpr double ratio_threshold = 100;         // a strategy's variance over MIS's
constexpr double firefly_factor = 10;
constexpr double z_limit = 4;  // |z| of two estimators' means that counts as a disagreement
constexpr std::array strategies = {light_sampling::mis, light_sampling::bsdf, light_sampling::env};

scene ball_on_ground(int width, int height) {
    scene s;
    s.source = "sampling sweep";
    mesh ground;
    ground.name = "ground";
    const float h = 20;
    ground.positions = {{-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}};
    ground.normals = std::vector<vec3>(4, vec3{0, 1, 0});
    ground.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh ball = icosphere(3);
    ball.name = "ball";
    for (vec3& p : ball.positions) p = p * 0.5f + vec3{0, 0.5f, 0};
    ball.material = 1;
    s.meshes = {ground, ball};
    material g, b;
    g.base_color = vec3(0.5f);
    b.base_color = vec3(0.8f);
    s.materials = {g, b};
    s.camera = look_at({0, 2.4f, 2.6f}, {0, 0.35f, 0}, {0, 1, 0}, 40 * pi / 180);
    s.film = {width, height};
    return s;
}

// One strategy at one sun: the halves' statistics.
struct sampling_measure {
    double mean = 0, standard_error = 0;  // of the image mean (per pixel: the channels' mean)
    double variance_per_sample = 0;       // mean over pixels of the variance of one sample, / mean^2
    double variance_per_second = 0;       // of a pixel given one second of the cores, / mean^2
    double seconds = 0, firefly_fraction = 0;
    int fireflies = 0;
    uint64_t dropped_samples = 0;    // non-finite samples the renderer dropped (a bug)
    double pixel_mean_variance = 0;  // the mean over pixels of the variance of the pixel's mean
};

double channel_mean(const image& img, int x, int y) {
    return (double(img.at(x, y, 0)) + double(img.at(x, y, 1)) + double(img.at(x, y, 2))) / 3;
}

// Pixels over `firefly_factor` times the median of their (up to 8) neighbours.
int count_fireflies(const std::vector<double>& v, int width, int height) {
    int count = 0;
    std::vector<double> around;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            around.clear();
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int xx = x + dx, yy = y + dy;
                    if ((dx || dy) && xx >= 0 && yy >= 0 && xx < width && yy < height)
                        around.push_back(v[size_t(yy * width + xx)]);
                }
            std::sort(around.begin(), around.end());
            const size_t mid = around.size() / 2;
            double median = around.size() % 2 ? around[mid] : (around[mid - 1] + around[mid]) / 2;
            count += v[size_t(y * width + x)] > firefly_factor * median;
        }
    return count;
}

sampling_measure measure(const scene& s, const bvh& accel, light_sampling strategy, int spp_half,
                         uint64_t seed) {
    render_options o;
    o.light = strategy;
    o.spp = spp_half;
    o.quiet = true;
    std::array<render_result, 2> half;
    sampling_measure m;
    for (int k = 0; k < 2; ++k) {
        o.seed = hash(seed, uint64_t(k));
        half[size_t(k)] = render(s, accel, o);
        m.seconds += half[size_t(k)].seconds;
        m.dropped_samples += half[size_t(k)].nonfinite_samples;
    }
    const int w = s.film.width, h = s.film.height;
    const double n = double(w) * double(h);
    std::vector<double> v(size_t(w * h));
    double sum = 0, var_sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double a = channel_mean(half[0].beauty, x, y), b = channel_mean(half[1].beauty, x, y);
            v[size_t(y * w + x)] = (a + b) / 2;
            sum += (a + b) / 2;
            var_sum += (a - b) * (a - b) / 4;  // E[(a - b)^2] = 2 var(half): var((a + b) / 2) = that / 4
        }
    m.mean = sum / n;
    m.pixel_mean_variance = var_sum / n;
    m.standard_error = std::sqrt(var_sum) / n;
    const double mean2 = m.mean * m.mean;
    m.variance_per_sample = m.pixel_mean_variance * 2 * spp_half / mean2;
    // a pixel's share of the time: seconds / pixels; its variance falls as 1 / its time
    m.variance_per_second = m.pixel_mean_variance * m.seconds / n / mean2;
    m.fireflies = count_fireflies(v, w, h);
    m.firefly_fraction = m.fireflies / n;
    return m;
}

// "below a radius of 1.41 degrees", for where a ratio first exceeds its threshold as the sun shrinks.
std::string below_radius(const std::optional<double>& at, double largest) {
    if (!at) return "at no radius swept";
    if (*at >= largest) return fmt::format("already at the largest sun ({:g} degrees)", largest);
    return fmt::format("below a radius of {:.2f} degrees", *at);
}

double load_average() {
    std::ifstream in("/proc/loadavg");
    double one = 0;
    in >> one;
    return in ? one : -1;
}

// The map with each texel split into k x k texels of its radiance: the same function of direction
// (a cube map's faces and an angular map's square split alike, their rows being contiguous).
envmap split_texels(const envmap& map, int k) {
    envmap out = map;
    const int rows = map.texel_count() / map.width;
    out.width = map.width * k;
    out.height = map.height * k;
    out.texels.assign(size_t(map.texel_count()) * size_t(k) * size_t(k), vec3(0));
    for (int y = 0; y < rows * k; ++y)
        for (int x = 0; x < out.width; ++x)
            out.texels[size_t(y) * size_t(out.width) + size_t(x)] =
                map.texels[size_t(y / k) * size_t(map.width) + size_t(x / k)];
    return out;
}

// The map, its texels split until the smallest sun of the sweep covers at least `texels` of them
// (a coarse map has no texel centre within a 1-degree disk).
envmap map_resolving(const envmap& map, vec3 sun, double radius_deg, int texels) {
    envmap fine = map;
    for (int k = 2; paint_sun(fine, sun, radius_deg).texels < texels; k *= 2) {
        if (size_t(map.texel_count()) * size_t(k) * size_t(k) > max_env_texels)
            throw error(
                map.file,
                fmt::format("too coarse for a sun of {:g} degrees even with its texels split", radius_deg));
        fine = split_texels(map, k);
    }
    return fine;
}

}  // namespace

sweep_result run_sampling_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "the sun's radius (degrees), its radiance x solid angle fixed";
    const sweep_env env = load_sweep_env(options);
    std::vector<double> radii = log_grid(options.quick ? 1 : 0.5, 32, options.quick ? 5 : 13);
    std::reverse(radii.begin(), radii.end());  // the sun shrinks along the sweep
    const envmap map = map_resolving(env.map, env.sun_direction, radii.back(), 16);
    const int width = options.quick ? 48 : 128, height = options.quick ? 36 : 96;
    const int spp_half = options.quick ? 64 : 256;
    const double load_before = load_average();
    scene s = ball_on_ground(width, height);
    const bvh accel(s);
    const double sun_irradiance = sun_irradiance_over_sky * std::numbers::pi * env.sun.map_mean;

    std::vector<std::vector<sampling_measure>> at(strategies.size());
    nlohmann::json suns = nlohmann::json::array();
    for (size_t i = 0; i < radii.size(); ++i) {
        painted_sun p = paint_sun(map, env.sun_direction, radii[i]);
        const double radiance = sun_irradiance / p.solid_angle;
        s.env = p.without_sun;
        for (size_t t = 0; t < s.env.texels.size(); ++t)
            s.env.texels[t] += float(radiance) * p.sun_only.texels[t];
        suns.push_back({{"radius_deg", radii[i]},
                        {"texels", p.texels},
                        {"solid_angle_sr", p.solid_angle},
                        {"radiance_over_map_mean", radiance / env.sun.map_mean}});
        for (size_t k = 0; k < strategies.size(); ++k) {
            at[k].push_back(measure(s, accel, strategies[k], spp_half, hash(uint64_t(i), uint64_t(k))));
            r.dropped_samples += at[k].back().dropped_samples;
        }
    }

    auto chart = [&](std::string name, std::string title, std::string ylabel, bool log_y) {
        return sweep_chart{std::move(name),
                           std::move(title),
                           "sun radius (degrees; radiance x solid angle fixed)",
                           std::move(ylabel),
                           true,
                           log_y,
                           {},
                           {},
                           ""};
    };
    sweep_chart per_sample =
                    chart("variance_per_sample", "Variance of one sample as the sun shrinks (same energy)",
                          "variance per sample / mean^2", true),
                per_second =
                    chart("variance_per_second", "Variance of a pixel given one second of the 2 shared cores",
                          "variance of a pixel's mean x its seconds / mean^2", true),
                ratio = chart("variance_over_mis", "Samples needed for MIS's noise, relative to MIS",
                              "variance per sample / MIS's", true),
                fireflies = chart("fireflies", "Fireflies: pixels over 10 x the median of their neighbours",
                                  "fraction of the pixels", false),
                agreement = chart("mean_agreement", "Each estimator's image mean against the others",
                                  "z = difference / its standard error", false);
    const std::vector<std::pair<size_t, size_t>> pairs = {{1, 0}, {2, 0}, {1, 2}};
    double largest_z = 0;
    for (size_t k = 0; k < strategies.size(); ++k) {
        const std::string name = to_string(strategies[k]);
        sweep_series a{name, radii, {}}, b{name, radii, {}}, c{name, radii, {}}, f{name, radii, {}};
        for (size_t i = 0; i < radii.size(); ++i) {
            a.y.push_back(at[k][i].variance_per_sample);
            b.y.push_back(at[k][i].variance_per_second);
            c.y.push_back(at[k][i].variance_per_sample / at[0][i].variance_per_sample);
            f.y.push_back(at[k][i].firefly_fraction);
        }
        per_sample.series.push_back(a);
        per_second.series.push_back(b);
        fireflies.series.push_back(f);
        if (k == 0) continue;
        ratio.series.push_back(c);
        sweep_series t{name + ", per second", radii, {}};
        for (size_t i = 0; i < radii.size(); ++i)
            t.y.push_back(at[k][i].variance_per_second / at[0][i].variance_per_second);
        r.crossings.push_back({name, "variance per sample", "over MIS's", ratio_threshold,
                               first_crossing(radii, c.y, ratio_threshold)});
        r.crossings.push_back({name, "variance per second", "over MIS's", ratio_threshold,
                               first_crossing(radii, t.y, ratio_threshold)});
        ratio.series.push_back(t);
    }
    for (auto [k, l] : pairs) {
        sweep_series z{fmt::format("{} - {}", to_string(strategies[k]), to_string(strategies[l])), radii, {}};
        for (size_t i = 0; i < radii.size(); ++i) {
            const sampling_measure &a = at[k][i], &b = at[l][i];
            z.y.push_back((a.mean - b.mean) / std::hypot(a.standard_error, b.standard_error));
            largest_z = std::max(largest_z, std::abs(z.y.back()));
        }
        agreement.series.push_back(z);
    }
    r.charts = {per_sample, per_second, ratio, fireflies, agreement};

    nlohmann::json measures = nlohmann::json::object();
    for (size_t k = 0; k < strategies.size(); ++k) {
        nlohmann::json list = nlohmann::json::array();
        for (const sampling_measure& m : at[k])
            list.push_back({{"mean", m.mean},
                            {"standard_error", m.standard_error},
                            {"variance_per_sample", m.variance_per_sample},
                            {"variance_per_second", m.variance_per_second},
                            {"seconds", m.seconds},
                            {"fireflies", m.fireflies}});
        measures[to_string(strategies[k])] = list;
    }
    const double load_after = load_average();
    r.details = {{"env", env.path},
                 {"map_size", {map.width, map.height}},  // its texels split where the map is too coarse
                 {"sun_direction", {env.sun_direction.x, env.sun_direction.y, env.sun_direction.z}},
                 {"sun_irradiance", sun_irradiance},
                 {"suns", suns},
                 {"film", {width, height}},
                 {"spp", 2 * spp_half},
                 {"halves_spp", spp_half},
                 {"measures", measures},
                 {"largest_abs_z", largest_z},
                 {"z_limit", z_limit},
                 {"load_average_1min", {load_before, load_after}}};

    const auto &mis = at[0], &bsdf = at[1], &ev = at[2];
    auto growth = [](const std::vector<sampling_measure>& m) {
        return m.back().variance_per_sample / m.front().variance_per_sample;
    };
    auto spread = [](const std::vector<sampling_measure>& m) {  // largest over smallest along the sweep
        auto [lo, hi] = std::minmax_element(m.begin(), m.end(), [](const auto& a, const auto& b) {
            return a.variance_per_sample < b.variance_per_sample;
        });
        return hi->variance_per_sample / lo->variance_per_sample;
    };
    const series_peak bsdf_fireflies = peak(fireflies.series[1]);
    double other_fireflies = 0;
    for (size_t k : {size_t(0), size_t(2)})
        other_fireflies = std::max(other_fireflies, peak(fireflies.series[k]).y);
    const size_t comparisons = pairs.size() * radii.size();
    int disagreements = 0;
    for (const sweep_series& z : agreement.series)
        for (double v : z.y) disagreements += std::abs(v) > z_limit;
    auto below = [&](size_t k) { return below_radius(r.crossings[k].at, radii.front()); };
    const std::string env_text =
        r.crossings[2].at || r.crossings[3].at
            ? fmt::format("{} (samples) and {} (time)", below(2), below(3))
            : fmt::format("never does (at most {:.2f} times MIS's variance per sample)",
                          peak(ratio.series[2]).y);
    r.summary = fmt::format(
        "A ball on the ground under {} with its sun cut out and painted back in at a fixed energy (its "
        "irradiance {:.0f} x pi x the map's mean), shrinking from {:g} to {:g} degrees of radius (its "
        "radiance "
        "from {:.3g} to {:.3g} times the map's mean), {} spp at {} x {}. Without environment importance "
        "sampling (bsdf) the variance per sample grows {:.0f} times, from {:.3g} to {:.3g} of the mean "
        "squared, "
        "and up to {:.1f}% of the pixels are fireflies (at {:.3g} degrees); with the environment sample "
        "alone "
        "(env) the variance per sample stays within a factor of {:.2f} over the sweep and with MIS within "
        "{:.2f} ({:.3g} at the largest sun, {:.3g} at the smallest), with at most {:.1f}% fireflies. BSDF "
        "sampling needs over {:.0f} times MIS's samples for the same noise {}, and over {:.0f} times its "
        "time "
        "{}; env sampling {}. The variance of a pixel given one second of the cores at the smallest sun, "
        "relative to "
        "the mean squared (load average {:.1f} then {:.1f} on 2 shared cores): bsdf {:.3g}, env {:.3g}, mis "
        "{:.3g}. The estimators agree in the mean: {} of {} pairwise z-tests exceed |z| = {:.0f} (largest "
        "|z| {:.2f}).",
        env.file_name, sun_irradiance_over_sky, radii.front(), radii.back(),
        suns.front()["radiance_over_map_mean"].get<double>(),
        suns.back()["radiance_over_map_mean"].get<double>(), 2 * spp_half, width, height, growth(bsdf),
        bsdf.front().variance_per_sample, bsdf.back().variance_per_sample, 100 * bsdf_fireflies.y,
        bsdf_fireflies.x, spread(ev), spread(mis), mis.front().variance_per_sample,
        mis.back().variance_per_sample, 100 * other_fireflies, ratio_threshold, below(0), ratio_threshold,
        below(1), env_text, load_before, load_after, bsdf.back().variance_per_second,
        ev.back().variance_per_second, mis.back().variance_per_second, disagreements, comparisons, z_limit,
        largest_z);
    return r;
}

}  // namespace iblab
