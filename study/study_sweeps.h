// The stability sweeps a study runs: those that the materials its cameras see call for (one
// table, below), each once per study (the lit ones once per environment map, with the scene's
// own map), at the quick size. Their charts and summaries go into the study's report.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "study/study_variants.h"
#include "sweep/sweep.h"

namespace iblab {

/// How the study runs its sweeps: not at all, at the quick size (the default: well under a
/// minute each), or at the full size of `iblab sweep`.
enum class study_sweep_size { none, quick, full };
inline constexpr std::array study_sweep_size_names = {"none", "quick", "full"};
template <>
inline constexpr auto& enum_names<study_sweep_size> = study_sweep_size_names;

/// What makes a sweep relevant to a scene: a material of one of these types in view.
struct sweep_relevance {
    sweep_kind kind;
    std::vector<material_type> materials;
    bool lit;              // the sweep lights with a map: run with the scene's own
    std::string_view why;  // why the sweep matters to such a scene, for the report
};

/// Every sweep the study knows, in the order the report shows them.
const std::vector<sweep_relevance>& study_sweep_table();

/// One sweep of the study and the scenes it is for.
struct study_sweep {
    sweep_options options;
    sweep_result result;      // empty until it has run
    std::string environment;  // the map it used ("" for the sweeps that use none)
    struct reason {
        std::string scene;
        std::string_view why;
    };
    std::vector<reason> scenes;
};

/// One scene's materials in view and its map's file.
struct sweep_scene {
    std::string name, environment;
    std::vector<material_coverage> materials;
};

/// The sweeps the scenes call for, in the table's order, each lit one once per map; not run yet.
std::vector<study_sweep> plan_study_sweeps(const std::vector<sweep_scene>& scenes, study_sweep_size size);

/// plan_study_sweeps, run.
/// `progress` gets one line per sweep. Throws iblab::error (a sweep with a non-finite value is one).
std::vector<study_sweep> run_study_sweeps(const std::vector<sweep_scene>& scenes, study_sweep_size size,
                                          const std::function<void(const std::string&)>& progress);

/// Where sweep i's charts go in the study's folder: images/sweeps/NAME, NAME the sweep's name and,
/// for a lit sweep, its map's ("sh-ringing-city"), numbered where two would collide.
std::string study_sweep_folder(const std::vector<study_sweep>& sweeps, size_t i);

}  // namespace iblab
