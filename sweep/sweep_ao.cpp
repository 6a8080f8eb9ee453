// The AO separation sweep: a point on open ground (normal +Y) under an occluder of growing size,
// a wall or a canopy (a spherical cap over the zenith), lit by a uniform sky and by a
// sun-dominated map. The lecture's AO x E(n) against the visible irradiance, the integral of
// V L cos. Both AO and the visible irradiance are sums over the map's texels (centre direction,
// exact solid angle) with the occluder's visibility in closed form, so the AO carries no sampling
// noise: the error is the separation of V from L alone. E(n) is the library's convolution.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "approx/irradiance_convolve.h"
#include "scene/envmap.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double sun_range = 1e4;
constexpr double rel_threshold = 0.1;
constexpr double azimuth_wall_deg = 60;  // the wall's elevation in the chart against the sun's azimuth

using visibility = std::function<bool(vec3)>;

// A wall at x = 1 from the ground up to the elevation `size_deg` seen from the point (height
// tan(size)), infinite along z, turned by `turn_deg` about +Y (from +X towards +Z).
visibility wall(double size_deg, double turn_deg) {
    const double h = std::tan(size_deg * std::numbers::pi / 180), t = turn_deg * std::numbers::pi / 180;
    const double c = std::cos(t), s = std::sin(t);
    return [=](vec3 w) {
        double x = c * double(w.x) + s * double(w.z);  // the direction in the wall's frame
        return !(size_deg > 0 && x > 0 && double(w.y) < h * x);
    };
}

// A canopy blocking the polar angles below `size_deg` (a cap over the zenith).
visibility canopy(double size_deg) {
    const double c = std::cos(size_deg * std::numbers::pi / 180);
    return [=](vec3 w) { return !(size_deg > 0 && double(w.y) > c); };
}

// The map's texels above the ground as the quadrature's points.
struct hemisphere_quadrature {
    std::vector<vec3> direction;
    std::vector<double> cos_omega, radiance_cos_omega;  // cos x solid angle, and times the radiance

    explicit hemisphere_quadrature(const envmap& env) {
        for (int t = 0; t < env.texel_count(); ++t) {
            std::optional<vec3> d = texel_point_direction(env, t, {0.5f, 0.5f});
            if (!d || d->y <= 0) continue;
            double co = double(d->y) * texel_solid_angle(env, t);
            direction.push_back(world_from_map(env, *d));
            cos_omega.push_back(co);
            radiance_cos_omega.push_back(co * double(average(env.texels[size_t(t)])));
        }
    }
};

struct separation {
    double ao = 0, visible = 0, product = 0, rel_error = 0;  // rel_error = (AO E - visible) / visible
};

separation separate(const hemisphere_quadrature& q, double irradiance, const visibility& v) {
    double ao = 0, visible = 0;
    for (size_t i = 0; i < q.direction.size(); ++i)
        if (v(q.direction[i])) {
            ao += q.cos_omega[i];
            visible += q.radiance_cos_omega[i];
        }
    separation s;
    s.ao = ao / std::numbers::pi;
    s.visible = visible;
    s.product = s.ao * irradiance;
    s.rel_error = (s.product - visible) / visible;
    return s;
}

}  // namespace

