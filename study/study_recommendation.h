// The recommendation: under an error budget, the cheapest variant (by GPU cost, then per-frame
// time) whose error is within it, for the scene and for each material; what the scene does not
// need; where no variant meets the budget, the path tracer's own cheapest rung that does (the top
// of the ladder, so that a budget always has an answer) and the closest variant; and nothing at
// all for a budget below what the reference's noise can tell apart.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "study/study_variants.h"

namespace iblab {

enum class budget_metric { flip, relmse, ssim };
inline constexpr std::array budget_metric_names = {"flip", "relmse", "ssim"};
template <>
inline constexpr auto& enum_names<budget_metric> = budget_metric_names;
/// The values each metric can take, which its budget must lie in: HDR-FLIP's mean [0, 1], relMSE
/// [0, inf), SSIM (0, 1] (a budget of SSIM is the least allowed; 0 or below admits anything).
struct metric_range {
    double low, high;
    bool low_included, high_included;
    const char* text;
};
inline constexpr std::array budget_metric_ranges = {
    metric_range{0, 1, true, true, "from 0 to 1"},
    metric_range{0, std::numeric_limits<double>::infinity(), true, false, "0 or more"},
    metric_range{0, 1, false, true, "above 0 and at most 1"}};
static_assert(budget_metric_ranges.size() == budget_metric_names.size());

struct study_budget {
    budget_metric metric = budget_metric::flip;
    double value = 0.05;
};

/// The error a budget reads: HDR-FLIP's mean, relMSE (its upper bound where the reference is too
/// noisy to give a value) or SSIM.
double budget_value(const error_summary& e, budget_metric metric);
bool within_budget(const error_summary& e, const study_budget& budget);

/// A rung of the path tracer's own convergence ladder against the reference (an independent
/// render of `spp` samples), over the objects and over each material.
struct convergence_point {
    int spp = 0;
    double seconds = 0;
    error_summary error;
    std::map<std::string, error_summary> per_material;
};

/// The path tracer as the answer where no variant meets the budget: its cheapest rung within the
/// budget, or (within_budget false) its top rung, which does not meet it either.
struct path_tracer_rung {
    int spp = 0;
    double seconds = 0;  // per frame, on the CPU of the study
    double error = 0;    // the budget's metric
    bool within_budget = false;
};

struct recommended {
    std::string variant;  // empty: nothing recommended (a budget below the reference's noise)
    bool within_budget = false;
    std::string sentence;
    std::optional<path_tracer_rung> path_tracer;  // no variant within budget, and a ladder given
};

struct recommendation {
    recommended overall;
    std::map<std::string, recommended> per_material;
    std::vector<std::string> not_needed;
    std::optional<std::string> closest;  // nothing meets the budget: the closest variant's id
    // the budget is below what the reference can tell apart: why, and what to do (then nothing is
    // recommended, and nothing said to be not needed)
    std::optional<std::string> below_noise;
};

/// Marks each variant's `pareto` (the front of frame seconds against the budget's metric).
void mark_pareto_front(std::vector<variant_result>& variants, const study_budget& budget);

/// For each group, the cheapest variant within budget among it and the baseline (else the one
/// with the least error): their choices together, on top of the baseline.
variant_settings recommended_combination(const std::vector<variant_result>& variants,
                                         const study_budget& budget);

/// `ladder`: the path tracer's rungs, the answer where no variant meets the budget. `halves_flip`:
/// HDR-FLIP of the reference's two halves against each other, below which a budget of HDR-FLIP
/// cannot be judged (FLIP has no noise correction; relMSE's budget reads its upper bound, which
/// holds the reference's noise, and SSIM is not judged for it).
recommendation recommend(const std::vector<variant_result>& variants,
                         const std::vector<material_coverage>& seen, const study_budget& budget,
                         const std::vector<convergence_point>& ladder = {}, double halves_flip = 0);

}  // namespace iblab
