// The refraction sweep: a glass slab and a glass sphere, IOR 1.0 to 2.5. The lecture's env-map
// refraction bends the view ray once (GLSL's refract at the front face) and looks the map up in
// that direction; the ray really leaves through a second interface. With the environment at
// infinity only the exit direction matters: the error is the angle between the two. The slab's
// exit ray is also shifted sideways, by an amount proportional to the thickness.
#include <fmt/core.h>

#include <cmath>
#include <numbers>

#include "approx/approx_render.h"
#include "renderer/fresnel.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double angle_threshold_deg = 5;

double degrees(double radians) {
    return radians * 180 / std::numbers::pi;
}

double angle_between_deg(vec3 a, vec3 b) {
    // atan2 of |a x b| and a.b: accurate also for tiny angles
    return degrees(std::atan2(double(length(cross(a, b))), double(dot(a, b))));
}

// The travel direction at `deg` from the slab's normal +Y, going down into it.
vec3 incident(double deg) {
    double t = deg * std::numbers::pi / 180;
    return normalize(vec3(float(std::sin(t)), float(-std::cos(t)), 0.0f));
}

}  // namespace

slab_exit trace_slab(vec3 d, double ior, double thickness) {
    const vec3 up{0, 1, 0};
    slab_exit e;
    // renderer/fresnel.h's refract takes wo pointing away from the surface, on n's side
    std::optional<vec3> inside = refract(-d, up, float(1 / ior));
    IBLAB_CHECK(inside.has_value());  // entering the denser medium never reflects totally
    std::optional<vec3> out = refract(-*inside, up, float(ior));
    IBLAB_CHECK(out.has_value());  // parallel faces: the exit angle is the entry angle
    e.inside = *inside;
    e.direction = *out;
    // the straight line would have gone on along d: the sideways shift of the exit ray
    vec3 exit_point = e.inside * float(thickness / -double(e.inside.y)),
         straight = d * float(thickness / -double(d.y));
    vec3 gap = exit_point - straight;
    e.offset = length(gap - dot(gap, d) * d);
    return e;
}

vec3 trace_sphere(double impact, double ior) {
    // a ray along -Z at height `impact` (radius 1) through a sphere at the origin
    const vec3 d{0, 0, -1};
    vec3 p{0, float(impact), float(std::sqrt(std::max(0.0, 1 - impact * impact)))};
    std::optional<vec3> t1 = refract(-d, p, float(1 / ior));
    IBLAB_CHECK(t1.has_value());
    // the second hit: p + s t1 on the unit sphere, s = -2 p.t1
    vec3 q = p + (-2 * dot(p, *t1)) * *t1;
    std::optional<vec3> t2 = refract(-*t1, -q, float(ior));
    IBLAB_CHECK(t2.has_value());  // a sphere's exit angle is its entry angle: no total reflection
    return *t2;
}

