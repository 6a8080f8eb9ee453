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

// The cheapest within budget of the variants, on one error (overall or a material's).
template <class error_of, class cost_of>
recommended choose(const std::vector<variant_result>& variants, const study_budget& budget, error_of error,
                   cost_of cost, const std::string& where, std::optional<std::string>* closest) {
    const variant_result* best = nullptr;
    for (const variant_result& v : variants)
        if (within_budget(error(v), budget) &&
            (!best || cheaper(cost(v), v.frame_seconds, cost(*best), best->frame_seconds)))
            best = &v;
    if (best) return {best->spec.id, true, describe(*best, error(*best), budget, where)};
    const variant_result* near = nullptr;
    for (const variant_result& v : variants)
        if (!near || !no_worse(budget_value(error(*near), budget.metric),
                               budget_value(error(v), budget.metric), budget.metric))
            near = &v;
    if (!near) return {};
    if (closest) *closest = near->spec.id;
    return {near->spec.id, false,
            fmt::format("nothing meets {} {} {:g}{}; the closest is {}", metric_label(budget.metric),
                        budget.metric == budget_metric::ssim ? ">=" : "<=", budget.value, where,
                        describe(*near, error(*near), budget, where))};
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
    for (const char* group : {"irradiance", "ao", "fresnel", "eval", "eta", "glossy"}) {
        std::vector<variant_result> candidates{*baseline};
        for (const variant_result& v : variants)
            if (v.spec.group == group) candidates.push_back(v);
        if (candidates.size() == 1) continue;
        recommended pick = choose(
            candidates, budget, [](const variant_result& v) -> const error_summary& { return v.overall; },
            [](const variant_result& v) -> const gpu_cost& { return v.cost; }, "", nullptr);
        for (const variant_result& v : candidates)
            if (v.spec.id == pick.variant) apply_group(combined, v.spec.settings, group);
    }
    return combined;
}

recommendation recommend(const std::vector<variant_result>& variants,
                         const std::vector<material_coverage>& seen, const study_budget& budget) {
    recommendation r;
    r.overall = choose(
        variants, budget, [](const variant_result& v) -> const error_summary& { return v.overall; },
        [](const variant_result& v) -> const gpu_cost& { return v.cost; }, "", &r.closest);
    for (const material_coverage& m : seen) {
        std::vector<variant_result> on;  // the variants measured on this material
        for (const variant_result& v : variants)
            if (v.per_material.count(m.name)) on.push_back(v);
        r.per_material[m.name] = choose(
            on, budget,
            [&](const variant_result& v) -> const error_summary& { return v.per_material.at(m.name); },
            [&](const variant_result& v) -> const gpu_cost& { return v.material_cost.at(m.name); },
            " on " + m.name, nullptr);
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
        if (v.spec.group == "irradiance" && o.irradiance == irradiance_source::sh9)
            what = "the SH window " + to_string(o.window) + " moves {} by {:.2g} here: no window is needed";
        double moved = std::abs(budget_value(v.overall, budget.metric) - base);
        const char* label = metric_label(budget.metric);
        if (!what.empty() && moved < negligible)
            r.not_needed.push_back(fmt::vformat(what, fmt::make_format_args(label, moved)));
    }
    return r;
}

}  // namespace iblab
