// results.json of STUDY_SCHEMA.md: every number finite; where one cannot be given, null and a
// sibling "<name>_note" saying why.
#include <fmt/core.h>

#include <cmath>

#include "core/version.h"
#include "fit/ao_bounce_command.h"
#include "renderer/build_identity.h"
#include "study/study.h"

namespace iblab {

namespace {

using nlohmann::json;

std::string image_path(const scene_study& s, const std::string& file) {
    return "images/" + s.name + "/" + file;
}

json finite(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

json errors_json(const error_summary& e, bool overall) {
    json j = {{"relmse", e.relmse ? json(*e.relmse) : json(nullptr)},
              {"flip_mean", finite(e.flip_mean)},
              {"flip_p95", finite(e.flip_p95)},
              {"ssim", finite(e.ssim)},
              {"relmse_corrected", finite(e.relmse_corrected)},
              {"relmse_upper", finite(e.relmse_upper)},
              {"relmse_standard_error", finite(e.relmse_standard_error)}};
    if (!e.relmse) j["relmse_note"] = e.relmse_note;
    if (overall) {
        j["relmse_floor"] = finite(e.relmse_floor);
        j["relmse_significant"] = e.relmse_significant;
    }
    return j;
}

json cost_json(const gpu_cost& c) {
    return {{"env_lookups", c.env_lookups},
            {"sh_terms", c.sh_terms},
            {"interpolated_attributes", c.interpolated_attributes},
            {"ao_rays", c.ao_rays},
            {"traced_rays", c.traced_rays},
            {"alu", c.alu},
            {"total", c.total}};
}

json settings_json(const variant_spec& v) {
    const approx_options& o = v.settings.approx;
    json j = {{"irradiance", o.irradiance == irradiance_source::sh9   ? "sh9"
                             : o.irradiance == irradiance_source::map ? "map"
                                                                      : "exact"},
              {"window", to_string(o.window)},
              {"ao", o.ao == ao_source::vertex  ? "vertex"
                     : o.ao == ao_source::pixel ? "pixel"
                                                : "none"},
              {"ao_rays", o.ao == ao_source::none ? 0 : o.ao_rays},
              {"ao_multibounce", o.ao_multibounce},
              {"fresnel", o.fresnel == fresnel_model::exact ? "exact"
                          : v.settings.fitted_fresnel       ? "schlick-fit"
                                                            : "schlick"},
              {"fresnel_power", o.fresnel_power},
              {"eval", o.eval == evaluation::vertex ? "vertex" : "pixel"},
              {"etas", v.settings.one_eta ? "one" : "three"},
              {"spp", o.spp},
              {"lookup", to_string(o.lookup.filter)},
              {"secondary", to_string(o.secondary)},
              {"probes", to_string(o.probes.projection)},
              {"diffuse_probes", o.probes.diffuse},
              {"traced_lights", o.traced_lights}};
    if (o.probes.projection != probe_projection::none || o.probes.diffuse)
        j["probe"] = {{"face_size", o.probes.face_size}, {"spp", o.probes.spp}};
    if (o.lookup.filter == lookup_filter::anisotropic) j["max_anisotropy"] = o.lookup.max_anisotropy;
    if (o.lookup.filter != lookup_filter::bilinear) j["lod_bias"] = o.lookup.lod_bias;
    if (o.irradiance == irradiance_source::map) j["map_size"] = {v.settings.map_width, v.settings.map_height};
    j["glossy_size"] = {v.settings.glossy_width, v.settings.glossy_height};
    return j;
}

json recommended_json(const recommended& r) {
    json j = {{"variant", r.variant.empty() ? json(nullptr) : json(r.variant)},
              {"within_budget", r.within_budget},
              {"sentence", r.sentence}};
    if (r.variant.empty())
        j["variant_note"] =
            "nothing recommended: " + (r.sentence.empty() ? "no variant was measured on it" : r.sentence);
    if (r.path_tracer)
        j["path_tracer"] = {{"spp", r.path_tracer->spp},
                            {"seconds", r.path_tracer->seconds},
                            {"error", r.path_tracer->error},
                            {"within_budget", r.path_tracer->within_budget}};
    return j;
}

json scene_json(const scene_study& s) {
    const study_reference& ref = s.reference;
    json materials = json::array();
    for (const material_coverage& m : s.materials)
        materials.push_back(
            {{"index", m.index}, {"name", m.name}, {"type", to_string(m.type)}, {"pixels", m.pixels}});
    json reference = {
        {"integrator", "path"},
        {"halves", 2},
        {"spp_per_half", ref.spp_per_half},
        {"seconds", ref.seconds},
        {"noise", ref.noise},
        {"noise_target", ref.noise_target > 0 ? json(ref.noise_target) : json(nullptr)},
        {"time_budget", ref.time_budget > 0 ? json(ref.time_budget) : json(nullptr)},
        {"cached", ref.cached},
        {"cache_key", ref.cache_key},
        {"source", ref.farm_plan.empty()
                       ? json{{"kind", "study"}}
                       : json{{"kind", "farm"}, {"plan", ref.farm_plan}, {"halves", ref.farm_halves}}},
        {"flip_between_halves", s.flip_between_halves},
        {"direct", {{"spp", 2 * ref.direct_spp}, {"halves", 2}, {"seconds", ref.direct_seconds}}},
        {"images",
         {{"reference", image_path(s, "reference.png")},
          {"reference_exr", image_path(s, "reference.exr")},
          {"direct", image_path(s, "direct.png")},
          {"direct_exr", image_path(s, "direct.exr")}}}};
    json convergence = json::array();
    for (const convergence_point& c : s.convergence) {
        json j = errors_json(c.error, false);
        j["spp"] = c.spp;
        j["seconds"] = c.seconds;
        json per_material = json::object();
        for (const auto& [name, e] : c.per_material) per_material[name] = errors_json(e, false);
        j["per_material"] = per_material;
        convergence.push_back(j);
    }
    json variants = json::array();
    for (const variant_result& v : s.variants) {
        json per_material = json::object(), material_cost = json::object();
        for (const auto& [name, e] : v.per_material) per_material[name] = errors_json(e, false);
        for (const auto& [name, c] : v.material_cost) material_cost[name] = cost_json(c);
        variants.push_back(
            {{"id", v.spec.id},
             {"label", v.spec.label},
             {"group", v.spec.group},
             {"settings", settings_json(v.spec)},
             {"precompute_seconds", v.precompute_seconds},
             {"frame_seconds", v.frame_seconds},
             {"frame_seconds_repeats", v.frame_seconds_repeats},
             {"gpu_cost", cost_json(v.cost)},
             {"gpu_cost_per_material", material_cost},
             {"precompute_bytes", v.precompute_bytes},
             {"error", {{"overall", errors_json(v.overall, true)}, {"per_material", per_material}}},
             {"images",
              {{"image", image_path(s, v.spec.id + ".png")},
               {"exr", image_path(s, v.spec.id + ".exr")},
               {"error_map", image_path(s, v.spec.id + "_flip.png")}}},
             {"pareto", v.pareto}});
    }
    json decomposition = json::array();
    for (const decomposition_row& d : s.decomposition) {
        json parts = json::array();
        for (const decomposition_part& p : d.parts)
            parts.push_back({{"name", p.name},
                             {"value", p.value},
                             {"standard_error", p.standard_error},
                             {"signed_mean", p.signed_mean},
                             {"description", p.description}});
        json row = {{"material", d.material},
                    {"type", d.type},
                    {"metric", "relmse"},
                    {"variant", d.variant},
                    {"total", d.total},
                    {"parts", parts},
                    {"unexplained", d.unexplained},
                    {"signed_total", d.signed_total}};
        if (!d.cancellation.empty()) row["cancellation"] = d.cancellation;
        decomposition.push_back(row);
    }
    json per_material = json::object();
    for (const auto& [name, r] : s.advice.per_material) per_material[name] = recommended_json(r);
    json recommendation = {{"overall", recommended_json(s.advice.overall)},
                           {"per_material", per_material},
                           {"not_needed", s.advice.not_needed},
                           {"closest", s.advice.closest ? json(*s.advice.closest) : json(nullptr)}};
    if (s.advice.below_noise) recommendation["below_noise"] = *s.advice.below_noise;
    json fits = json::object();
    if (s.fresnel_fit)
        fits["fresnel"] = {{"ior", s.fresnel_fit->ior},
                           {"eta", s.fresnel_fit->eta},
                           {"power", s.fresnel_fit->power},
                           {"rms_before", s.fresnel_fit->rms_before},
                           {"rms_after", s.fresnel_fit->rms_after},
                           {"glass_pixels", s.fresnel_fit->glass_pixels},
                           {"measure", "histogram of the camera rays' incident cosine at the glass"}};
    if (s.ao_bounce_fit) {
        const ao_bounce_fit_result& f = *s.ao_bounce_fit;
        auto coefficients = [](const gtao_coefficients& k) {
            return json{{"a_rho", k.a_rho}, {"a_0", k.a_0},     {"b_rho", k.b_rho},
                        {"b_0", k.b_0},     {"c_rho", k.c_rho}, {"c_0", k.c_0}};
        };
        fits["ao_bounce"] = {{"published", coefficients(gtao_published)},
                             {"fitted", coefficients(f.fitted)},
                             {"sigma", sigma_json(f)},
                             {"rms_published", f.rms_published},
                             {"rms_fitted", f.rms_fitted},
                             {"samples", f.samples},
                             {"rank_deficient", f.rank_deficient},
                             {"albedo", f.albedo},
                             {"abc_published", f.abc_published},
                             {"abc_fitted", f.abc_fitted},
                             {"verdict", f.verdict}};
    }
    return {{"name", s.name},
            {"card", s.card},
            {"film", {{"width", s.width}, {"height", s.height}}},
            {"materials", materials},
            {"reference", reference},
            {"convergence", convergence},
            {"variants", variants},
            {"recommended_combination", s.recommended_combination},
            {"skipped", s.skipped},
            {"decomposition", decomposition},
            {"recommendation", recommendation},
            {"fits", fits}};
}

json sweep_json(const std::vector<study_sweep>& sweeps, size_t i) {
    const study_sweep& sw = sweeps[i];
    const sweep_result& r = sw.result;
    const std::string folder = study_sweep_folder(sweeps, i);
    json scenes = json::array(), crossings = json::array(), images = json::object(), charts = json::array();
    for (const study_sweep::reason& why : sw.scenes)
        scenes.push_back({{"scene", why.scene}, {"why", why.why}});
    for (const sweep_crossing& c : r.crossings) crossings.push_back(to_json(c));
    for (const sweep_chart& c : r.charts) {
        images[c.name] = folder + "/" + c.name + ".png";
        charts.push_back({{"name", c.name}, {"title", c.title}, {"svg", folder + "/" + c.name + ".svg"}});
    }
    return {{"sweep", to_string(r.kind)},
            {"environment", sw.environment},
            {"quick", r.quick},
            {"swept", r.swept},
            {"for", scenes},
            {"summary", r.summary},
            {"crossings", crossings},
            {"non_finite", r.non_finite},
            {"seconds", r.seconds},
            {"charts", charts},
            {"images", images}};
}

}  // namespace

json to_json(const study_result& r) {
    json scenes = json::array();
    for (const scene_study& s : r.scenes) scenes.push_back(scene_json(s));
    json sweeps = json::array();
    for (size_t i = 0; i < r.sweeps.size(); ++i) sweeps.push_back(sweep_json(r.sweeps, i));
    return {{"schema_version", 1},
            {"iblab_version", IBLAB_VERSION},
            {"renderer_build", renderer_build_identity()},
            {"cpu", r.cpu},
            {"budget", {{"metric", to_string(r.budget.metric)}, {"value", r.budget.value}}},
            {"gpu_cost_model",
             "work per shaded sample: total = env_lookups + sh_terms / 4 + interpolated_attributes / 8 + alu "
             "/ 16 "
             "+ 20 (ao_rays + traced_rays), in bilinear fetches (a filtered lookup is two per probe), "
             "averaged over "
             "the film by the material coverage"},
            {"scenes", scenes},
            {"sweeps", sweeps}};
}

}  // namespace iblab
