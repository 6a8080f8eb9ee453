// The parallax sweep: a mirror sphere moved from the centre of a room towards one of its walls.
// The room is a cube with the environment map painted on its walls as seen from the centre (a
// wall point q shows the map at q / |q|). Reflection mapping looks the map up in the reflected
// direction r, as if the walls were at infinity; the reflected ray really meets the wall at q,
// whose colour is the map at q / |q|. The error is the angle between r and q / |q|, and the
// radiance difference it makes, over the sphere's visible half (orthographic view along -Z).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "renderer/fresnel.h"
#include "scene/envmap.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double sphere_radius = 0.1;  // in room half-sizes
constexpr double angle_threshold_deg = 5;
constexpr double far_room = 1e6;  // "at infinity"

struct parallax_error {
    double mean_angle_deg = 0, max_angle_deg = 0, mean_radiance = 0;  // radiance: mean |dL| / mean L
};

parallax_error measure(const envmap& env, double mean_radiance, double offset, double room, int grid) {
    const vec3 centre{float(offset), 0, 0}, wo{0, 0, 1};
    parallax_error e;
    int count = 0;
    double dl = 0;
    for (int j = 0; j < grid; ++j)
        for (int i = 0; i < grid; ++i) {
            // a pixel centre of the sphere's projected disk
            double a = -1 + (2 * i + 1.0) / grid, b = -1 + (2 * j + 1.0) / grid;
            if (a * a + b * b >= 1) continue;
            vec3 n{float(a), float(b), float(std::sqrt(1 - a * a - b * b))};
            vec3 p = centre + float(sphere_radius) * n, r = reflect(wo, n);
            vec3 q = exit_point_of_box(p, r, room), truth = normalize(q);
            double angle =
                std::atan2(double(length(cross(r, truth))), double(dot(r, truth))) * 180 / std::numbers::pi;
            e.mean_angle_deg += angle;
            e.max_angle_deg = std::max(e.max_angle_deg, angle);
            vec3 d = env_radiance(env, r) - env_radiance(env, truth);
            dl += double(std::abs(d.x) + std::abs(d.y) + std::abs(d.z)) / 3;
            ++count;
        }
    e.mean_angle_deg /= count;
    e.mean_radiance = dl / count / mean_radiance;
    return e;
}

}  // namespace

vec3 exit_point_of_box(vec3 p, vec3 r, double half) {
    double t = HUGE_VAL;
    for (int k = 0; k < 3; ++k)
        if (r[k] != 0) t = std::min(t, ((r[k] > 0 ? half : -half) - double(p[k])) / double(r[k]));
    return p + float(t) * r;
}

sweep_result run_parallax_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "the mirror sphere's distance from the room's centre towards a wall (room half-sizes)";
    const sweep_env loaded = load_sweep_env(options);
    const std::string& path = loaded.path;
    const envmap& env = loaded.map;
    const double mean = mean_radiance(env);

    const int grid = options.quick ? 48 : 160;
    const std::vector<double> offsets = linear_grid(0, 1 - sphere_radius - 0.05, options.quick ? 18 : 86);
    sweep_chart angle{"angle_error",
                      "Reflection mapping against the reflected ray's true wall point",
                      "sphere centre's distance from the room centre (room half-sizes)",
                      "angle between lookup and true directions (degrees)",
                      false,
                      false,
                      {},
                      {},
                      ""};
    sweep_chart radiance{"radiance_error",
                         "Reflection mapping's radiance error on the sphere",
                         "sphere centre's distance from the room centre (room half-sizes)",
                         "mean |L_lookup - L_true| / mean L of the map",
                         false,
                         false,
                         {},
                         {},
                         ""};
    for (double room : {1.0, far_room}) {
        const std::string label = room == 1 ? "room half-size 1" : "room at infinity (half-size 1e6)";
        sweep_series mean_a{"mean, " + label, offsets, {}}, max_a{"max, " + label, offsets, {}},
            rad{label, offsets, {}};
        for (double s : offsets) {
            parallax_error e = measure(env, mean, s, room, grid);
            mean_a.y.push_back(e.mean_angle_deg);
            max_a.y.push_back(e.max_angle_deg);
            rad.y.push_back(e.mean_radiance);
        }
        r.crossings.push_back({"reflection mapping", label, "mean angle (degrees)", angle_threshold_deg,
                               first_crossing(mean_a.x, mean_a.y, angle_threshold_deg)});
        angle.series.push_back(mean_a);
        angle.series.push_back(max_a);
        radiance.series.push_back(rad);
    }
    r.charts = {angle, radiance};
    r.details = {{"env", path},
                 {"sphere_radius", sphere_radius},
                 {"rays_grid", grid},
                 {"room_half_sizes", {1.0, far_room}},
                 {"map_mean_radiance", mean}};
    const sweep_series &near = angle.series[0], &far = angle.series[2];
    r.summary = fmt::format(
        "A mirror sphere of radius {:.1f} in a room of half-size 1: at the centre reflection mapping's mean "
        "angular error is {:.2f} degrees (max {:.1f}), with the room at infinity {:.1e} degrees. Moving "
        "towards a wall, the mean error exceeds {:.0f} degrees {} room half-sizes from the centre and "
        "reaches {:.1f} degrees (max {:.1f}) at {:.2f}, a mean radiance error of {:.2f} times the map's mean "
        "radiance on {}; with the room at infinity it stays below {:.1e} degrees.",
        sphere_radius, near.y[0], angle.series[1].y[0], far.y[0], angle_threshold_deg,
        crossing_text(r.crossings[0].at, "", 2), near.y.back(), angle.series[1].y.back(), offsets.back(),
        radiance.series[0].y.back(), loaded.file_name, peak(far).y);
    return r;
}

}  // namespace iblab
