// The Fresnel sweep: incident angle x IOR (1.0 to 2.5), outside-in and inside-out through total
// internal reflection; Schlick with p = 5, the lecture's p = 10 and the fitted eta and power,
// against the exact unpolarized Fresnel, in absolute and relative error.
#include <fmt/core.h>

#include <cmath>
#include <numbers>

#include "approx/fresnel_schlick.h"
#include "fit/fresnel_fit.h"
#include "renderer/fresnel.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double abs_threshold = 0.05, rel_threshold = 0.1;
constexpr double relative_floor = 1e-3;  // relative error is |S - F| / max(F, this): F = 0 at n = 1
constexpr double reference_ior = 1.5;

double degrees(double radians) {
    return radians * 180 / std::numbers::pi;
}

// The incident angles of one direction: the grid, plus the critical angle inside.
std::vector<double> angle_grid(int n, double critical_deg) {
    std::vector<double> a = linear_grid(0, 90, n);
    if (critical_deg > 0 && critical_deg < 90) {
        auto at = std::lower_bound(a.begin(), a.end(), critical_deg);
        if (at == a.end() || *at != critical_deg) a.insert(at, critical_deg);
    }
    return a;
}

// cos of an angle in degrees, exactly 0 at grazing (std::cos(pi / 2) is 6e-17, not 0)
double cos_deg(double deg) {
    return deg >= 90 ? 0.0 : std::cos(deg * std::numbers::pi / 180);
}

struct method {
    std::string label;
    double eta, power;
};

struct direction_curves {
    std::vector<double> angle, exact;
    std::vector<std::vector<double>> abs_error, rel_error;  // per method
    std::vector<method> methods;
};

direction_curves evaluate(double ior, bool inside, int angles) {
    direction_curves c;
    const double eta = inside ? ior : 1 / ior;
    c.methods = {{"Schlick p = 5", eta, 5}, {"Schlick p = 10", eta, 10}};
    if (ior > 1) {
        fresnel_fit_options fit;
        fit.ior = ior;
        fit.inside = inside;
        fresnel_fit_result f = fit_fresnel(fit);
        c.methods.push_back({"Schlick fitted", f.eta, f.power});
    }
    c.angle = angle_grid(angles, inside && ior > 1 ? degrees(std::asin(1 / ior)) : 0);
    c.abs_error.resize(c.methods.size());
    c.rel_error.resize(c.methods.size());
    for (double deg : c.angle) {
        double cos_i = cos_deg(deg), exact = fresnel_dielectric(cos_i, eta);
        c.exact.push_back(exact);
        for (size_t m = 0; m < c.methods.size(); ++m) {
            double e = std::abs(fresnel_schlick(cos_i, c.methods[m].eta, c.methods[m].power) - exact);
            c.abs_error[m].push_back(e);
            c.rel_error[m].push_back(e / std::max(exact, relative_floor));
        }
    }
    return c;
}

std::string direction_name(bool inside) {
    return inside ? "inside-out" : "outside-in";
}

}  // namespace

