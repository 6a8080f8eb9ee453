// `iblab farm status`: what is done, running, pending and failed, from the outputs, the logs, the
// local engine's LOG.pid files, and squeue for the jobs the Slurm engine submitted.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "farm/plan.h"

namespace iblab {

// done: its output is complete; running / pending: so says its live process or squeue;
// blocked: queued on a dependency Slurm says can never be satisfied; failed: it ran (its log
// exists) and left no complete output; not_started: no log; unknown: submitted to Slurm but
// squeue cannot be asked.
enum class task_state { done, running, pending, blocked, failed, not_started, unknown };
inline constexpr std::array task_state_names = {"done",   "running",     "pending", "blocked",
                                                "failed", "not started", "unknown"};
template <>
inline constexpr auto& enum_names<task_state> = task_state_names;

struct half_status {
    uint64_t seed = 0;
    std::vector<task_state> shards;
    task_state merge = task_state::not_started;
    std::string merged;  // the merged EXR (complete when merge is done)
};

struct scene_status {
    std::string name;
    std::vector<half_status> halves;
};

struct farm_status {
    std::vector<scene_status> scenes;
    std::string slurm;  // "not used", "squeue", or why squeue could not be asked
};

/// Slurm's states of jobs and array tasks ("123" or "123_4") from `squeue --array`, with the
/// pending reason after a '/' where it is DependencyNeverSatisfied.
std::map<std::string, std::string> parse_squeue(const std::string& out);

farm_status run_status(const farm_plan& plan);

/// The jobs of DIR/slurm/jobs.json that squeue still lists ("123_4", "124"); none if squeue is
/// not there or fails.
std::vector<std::string> farm_jobs_in_queue(const farm_plan& plan);

nlohmann::json to_json(const farm_status& status);

/// One line per scene, and a last line with the totals.
std::string status_table(const farm_status& status);

}  // namespace iblab