sweep_result run_refraction_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "incident angle (slab, degrees) or impact parameter (sphere, radii) x IOR n";
    const std::vector<double> iors = linear_grid(1.0, 2.5, options.quick ? 7 : 31);
    const std::vector<double> angles = linear_grid(0, 89, options.quick ? 90 : 357);
    const std::vector<double> impacts = linear_grid(0, 0.99, options.quick ? 100 : 397);
    sweep_chart slab{"slab_error",
                     "Single-interface refraction against a glass slab's exit direction",
                     "incident angle (degrees)",
                     "angle between the lookup and exit directions (degrees)",
                     false,
                     false,
                     {},
                     {},
                     ""};
    sweep_chart sphere{"sphere_error",
                       "Single-interface refraction against a glass sphere's exit direction",
                       "impact parameter (radii)",
                       "angle between the lookup and exit directions (degrees)",
                       false,
                       false,
                       {},
                       {},
                       ""};
    sweep_chart shift{"slab_offset",
                      "Sideways shift of a slab's exit ray (what a lookup by direction ignores)",
                      "incident angle (degrees)",
                      "shift / thickness",
                      false,
                      false,
                      {},
                      {},
                      ""};
    sweep_chart worst{"max_error_vs_ior",
                      "Largest single-interface error over the angles",
                      "IOR n",
                      "angle (degrees)",
                      false,
                      false,
                      {{"slab", {}, {}}, {"sphere", {}, {}}},
                      {},
                      ""};
    double slab_exit_error = 0;  // the two refractions against the incident direction
    for (double n : iors) {
        const std::string label = fmt::format("n = {:.2f}", n);
        sweep_series s{label, angles, {}}, o{label, angles, {}}, sp{label, impacts, {}};
        for (double deg : angles) {
            vec3 d = incident(deg);
            slab_exit e = trace_slab(d, n, 1.0);
            slab_exit_error = std::max(slab_exit_error, angle_between_deg(e.direction, d));
            s.y.push_back(angle_between_deg(glsl_refract(d, {0, 1, 0}, float(1 / n)), e.direction));
            o.y.push_back(e.offset);
        }
        for (double b : impacts)
            sp.y.push_back(angle_between_deg(
                glsl_refract({0, 0, -1}, normalize(vec3(0, float(b), float(std::sqrt(1 - b * b)))),
                             float(1 / n)),
                trace_sphere(b, n)));
        r.crossings.push_back({"single interface", "slab, " + label, "angle (degrees)", angle_threshold_deg,
                               first_crossing(s.x, s.y, angle_threshold_deg)});
        r.crossings.push_back({"single interface", "sphere, " + label, "angle (degrees)", angle_threshold_deg,
                               first_crossing(sp.x, sp.y, angle_threshold_deg)});
        worst.series[0].x.push_back(n);
        worst.series[0].y.push_back(peak(s).y);
        worst.series[1].x.push_back(n);
        worst.series[1].y.push_back(peak(sp).y);
        slab.series.push_back(s);
        sphere.series.push_back(sp);
        shift.series.push_back(o);
    }
    r.charts = {slab, sphere, shift, worst};
    r.details = {{"iors", iors}, {"slab_exit_vs_incident_max_deg", slab_exit_error}};

    size_t ref = 0;
    for (size_t i = 0; i < iors.size(); ++i)
        if (std::abs(iors[i] - 1.5) < std::abs(iors[ref] - 1.5)) ref = i;
    const sweep_series &s15 = slab.series[ref], &sp15 = sphere.series[ref];
    auto at = [&](const sweep_series& s, const char* unit, int decimals) {
        return crossing_text(first_crossing(s.x, s.y, angle_threshold_deg), unit, decimals);
    };
    r.summary = fmt::format(
        "A slab's exit ray leaves parallel to the incident one (largest difference over the sweep {:.1e} "
        "degrees), shifted sideways by up to {:.2f} thicknesses at n = 1.5, so for a thin slab the true "
        "lookup direction is the view direction itself, while single-interface refraction bends it: at n = "
        "1.5 its error exceeds {:.0f} degrees {} of incidence and reaches {:.1f} degrees; at n = 2.5 it "
        "reaches {:.1f}. Through a sphere the ray bends twice as much as the single interface says: at n = "
        "1.5 the error exceeds {:.0f} degrees {} and reaches {:.1f} degrees at an impact parameter of "
        "{:.2f}; at n = 2.5 {:.1f} degrees. Only n = 1 (largest error {:.1e} degrees) and normal incidence "
        "are exact.",
        slab_exit_error, peak(shift.series[ref]).y, angle_threshold_deg, at(s15, "degrees", 1), peak(s15).y,
        worst.series[0].y.back(), angle_threshold_deg, at(sp15, "radii", 2), peak(sp15).y, peak(sp15).x,
        worst.series[1].y.back(), std::max(worst.series[0].y[0], worst.series[1].y[0]));
    return r;
}

}  // namespace iblab
