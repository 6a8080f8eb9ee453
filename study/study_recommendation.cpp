#include "study/study_recommendation.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace iblab {

namespace {

const char* metric_label(budget_metric m) {
    switch (m) {
        case budget_metric::flip: return "HDR-FLIP";
        case budget_metric::relmse: return "relMSE";
        case budget_metric::ssim: return "SSIM";
    }
    return "?";
}

// a's error is at most b's (SSIM: at least)
bool no_worse(double a, double b, budget_metric m) {
    return m == budget_metric::ssim ? a >= b : a <= b;
}

bool cheaper(const gpu_cost& a, double a_seconds, const gpu_cost& b, double b_seconds) {
    return a.total != b.total ? a.total < b.total : a_seconds < b_seconds;
}

// "9-term SH (none), ...: HDR-FLIP 0.041 at 0.6 ms per frame"
std::string describe(const variant_result& v, const error_summary& e, const study_budget& budget,
                     const std::string& where) {
    return fmt::format("{}: {} {:.3g}{} at {:.3g} ms per frame", v.spec.label, metric_label(budget.metric),
                       budget_value(e, budget.metric), where, 1000 * v.frame_seconds);
}

// The path tracer's cheapest rung within budget on one error, else its top rung; empty without
// a ladder. `error` is null for a rung that did not measure it.
template <class rung_error_of>
std::optional<path_tracer_rung> path_tracer_answer(const std::vector<convergence_point>& ladder,
                                                   const study_budget& budget, rung_error_of error) {
    std::optional<path_tracer_rung> top;
    for (const convergence_point& c : ladder) {  // in order of spp
        const error_summary* e = error(c);
        if (!e) continue;
        path_tracer_rung rung{c.spp, c.seconds, budget_value(*e, budget.metric), within_budget(*e, budget)};
        if (rung.within_budget) return rung;
        top = rung;
    }
    return top;
}

// "HDR-FLIP <= 0.05"
std::string budget_text(const study_budget& budget) {
    return fmt::format("{} {} {:g}", metric_label(budget.metric),
                       budget.metric == budget_metric::ssim ? ">=" : "<=", budget.value);
}

// The cheapest within budget of the variants, on one error (overall or a material's); where none
// is, the path tracer's answer from the ladder and the closest variant.
template <class error_of, class cost_of, class rung_error_of>
recommended choose(const std::vector<variant_result>& variants, const study_budget& budget, error_of error,
                   cost_of cost, const std::string& where, std::optional<std::string>* closest,
                   const std::vector<convergence_point>& ladder, rung_error_of rung_error) {
    const variant_result* best = nullptr;
    for (const variant_result& v : variants)
        if (within_budget(error(v), budget) &&
            (!best || cheaper(cost(v), v.frame_seconds, cost(*best), best->frame_seconds)))
            best = &v;
    if (best) return {best->spec.id, true, describe(*best, error(*best), budget, where), std::nullopt};
    const variant_result* near = nullptr;
    for (const variant_result& v : variants)
        if (!near || !no_worse(budget_value(error(*near), budget.metric),
                               budget_value(error(v), budget.metric), budget.metric))
            near = &v;
    if (!near) return {};
    if (closest) *closest = near->spec.id;
    std::optional<path_tracer_rung> traced = path_tracer_answer(ladder, budget, rung_error);
    std::string near_text = describe(*near, error(*near), budget, where);
    std::string sentence;
    if (!traced)
        sentence =
            fmt::format("nothing meets {}{}; the closest is {}", budget_text(budget), where, near_text);
    else if (traced->within_budget)
        sentence = fmt::format(
            "no real-time trick meets {}{}; the path tracer does from {} spp: {} {:.3g}{} at {:.3g} s "
            "per frame on this CPU. The closest trick is {}",
            budget_text(budget), where, traced->spp, metric_label(budget.metric), traced->error, where,
            traced->seconds, near_text);
    else
        sentence = fmt::format(
            "nothing meets {}{}, not even the path tracer at {} spp ({} {:.3g}{}, {:.3g} s per frame); the "
            "closest trick is {}",
            budget_text(budget), where, traced->spp, metric_label(budget.metric), traced->error, where,
            traced->seconds, near_text);
    return {near->spec.id, false, sentence, traced};
}

}  // namespace

double budget_value(const error_summary& e, budget_metric metric) {
    switch (metric) {
        case budget_metric::flip: return e.flip_mean;
        case budget_metric::relmse: return e.relmse ? *e.relmse : e.relmse_upper;
        case budget_metric::ssim: return e.ssim;
    }
    return 0;
}

bool within_budget(const error_summary& e, const study_budget& budget) {
    return no_worse(budget_value(e, budget.metric), budget.value, budget.metric);
}

void mark_pareto_front(std::vector<variant_result>& variants, const study_budget& budget) {
    for (variant_result& v : variants) {
        double ev = budget_value(v.overall, budget.metric);
        v.pareto = std::none_of(variants.begin(), variants.end(), [&](const variant_result& u) {
            double eu = budget_value(u.overall, budget.metric);
            bool as_good = u.frame_seconds <= v.frame_seconds && no_worse(eu, ev, budget.metric);
            return &u != &v && as_good && (u.frame_seconds < v.frame_seconds || eu != ev);
        });
    }
}