sweep_result run_ao_separation_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "occluder size (degrees: the wall's elevation, the canopy's half-angle)";
    const sweep_env env = load_sweep_env(options);
    const std::string& path = env.path;
    const envmap& map = env.map;
    const vec3 sd = env.sun_direction;
    const painted_sun& p = env.sun;
    envmap sunny = p.without_sun;
    for (size_t t = 0; t < sunny.texels.size(); ++t)
        sunny.texels[t] += float(sun_range * p.map_mean) * p.sun_only.texels[t];
    // the uniform sky at the same resolution, so that both share one quadrature's directions
    envmap sky = constant_envmap(vec3(1.0f), map.width, map.height);

    const vec3 up{0, 1, 0};
    struct lighting {
        std::string name;
        hemisphere_quadrature q;
        double irradiance;
    };
    const std::vector<lighting> lights = {
        {"uniform sky", hemisphere_quadrature(sky), average(convolved_irradiance(sky, up))},
        {"sun-dominated map", hemisphere_quadrature(sunny), average(convolved_irradiance(sunny, up))}};

    const std::vector<double> sizes = linear_grid(0, 85, options.quick ? 18 : 86);
    sweep_chart err{"error_vs_size",
                    "AO x E against the visible irradiance, occluder growing",
                    "occluder size (degrees)",
                    "(AO x E - visible irradiance) / visible irradiance",
                    false,
                    true,
                    {},
                    {},
                    ""};
    sweep_chart ao{"ao_vs_size",
                   "Ambient occlusion of the occluders (quadrature)",
                   "occluder size (degrees)",
                   "AO",
                   false,
                   false,
                   {},
                   {},
                   ""};
    nlohmann::json open = nlohmann::json::object();
    for (const char* shape : {"wall", "canopy"}) {
        sweep_series a{shape, {}, {}};
        for (const lighting& l : lights) {
            sweep_series s{fmt::format("{}, {}", shape, l.name), {}, {}}, abs_err;
            for (double size : sizes) {
                visibility v = shape == std::string("wall") ? wall(size, 0) : canopy(size);
                separation e = separate(l.q, l.irradiance, v);
                s.x.push_back(size);
                s.y.push_back(e.rel_error);
                abs_err.x.push_back(size);
                abs_err.y.push_back(std::abs(e.rel_error));
                if (&l == &lights[0]) {
                    a.x.push_back(size);
                    a.y.push_back(e.ao);
                }
            }
            r.crossings.push_back({shape, l.name, "|relative error|", rel_threshold,
                                   first_crossing(abs_err.x, abs_err.y, rel_threshold)});
            open[l.name] = s.y[0];
            err.series.push_back(s);
        }
        ao.series.push_back(a);
    }
    r.charts.push_back(err);
    r.charts.push_back(ao);

    // under the sun: the error against the sun's azimuth relative to a wall (AO cannot know it)
    sweep_chart az{
        "error_vs_sun_azimuth",
        fmt::format("AO x E against the visible irradiance, a wall of {:.0f} degrees, sun at {:.0f} "
                    "degrees elevation",
                    azimuth_wall_deg, sweep_sun_elevation_deg),
        "sun azimuth relative to the wall's direction (degrees; 0: the sun behind the wall)",
        "(AO x E - visible irradiance) / visible irradiance",
        false,
        true,
        {},
        {},
        ""};
    sweep_series s{"wall, sun-dominated map", {}, {}};
    for (double rel : linear_grid(-180, 180, options.quick ? 37 : 181)) {
        // turning the wall to sun_azimuth - rel puts the sun at `rel` from the wall's direction
        separation e =
            separate(lights[1].q, lights[1].irradiance, wall(azimuth_wall_deg, sweep_sun_azimuth_deg - rel));
        s.x.push_back(rel);
        s.y.push_back(e.rel_error);
    }
    az.series.push_back(s);
    r.charts.push_back(az);

    const sweep_series &wall_sky = err.series[0], &wall_sun = err.series[1], &cap_sky = err.series[2],
                       &cap_sun = err.series[3];
    double worst_sky = 0;
    for (const sweep_series* sky_series : {&wall_sky, &cap_sky})
        for (double e : sky_series->y) worst_sky = std::max(worst_sky, std::abs(e));
    series_peak az_hi = peak(s), az_lo = peak({"", s.x, [&] {
                                                   std::vector<double> neg;
                                                   for (double e : s.y) neg.push_back(-e);
                                                   return neg;
                                               }()});
    r.details = {{"env", path},
                 {"sun_direction", {sd.x, sd.y, sd.z}},
                 {"sun_radius_deg", sweep_sun_radius_deg},
                 {"sun_radiance_over_map_mean", sun_range},
                 {"irradiance_uniform_sky", lights[0].irradiance},
                 {"irradiance_sun_map", lights[1].irradiance},
                 {"relative_error_no_occluder", open},
                 {"worst_abs_relative_error_uniform_sky", worst_sky}};
    auto crossing = [&](size_t k) { return crossing_text(r.crossings[k].at, "degrees", 0); };
    r.summary = fmt::format(
        "Under a uniform sky AO x E equals the visible irradiance for every occluder (largest relative "
        "difference {:.1e}): the separation is exact there. Under {} with a sun 1e4 times its mean radiance "
        "(elevation {:.0f} degrees), the error with no occluder is {:.1e}; a wall errs by more than {:.0f}% "
        "{} of elevation and a canopy {} of half-angle; at 85 degrees the wall is off by {:+.0f}% and the "
        "canopy by {:+.0f}%. Against the sun's azimuth relative to a {:.0f}-degree wall, AO x E ranges from "
        "{:+.0f}% (the sun {:.0f} degrees from the wall's direction) to {:+.0f}% ({:.0f} degrees): the same "
        "AO, opposite errors.",
        worst_sky, env.file_name, sweep_sun_elevation_deg, wall_sun.y[0], 100 * rel_threshold, crossing(1),
        crossing(3), 100 * wall_sun.y.back(), 100 * cap_sun.y.back(), azimuth_wall_deg, -100 * az_lo.y,
        az_lo.x, 100 * az_hi.y, az_hi.x);
    return r;
}

}  // namespace iblab
