#include "fit/fit_command.h"

#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "fit/fresnel_plot.h"
#include "fit/glass_angles.h"

namespace iblab {

angle_measure parse_weight(const std::string& weight, std::string& card) {
    if (weight == "cos") return angle_measure::uniform_cos;
    if (weight == "angle") return angle_measure::uniform_angle;
    if (weight.starts_with("scene:") && weight.size() > 6) {
        card = weight.substr(6);
        return angle_measure::histogram;
    }
    throw error("--weight", "expected cos, angle or scene:CARD, not '" + weight + "'");
}

fit_fresnel_result run_fit_fresnel(const fit_fresnel_command_options& options) {
    namespace fs = std::filesystem;
    auto start = stopwatch_clock::now();
    if (fs::path(options.output).extension() != ".json")
        throw error(options.output, "the output must be a .json file");
    fit_fresnel_result out;
    out.options = options;
    fresnel_fit_options& o = out.fit;
    o = options.fit;
    std::string& card = out.card;
    o.measure = parse_weight(options.weight, card);

    nlohmann::json& measure = out.measure;
    measure = {{"name", to_string(o.measure)}};
    if (o.measure == angle_measure::histogram) {
        if (options.bins < 1 || options.bins > o.samples)
            throw error("--bins",
                        fmt::format("must be between 1 and --samples ({}), not {}", o.samples, options.bins));
        // the cosines at the scene's glass pixels
        auto measure_start = stopwatch_clock::now();
        scene_request request;
        request.path = card;
        scene s = load_scene(request);
        bvh accel(s);
        if (o.inside)  // the refracted camera rays follow the scene's own glass
            for (const material& m : s.materials)
                if (m.type == material_type::dielectric && std::abs(double(m.ior) - o.ior) > 1e-6)
                    warn(
                        fmt::format("{}: material '{}' has IOR {:g}, not --ior {:g}: the inside measure "
                                    "follows the scene's refraction",
                                    card, m.name, m.ior, o.ior));
        glass_angles angles = scene_glass_angles(s, accel, o.inside);
        if (angles.cosines.empty())
            throw error(card, o.inside ? "its camera sees no glass from inside (no dielectric pixels)"
                                       : "its camera sees no glass (no dielectric pixels)");
        o.cos_histogram = cos_histogram(angles.cosines, options.bins);
        measure.update({{"scene", card},
                        {"film", {{"width", s.film.width}, {"height", s.film.height}}},
                        {"glass_pixels", angles.glass_pixels},
                        {"cosines", angles.cosines.size()},
                        {"lost_inside", angles.lost_inside},
                        {"bins", options.bins},
                        {"cos_histogram", o.cos_histogram},
                        {"seconds", seconds_since(measure_start)}});
    }
    measure["description"] = o.measure == angle_measure::uniform_cos     ? "uniform in cos(theta) on [0, 1]"
                             : o.measure == angle_measure::uniform_angle ? "uniform in theta on [0, pi/2]"
                             : o.inside
                                 ? "histogram of the incident cosine inside the glass, where the "
                                   "camera ray refracted at the first hit meets the glass again"
                                 : "histogram of the camera ray's incident cosine at its first hit on glass";
    measure["quadrature"] =
        o.inside ? "split at the critical angle, each side mapped by x = x_c -+ L u^2 (u at midpoints)"
                 : "midpoint rule";

    auto fit_start = stopwatch_clock::now();
    out.result = fit_fresnel(o);
    out.seconds_fit = seconds_since(fit_start);
    out.seconds = seconds_since(start);
    return out;
}

nlohmann::json to_json(const fit_fresnel_result& f) {
    namespace fs = std::filesystem;
    const fresnel_fit_options& o = f.fit;
    const fresnel_fit_result& r = f.result;
    const double ior_eta = o.inside ? o.ior : 1 / o.ior;
    const std::string plot = fs::path(f.options.output).replace_extension(".png").string();
    using nlohmann::json;
    auto sigma = [&](double v) { return r.covariance_ok ? json(v) : json(nullptr); };
    return {
        {"program", "iblab fit fresnel"},
        {"version", IBLAB_VERSION},
        {"eta", r.eta},
        {"power", r.power},
        {"ior", o.ior},
        {"inside", o.inside},
        {"measure", f.measure},
        {"samples", r.samples.size()},
        {"start", {{"eta", r.eta_start}, {"power", r.power_start}}},
        {"bounds", {{"eta", {r.eta_lower, r.eta_upper}}, {"power", {o.power_min, o.power_max}}}},
        {"before", {{"eta", ior_eta}, {"power", 5.0}, {"rms", r.rms_before}, {"max", r.max_before}}},
        {"after", {{"eta", r.eta}, {"power", r.power}, {"rms", r.rms_after}, {"max", r.max_after}}},
        {"formal_sigma",
         {{"eta", sigma(r.sigma_eta)},
          {"power", sigma(r.sigma_power)},
          {"correlation", sigma(r.correlation)},
          {"computed", r.covariance_ok},
          {"label",
           r.covariance_ok
               ? "formal: (J^T J)^-1 at the fit scaled by the residual variance 2 cost / (N - 2); the "
                 "residuals are model error, not noise, so this shrinks as 1 / sqrt(samples) and is "
                 "no uncertainty of the fitted values" +
                     std::string(o.inside ? "; inside, d/d eta is unbounded at Schlick's critical "
                                            "angle, so sigma eta depends on how near the quadrature's "
                                            "points come to it"
                                          : "")
               : "sigma unavailable: the Jacobian is rank-deficient at the fit (some parameter "
                 "moves no residual, e.g. every sample under total internal reflection), so the "
                 "covariance does not exist"}}},
        {"converged", r.converged},
        {"ceres_summary", r.summary},
        {"plot", fs::path(plot).filename().string()},
        {"seconds_fit", f.seconds_fit},
        {"seconds", f.seconds},
    };
}

std::string fit_fresnel_summary(const fresnel_fit_result& r) {
    std::string sigma = r.covariance_ok
                            ? fmt::format("formal sigma {:.2g}, {:.2g}", r.sigma_eta, r.sigma_power)
                            : std::string("sigma unavailable: rank-deficient covariance");
    return fmt::format("eta {:.6f}, power {:.4f} ({}); RMS {:.3g} -> {:.3g}, max {:.3g} -> {:.3g}", r.eta,
                       r.power, sigma, r.rms_before, r.rms_after, r.max_before, r.max_after);
}

void fit_fresnel_command(const fit_fresnel_command_options& options) {
    namespace fs = std::filesystem;
    auto start = stopwatch_clock::now();
    fit_fresnel_result f = run_fit_fresnel(options);
    const fresnel_fit_options& o = f.fit;
    const fresnel_fit_result& r = f.result;
    const std::string plot = fs::path(options.output).replace_extension(".png").string();
    nlohmann::json info = to_json(f);
    std::string title = fmt::format(
        "Schlick fitted to Fresnel, n = {:g}, {}, measure: {}", o.ior, o.inside ? "inside" : "outside-in",
        o.measure == angle_measure::histogram ? "scene " + f.card : options.weight);
    write_outputs(
        {{plot, [&](const std::string& p) { write_fresnel_plot(p, o.ior, o.inside, r.eta, r.power, title); }},
         {options.output, [&](const std::string& p) {
              info["seconds"] = seconds_since(start);
              write_text(p, info.dump(2) + "\n");
          }}});
    fmt::print("{}\n", fit_fresnel_summary(r));
}

}  // namespace iblab