variant_settings recommended_combination(const std::vector<variant_result>& variants,
                                         const study_budget& budget) {
    auto baseline = std::find_if(variants.begin(), variants.end(),
                                 [](const variant_result& v) { return v.spec.group == "baseline"; });
    IBLAB_CHECK(baseline != variants.end());
    variant_settings combined = baseline->spec.settings;
    for (const char* group :
         {"irradiance", "ao", "lights", "fresnel", "eval", "eta", "glossy", "lookup", "secondary"}) {
        std::vector<variant_result> candidates{*baseline};
        for (const variant_result& v : variants)
            if (v.spec.group == group) candidates.push_back(v);
        if (candidates.size() == 1) continue;
        recommended pick = choose(
            candidates, budget, [](const variant_result& v) -> const error_summary& { return v.overall; },
            [](const variant_result& v) -> const gpu_cost& { return v.cost; }, "", nullptr, {},
            [](const convergence_point&) { return static_cast<const error_summary*>(nullptr); });
        for (const variant_result& v : candidates)
            if (v.spec.id == pick.variant) apply_group(combined, v.spec.settings, group);
    }
    return combined;
}

recommendation recommend(const std::vector<variant_result>& variants,
                         const std::vector<material_coverage>& seen, const study_budget& budget,
                         const std::vector<convergence_point>& ladder, double halves_flip) {
    recommendation r;
    if (budget.metric == budget_metric::flip && budget.value < halves_flip) {
        r.below_noise = fmt::format(
            "The budget {} is below what this reference can tell apart: its two halves differ from each "
            "other by HDR-FLIP {:.3g}, so an image within the budget and one outside it would measure alike. "
            "Nothing is recommended on it: render a less noisy reference (--reference-noise, "
            "--reference-max-seconds, --reference-time) or set a budget of at least {:.3g}.",
            budget_text(budget), halves_flip, halves_flip);
        r.overall = {"", false, *r.below_noise, std::nullopt};
        for (const material_coverage& m : seen)
            r.per_material[m.name] = {"", false, "not judged: the budget is below the reference's noise",
                                      std::nullopt};
        return r;
    }
    r.overall = choose(
        variants, budget, [](const variant_result& v) -> const error_summary& { return v.overall; },
        [](const variant_result& v) -> const gpu_cost& { return v.cost; }, "", &r.closest, ladder,
        [](const convergence_point& c) { return &c.error; });
    for (const material_coverage& m : seen) {
        std::vector<variant_result> on;  // the variants measured on this material
        for (const variant_result& v : variants)
            if (v.per_material.count(m.name)) on.push_back(v);
        r.per_material[m.name] = choose(
            on, budget,
            [&](const variant_result& v) -> const error_summary& { return v.per_material.at(m.name); },
            [&](const variant_result& v) -> const gpu_cost& { return v.material_cost.at(m.name); },
            " on " + m.name, nullptr, ladder,
            [&](const convergence_point& c) -> const error_summary* {
                auto it = c.per_material.find(m.name);
                return it == c.per_material.end() ? nullptr : &it->second;
            });
    }
    // what the scene does not need: a choice that moves the error by under a tenth of the budget
    auto baseline = std::find_if(variants.begin(), variants.end(),
                                 [](const variant_result& v) { return v.spec.group == "baseline"; });
    if (baseline == variants.end()) return r;
    const double base = budget_value(baseline->overall, budget.metric);
    const double negligible = 0.1 * (budget.metric == budget_metric::ssim ? 1 - budget.value : budget.value);
    for (const variant_result& v : variants) {
        if (v.spec.group == "baseline" || v.spec.group == "recommended") continue;
        const approx_options& o = v.spec.settings.approx;
        std::string what;
        if (v.spec.group == "ao" && o.ao == ao_source::none)
            what = "AO moves {} by {:.2g} here: leave it out";
        if (v.spec.group == "ao" && o.ao_multibounce)
            what = "GTAO's multi-bounce correction moves {} by {:.2g} here: leave it out";
        if (v.spec.group == "fresnel" && o.fresnel == fresnel_model::exact)
            what = "exact Fresnel moves {} by {:.2g} here: Schlick is enough";
        if (v.spec.group == "eval")
            what = "per-pixel vectors against per-vertex ones move {} by {:.2g} here: per vertex is enough";
        if (v.spec.group == "eta")
            what = "dispersion (three etas) moves {} by {:.2g} here: one eta is enough";
        if (v.spec.group == "secondary" && o.secondary == secondary_rays::scene)
            what =
                "reflections and refractions traced through the scene move {} by {:.2g} here: the "
                "environment "
                "at infinity is enough";
        if (v.spec.group == "lookup" && o.lookup.filter == lookup_filter::anisotropic &&
            o.lookup.lod_bias == 0)
            what = "anisotropic lookups move {} by {:.2g} here: bilinear lookups are enough";
        if (v.spec.group == "irradiance" && o.probes.diffuse)
            what = "SH9 of local probes moves {} by {:.2g} here: the map's SH9 is enough";
        else if (v.spec.group == "irradiance" && o.irradiance == irradiance_source::sh9)
            what = "the SH window " + to_string(o.window) + " moves {} by {:.2g} here: no window is needed";
        double moved = std::abs(budget_value(v.overall, budget.metric) - base);
        const char* label = metric_label(budget.metric);
        if (!what.empty() && moved < negligible)
            r.not_needed.push_back(fmt::vformat(what, fmt::make_format_args(label, moved)));
    }
    return r;
}

}  // namespace iblab