sweep_result run_fresnel_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "incident angle (degrees) x IOR n (the other side n = 1)";
    const std::vector<double> iors = linear_grid(1.0, 2.5, options.quick ? 7 : 31);
    const int angles = options.quick ? 181 : 901;
    size_t ref = 0;  // the IOR nearest 1.5
    for (size_t i = 0; i < iors.size(); ++i)
        if (std::abs(iors[i] - reference_ior) < std::abs(iors[ref] - reference_ior)) ref = i;

    r.details = {{"iors", iors},
                 {"angles_per_direction", angles},
                 {"abs_threshold", abs_threshold},
                 {"rel_threshold", rel_threshold},
                 {"relative_floor", relative_floor},
                 {"fits", nlohmann::json::array()}};
    std::string summary;
    for (bool inside : {false, true}) {
        const std::string dir = direction_name(inside);
        const std::string stem = inside ? "inside" : "outside";
        std::vector<sweep_series> max_abs(3), cross(3);
        for (size_t i = 0; i < iors.size(); ++i) {
            direction_curves c = evaluate(iors[i], inside, angles);
            const std::string condition = fmt::format("{}, n = {:.2f}", dir, iors[i]);
            for (size_t m = 0; m < c.methods.size(); ++m) {
                std::optional<double> at_abs = first_crossing(c.angle, c.abs_error[m], abs_threshold);
                std::optional<double> at_rel = first_crossing(c.angle, c.rel_error[m], rel_threshold);
                r.crossings.push_back({c.methods[m].label, condition, "absolute", abs_threshold, at_abs});
                r.crossings.push_back({c.methods[m].label, condition, "relative", rel_threshold, at_rel});
                max_abs[m].label = c.methods[m].label;
                max_abs[m].x.push_back(iors[i]);
                max_abs[m].y.push_back(peak({"", c.angle, c.abs_error[m]}).y);
                cross[m].label = c.methods[m].label;
                if (at_abs) {
                    cross[m].x.push_back(iors[i]);
                    cross[m].y.push_back(*at_abs);
                }
            }
            if (c.methods.size() == 3)
                r.details["fits"].push_back({{"ior", iors[i]},
                                             {"direction", dir},
                                             {"eta", c.methods[2].eta},
                                             {"power", c.methods[2].power}});
            if (i == 0) {  // n = 1 exactly: no interface
                r.details[stem + "_n1_max_exact"] = peak({"", c.angle, c.exact}).y;
                r.details[stem + "_n1_max_abs_p5"] = max_abs[0].y.back();
                r.details[stem + "_n1_max_abs_p10"] = max_abs[1].y.back();
            }
            if (i != ref) continue;
            // the reference IOR's curves
            std::vector<double> markers;
            if (inside) markers.push_back(degrees(std::asin(1 / iors[i])));
            for (auto [metric, curves] : {std::pair{"abs", &c.abs_error}, std::pair{"rel", &c.rel_error}}) {
                sweep_chart chart{
                    fmt::format("{}_{}_error_n{:.1f}", stem, metric, iors[i]),
                    fmt::format("Schlick's {} error, {}, n = {:.2f}",
                                metric == std::string("abs") ? "absolute" : "relative", dir, iors[i]),
                    inside ? "incident angle inside the glass (degrees)" : "incident angle (degrees)",
                    metric == std::string("abs") ? "|Schlick - exact|"
                                                 : "|Schlick - exact| / max(exact, 0.001)",
                    false,
                    metric != std::string("abs"),
                    {},
                    markers,
                    "critical angle"};
                for (size_t m = 0; m < c.methods.size(); ++m)
                    chart.series.push_back({c.methods[m].label, c.angle, (*curves)[m]});
                r.charts.push_back(chart);
            }
            sweep_chart f{fmt::format("{}_F_n{:.1f}", stem, iors[i]),
                          fmt::format("Fresnel reflectance, {}, n = {:.2f}", dir, iors[i]),
                          inside ? "incident angle inside the glass (degrees)" : "incident angle (degrees)",
                          "F",
                          false,
                          false,
                          {{"exact", c.angle, c.exact}},
                          markers,
                          "critical angle"};
            for (size_t m = 0; m < c.methods.size(); ++m) {
                std::vector<double> s;
                for (double deg : c.angle)
                    s.push_back(fresnel_schlick(cos_deg(deg), c.methods[m].eta, c.methods[m].power));
                f.series.push_back({c.methods[m].label, c.angle, s});
            }
            r.charts.push_back(f);

            // the summary's sentence for this direction
            auto at = [&](size_t m) {
                return crossing_text(first_crossing(c.angle, c.abs_error[m], abs_threshold), "degrees");
            };
            summary += fmt::format(
                "{} at n = {:.1f}{}: Schlick with p = 10 exceeds {} absolute error {}; p = 5 {}; the fit "
                "(eta = {:.4f}, p = {:.3f}) {}. Largest absolute errors: p = 5 {:.4f} at {:.1f} degrees, "
                "p = 10 {:.4f} at {:.1f} degrees, fitted {:.4f}. ",
                inside ? "Inside-out" : "Outside-in", iors[i],
                inside ? fmt::format(" (critical angle {:.2f} degrees)", markers[0]) : "", abs_threshold,
                at(1), at(0) == "never" ? "never does" : "does " + at(0), c.methods[2].eta,
                c.methods[2].power, at(2) == "never" ? "never does" : "does " + at(2), max_abs[0].y.back(),
                peak({"", c.angle, c.abs_error[0]}).x, max_abs[1].y.back(),
                peak({"", c.angle, c.abs_error[1]}).x, max_abs[2].y.back());
        }
        r.charts.push_back({stem + "_max_abs_error_vs_ior",
                            fmt::format("Largest absolute error over the angles, {}", dir),
                            "IOR n",
                            "max |Schlick - exact|",
                            false,
                            false,
                            max_abs,
                            {},
                            ""});
        r.charts.push_back(
            {stem + "_crossing_vs_ior",
             fmt::format("Angle where the absolute error first exceeds {}, {}", abs_threshold, dir),
             "IOR n",
             "incident angle (degrees)",
             false,
             false,
             cross,
             {},
             ""});
        // over every IOR: where each method is worst
        for (size_t m = 0; m < 3; ++m) {
            series_peak p = peak(max_abs[m]);
            r.details[fmt::format("{}_worst_{}", stem,
                                  m == 0   ? "p5"
                                  : m == 1 ? "p10"
                                           : "fitted")] = {{"ior", p.x}, {"max_abs_error", p.y}};
        }
    }
    summary += fmt::format(
        "At n = 1 exactly (no interface) the exact F is {:g} at every angle, but Schlick's f = 0 leaves "
        "(1 - cos)^p, so its absolute error reaches {:.3f} (p = 5) and {:.3f} (p = 10) at grazing incidence.",
        r.details["outside_n1_max_exact"].get<double>(), r.details["outside_n1_max_abs_p5"].get<double>(),
        r.details["outside_n1_max_abs_p10"].get<double>());
    r.summary = summary;
    return r;
}

}  // namespace iblab
