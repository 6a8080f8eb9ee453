#include "fit/ao_bounce_command.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "renderer/render.h"

namespace iblab {

namespace {

image required_layer(const std::string& file, const std::string& name) {
    std::optional<image> layer = read_layer(file, name);
    if (!layer)
        throw error(file, "has no '" + name +
                              "' layer (render it with iblab render --aov ao,irradiance,albedo,material_id)");
    return *layer;
}

// The render's own record beside it says which integrator made it: `direct` has no
// interreflection, so its AO' would be the visibility alone.
void check_integrator(const std::string& file) {
    std::ifstream in(file + ".json");
    if (!in) return;  // written by something else: trust the caller
    nlohmann::json info = nlohmann::json::parse(in, nullptr, false);
    if (info.is_discarded()) return;
    const nlohmann::json* integrator = nullptr;
    if (info.contains("options") && info["options"].contains("integrator"))
        integrator = &info["options"]["integrator"];
    if (integrator && integrator->is_string() && *integrator != "path")
        throw error(file, "was rendered with the " + integrator->get<std::string>() +
                              " integrator: the fit needs the path integrator's interreflection");
}

nlohmann::json coefficients_json(const gtao_coefficients& k) {
    return {{"a_rho", k.a_rho}, {"a_0", k.a_0},     {"b_rho", k.b_rho},
            {"b_0", k.b_0},     {"c_rho", k.c_rho}, {"c_0", k.c_0}};
}

nlohmann::json abc_json(const std::array<double, 3>& abc) {
    return {{"a", abc[0]}, {"b", abc[1]}, {"c", abc[2]}};
}

nlohmann::json fit_json(const ao_bounce_fit_result& f) {
    return {{"fitted", coefficients_json(f.fitted)},
            {"sigma", sigma_json(f)},
            {"at_albedo",
             {{"albedo", f.albedo},
              {"published", abc_json(f.abc_published)},
              {"fitted", abc_json(f.abc_fitted)}}},
            {"rms_published", f.rms_published},
            {"rms_fitted", f.rms_fitted},
            {"max_published", f.max_published},
            {"max_fitted", f.max_fitted},
            {"samples", f.samples},
            {"albedos", f.albedos},
            {"rank_deficient", f.rank_deficient},
            {"converged", f.converged},
            {"verdict", f.verdict},
            {"ceres_summary", f.summary}};
}

}  // namespace

nlohmann::json sigma_json(const ao_bounce_fit_result& f) {
    nlohmann::json j = nlohmann::json::object(), abc = nlohmann::json::object();
    const char* names[6] = {"a_rho", "a_0", "b_rho", "b_0", "c_rho", "c_0"};
    auto put = [](nlohmann::json& into, const std::string& name, double sigma, const char* why) {
        into[name] = std::isfinite(sigma) ? nlohmann::json(sigma) : nlohmann::json(nullptr);
        if (!std::isfinite(sigma)) into[name + "_note"] = why;
    };
    const char* why = f.rank_deficient ? "not determined: one albedo in the samples fixes only a, b, c at it"
                                       : "not determined: the fit's covariance is singular";
    for (size_t i = 0; i < 6; ++i) put(j, names[i], f.sigma[i], why);
    for (size_t i = 0; i < 3; ++i)
        put(abc, std::string(1, "abc"[i]), f.abc_sigma[i],
            "not determined: the fit's covariance is singular");
    j["at_albedo"] = abc;
    return j;
}

fit_ao_bounce_result run_fit_ao_bounce(const fit_ao_bounce_options& o) {
    auto start = stopwatch_clock::now();
    check_integrator(o.reference);
    scene s = load_scene(o.scene);
    image beauty = load_beauty(o.reference);
    image ao = required_layer(o.reference, "ao"), irradiance = required_layer(o.reference, "irradiance"),
          albedo = required_layer(o.reference, "albedo"), ids = required_layer(o.reference, "material_id");
    if (beauty.width != s.film.width || beauty.height != s.film.height)
        throw error(o.reference, fmt::format("is {} x {}, the scene's film {} x {}", beauty.width,
                                             beauty.height, s.film.width, s.film.height));
    fit_ao_bounce_result r;
    for (const material& m : s.materials)
        if (m.type == material_type::lambertian) r.lambertian_materials.push_back(m.name);
    pixel_mask lambertian = lambertian_pixels(s, ids);
    r.lambertian_pixels = size_t(std::count(lambertian.begin(), lambertian.end(), uint8_t(1)));
    if (r.lambertian_pixels == 0)
        throw error(o.reference, "no pixel shows one Lambertian material (the fit needs diffuse surfaces)");
    if (!s.lights.empty())
        warn(o.scene.path +
             ": the scene has punctual lights; the target divides by the environment's irradiance only");
    r.fit = fit_ao_bounce(ao_bounce_samples(beauty, ao, irradiance, albedo, lambertian));
    if (std::optional<image> visible = read_layer(o.reference, "visible_irradiance"))
        r.interreflection_only =
            fit_ao_bounce(ao_bounce_samples_interreflection(beauty, ao, *visible, albedo, lambertian));
    r.seconds = seconds_since(start);
    return r;
}

nlohmann::json to_json(const fit_ao_bounce_options& o, const fit_ao_bounce_result& r) {
    nlohmann::json j = {
        {"program", "iblab fit ao-bounce"},
        {"version", IBLAB_VERSION},
        {"scene", o.scene.path},
        {"reference", o.reference},
        {"model",
         "AO' = max(AO, ((AO a + b) AO + c) AO), a = a_rho rho + a_0 (and b, c): Jimenez et al. 2016"},
        {"target",
         "L_path / (albedo / pi * E) per channel, E the unoccluded irradiance; channels with E "
         "under 1e-3 of the mean or albedo under 0.01 left out"},
        {"published", coefficients_json(gtao_published)},
        {"lambertian_pixels", r.lambertian_pixels},
        {"lambertian_materials", r.lambertian_materials},
        {"seconds", r.seconds},
    };
    j.update(fit_json(r.fit));
    if (r.interreflection_only) {
        j["interreflection_only"] = fit_json(*r.interreflection_only);
        j["interreflection_only"]["target"] =
            "AO * L_path / (albedo / pi * E_visible): the separation of visibility from lighting taken out";
    } else {
        j["interreflection_only"] = nullptr;
        j["interreflection_only_note"] = "the reference has no visible_irradiance layer";
    }
    return j;
}

void fit_ao_bounce_command(const fit_ao_bounce_options& o) {
    if (std::filesystem::path(o.output).extension() != ".json")
        throw error(o.output, "the output must be a .json file");
    fit_ao_bounce_result r = run_fit_ao_bounce(o);
    nlohmann::json info = to_json(o, r);
    write_outputs({{o.output, [&](const std::string& p) { write_text(p, info.dump(2) + "\n"); }}});
    fmt::print("{}\n", r.fit.verdict);
    if (r.interreflection_only) fmt::print("interreflection only: {}\n", r.interreflection_only->verdict);
}

}  // namespace iblab
