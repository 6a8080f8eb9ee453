// The SH ringing sweep: a real map with a sun painted in at a fixed direction and solid angle,
// its radiance growing from 1 to 1e5 times the map's mean: the 9-term SH irradiance against the
// brute-force convolution, the fraction of directions where it goes negative, and what each
// window against ringing costs in accuracy. Both SH and the convolution are linear in the map,
// so each is computed once for the map without its sun and once for the sun alone, then mixed.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "approx/irradiance_convolve.h"
#include "approx/sh9.h"
#include "scene/envmap.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double rel_threshold = 0.1;
// a direction counts as negative where E < -this x the mean irradiance: the non-negative window
// is searched on a finite set of directions (approx/sh9.cpp), so it can leave float-level dips
constexpr double negative_tolerance = 1e-3;

sh9 mix(const sh9& a, const sh9& b, float k) {
    sh9 s;
    for (size_t i = 0; i < 9; ++i) s.coefficients[i] = a.coefficients[i] + k * b.coefficients[i];
    return s;
}

float min_channel(vec3 v) {
    return std::min(v.x, std::min(v.y, v.z));
}

}  // namespace

sweep_result run_sh_ringing_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "sun radiance / the map's mean radiance (1 to 1e5)";
    const sweep_env env = load_sweep_env(options);
    const std::string& path = env.path;
    const vec3 sd = env.sun_direction;
    const painted_sun& painted = env.sun;
    const envmap &base = painted.without_sun, &sun = painted.sun_only;
    const double mean = painted.map_mean, sun_solid_angle = painted.solid_angle;
    const int sun_texels = painted.texels;

    const int width = options.quick ? 32 : 64, height = width / 2;
    const envmap e_base = convolve_irradiance(base, width, height),
                 e_sun = convolve_irradiance(sun, width, height);
    const sh9 sh_base = project_sh9(base), sh_sun = project_sh9(sun);
    // the directions where negativity is looked for: finer than the convolution's
    const envmap fine = constant_envmap(vec3(0.0f), options.quick ? 128 : 256, options.quick ? 64 : 128);

    const std::vector<double> ranges = log_grid(1, 1e5, options.quick ? 11 : 26);
    const std::array windows = {sh_window::none, sh_window::hann, sh_window::lanczos,
                                sh_window::non_negative};
    std::vector<sweep_series> rel(windows.size()), neg(windows.size()), depth(windows.size());
    for (size_t w = 0; w < windows.size(); ++w) {
        const std::string label = "SH9, window " + to_string(windows[w]);
        rel[w].label = neg[w].label = depth[w].label = label;
    }
    for (double range : ranges) {
        const float k = float(range * mean);
        const sh9 light = mix(sh_base, sh_sun, k);
        for (size_t w = 0; w < windows.size(); ++w) {
            const std::array<float, 3> weights = sh9_window_weights(light, windows[w]);
            double err2 = 0, ref2 = 0, ref_mean = 0, lowest = HUGE_VAL;
            for (int t = 0; t < e_base.texel_count(); ++t) {
                vec3 n = *texel_point_direction(e_base, t, {0.5f, 0.5f});
                vec3 ref = e_base.texels[size_t(t)] + k * e_sun.texels[size_t(t)];
                vec3 d = sh9_irradiance(light, n, weights) - ref;
                double omega = texel_solid_angle(e_base, t);
                err2 += omega * double(dot(d, d));
                ref2 += omega * double(dot(ref, ref));
                ref_mean += omega * double(average(ref));
            }
            double negative = 0;
            const double tolerance = negative_tolerance * ref_mean / (4 * std::numbers::pi);
            for (int t = 0; t < fine.texel_count(); ++t) {
                float e = min_channel(
                    sh9_irradiance(light, *texel_point_direction(fine, t, {0.5f, 0.5f}), weights));
                lowest = std::min(lowest, double(e));
                if (double(e) < -tolerance) negative += texel_solid_angle(fine, t);
            }
            rel[w].x.push_back(range);
            rel[w].y.push_back(std::sqrt(err2 / ref2));
            neg[w].x.push_back(range);
            neg[w].y.push_back(negative / (4 * std::numbers::pi));
            depth[w].x.push_back(range);
            depth[w].y.push_back(lowest / (ref_mean / (4 * std::numbers::pi)));
        }
    }
    r.charts.push_back({"relative_rms_error",
                        "9-term SH irradiance against the convolution, with a growing sun",
                        "sun radiance / mean radiance of the map",
                        "relative RMS error (solid-angle weighted)",
                        true,
                        true,
                        rel,
                        {},
                        ""});
    r.charts.push_back({"negative_fraction",
                        "Fraction of directions where the SH irradiance is negative",
                        "sun radiance / mean radiance of the map",
                        "fraction of the sphere where E < -0.001 mean E",
                        true,
                        false,
                        neg,
                        {},
                        ""});
    r.charts.push_back({"lowest_irradiance",
                        "Lowest SH irradiance over the sphere / the true mean irradiance",
                        "sun radiance / mean radiance of the map",
                        "min E_SH / mean E",
                        true,
                        false,
                        depth,
                        {},
                        ""});
    for (size_t w = 0; w < windows.size(); ++w) {
        r.crossings.push_back(
            {rel[w].label, "sun", "negative fraction", 0, first_crossing(neg[w].x, neg[w].y, 0)});
        r.crossings.push_back({rel[w].label, "sun", "relative RMS", rel_threshold,
                               first_crossing(rel[w].x, rel[w].y, rel_threshold)});
    }
    r.details = {{"env", path},
                 {"sun_direction", {sd.x, sd.y, sd.z}},
                 {"sun_elevation_deg", sweep_sun_elevation_deg},
                 {"sun_azimuth_deg", sweep_sun_azimuth_deg},
                 {"sun_radius_deg", sweep_sun_radius_deg},
                 {"sun_solid_angle_sr", sun_solid_angle},
                 {"sun_texels", sun_texels},
                 {"map_mean_radiance", mean},
                 {"convolution_size", {width, height}},
                 {"negativity_grid", {fine.width, fine.height}}};

    // where each fixed window first goes negative: E = a + k b is linear in the sun's radiance k,
    // so over the fine directions the onset is the least -a / b where b < 0 <= a
    std::vector<std::optional<double>> onset(windows.size());
    for (size_t w = 0; w < 3; ++w) {
        const std::array<float, 3> weights = sh9_window_weights(sh_base, windows[w]);
        for (int t = 0; t < fine.texel_count(); ++t) {
            vec3 n = *texel_point_direction(fine, t, {0.5f, 0.5f});
            vec3 a = sh9_irradiance(sh_base, n, weights), b = sh9_irradiance(sh_sun, n, weights);
            for (int c = 0; c < 3; ++c)
                if (b[c] < 0 && a[c] >= 0) {
                    double range = -double(a[c]) / double(b[c]) / mean;
                    if (!onset[w] || range < *onset[w]) onset[w] = range;
                }
        }
        r.details["negative_onset_" + to_string(windows[w])] =
            onset[w] ? nlohmann::json(*onset[w]) : nlohmann::json(nullptr);
    }
    // the non-negative window's dips below zero, left by its finite search
    double nn_lowest = 0;
    for (double v : depth[3].y) nn_lowest = std::min(nn_lowest, v);
    r.details["negative_tolerance"] = negative_tolerance;
    r.details["non_negative_lowest_over_mean"] = nn_lowest;
    std::optional<double> none_neg = onset[0], nn_neg = first_crossing(neg[3].x, neg[3].y, 0);
    if (none_neg) {  // the onset, marked on the chart of the negative fraction
        r.charts[1].markers.push_back(*none_neg);
        r.charts[1].marker_label = "no window: negative from here";
    }
    const size_t last = ranges.size() - 1;
    const std::optional<double> rel_crossing = first_crossing(rel[0].x, rel[0].y, rel_threshold);
    r.summary = fmt::format(
        "With a sun of {:.0f} degrees radius ({:.2g} sr) painted into {} at elevation {:.0f} degrees, the "
        "9-term SH irradiance (no window) {}; at a sun 1e5 times the map's mean radiance {:.1f}% of the "
        "sphere is negative, down to {:.2f} times the true mean irradiance. hann (negative past {}) leaves "
        "{:.1f}% negative, lanczos (past {}) "
        "{:.1f}%, non-negative {} (its lowest value {:.1e} of the mean). Relative RMS error against the "
        "convolution at 1e5: none {:.3f}, "
        "hann {:.3f}, lanczos {:.3f}, non-negative {:.3f}; at 1 (no sun): none {:.3f}, hann {:.3f}, "
        "lanczos {:.3f}, non-negative {:.3f}. With no window the relative RMS error {}.",
        sweep_sun_radius_deg, sun_solid_angle, env.file_name, sweep_sun_elevation_deg,
        none_neg ? fmt::format("first goes negative at a sun {:.4g} times the map's mean radiance", *none_neg)
                 : "never goes negative over the range",
        100 * neg[0].y[last], depth[0].y[last], onset[1] ? fmt::format("{:.4g}", *onset[1]) : "never",
        100 * neg[1].y[last], onset[2] ? fmt::format("{:.4g}", *onset[2]) : "never", 100 * neg[2].y[last],
        nn_neg ? fmt::format("still {:.2f}% (a bug)", 100 * neg[3].y[last]) : "none at any sun intensity",
        nn_lowest, rel[0].y[last], rel[1].y[last], rel[2].y[last], rel[3].y[last], rel[0].y[0], rel[1].y[0],
        rel[2].y[0], rel[3].y[0],
        rel_crossing ? fmt::format("exceeds {} past a sun {:.4g} times the mean radiance", rel_threshold,
                                   *rel_crossing)
                     : fmt::format("stays below {} over the whole range", rel_threshold));
    return r;
}

}  // namespace iblab
