// `iblab study`: every real-time trick of the lecture that applies to a scene, on one chart of
// speed against accuracy. A ground truth good enough to judge by (two independent path-traced
// halves, cached), the variants (one choice at a time from a baseline), the error taken apart per
// material, and the cheapest variant within an error budget. The files it writes are the contract
// of /work/brief/STUDY_SCHEMA.md (results.json, images/), read by study/study_report.py.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fit/ao_bounce_fit.h"
#include "study/study_decomposition.h"
#include "study/study_recommendation.h"
#include "study/study_reference.h"
#include "study/study_sweeps.h"
#include "study/study_variants.h"

namespace iblab {

struct study_options {
    std::vector<std::string> cards;
    study_budget budget;
    reference_options reference;
    std::optional<int> width, height;                   // film size overrides
    int frame_repeats = 3;                              // per-frame time: the median of this many frames
    study_sweep_size sweeps = study_sweep_size::quick;  // the stability sweeps the materials call for
    std::function<void(const std::string&)> progress;   // one line per step; empty: silent
};

/// One scene's study.
struct scene_study {
    std::string name, card;
    int width = 0, height = 0;
    std::vector<material_coverage> materials;
    study_reference reference;
    std::vector<convergence_point> convergence;
    std::vector<variant_result> variants;
    std::string recommended_combination;  // the id of the variant of the recommended choices
    std::vector<std::string> skipped;     // the kinds of variant left out, and why
    double flip_between_halves = 0;       // HDR-FLIP of one half against the other: FLIP's noise floor
    std::vector<decomposition_row> decomposition;
    recommendation advice;
    std::optional<fresnel_fit_summary> fresnel_fit;
    // GTAO's multi-bounce cubic refitted to the path reference at the Lambertian pixels (the
    // direct render's ao, irradiance and albedo layers), beside the published coefficients
    std::optional<ao_bounce_fit_result> ao_bounce_fit;
};

struct study_result {
    std::string cpu;  // cpu_model() and the threads used
    study_budget budget;
    std::vector<scene_study> scenes;
    std::vector<study_sweep> sweeps;  // those the scenes' materials call for (study_sweep_table)
};

/// One scene's study; `card` keys the reference cache (empty: a scene made in code, not cached).
scene_study study_scene(const scene& s, const bvh& accel, const std::string& name, const std::string& card,
                        const study_options& options);

/// Pure computation (except the reference cache, which it reads and fills): no output files.
study_result run_study(const study_options& options);

/// results.json of STUDY_SCHEMA.md.
nlohmann::json to_json(const study_result& result);

/// run_study, then results.json and images/ into a temporary folder, the report script run on it,
/// and the folder's contents moved into `output` all or nothing. Throws iblab::error.
void study_command(const study_options& options, const std::string& output);

/// "flip=0.05", "relmse=0.01" or "ssim=0.95"; throws iblab::error naming --budget.
study_budget parse_budget(const std::string& text);

}  // namespace iblab
