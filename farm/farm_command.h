// The `iblab farm run` and `iblab farm status` commands (`plan` is farm_plan_command in plan.h).
#pragma once

#include <array>
#include <string>

#include "core/enum_names.h"
#include "farm/local_engine.h"
#include "farm/slurm_engine.h"

namespace iblab {

enum class farm_engine { local, slurm };
inline constexpr std::array farm_engine_names = {"local", "slurm"};
template <>
inline constexpr auto& enum_names<farm_engine> = farm_engine_names;

struct farm_run_options {
    std::string plan;  // DIR/plan.json or DIR
    farm_engine engine = farm_engine::local;
    local_run_options local;
    slurm_options slurm;
};

/// Runs the plan on the engine and prints what it did: local: one line per task and the failures
/// with their logs' last lines; slurm: the job ids. Returns the exit status (1 if anything
/// failed). Throws iblab::error for a bad plan or a failed submission.
int farm_run_command(const farm_run_options& options);

/// Prints the status table (or its JSON); returns 0.
int farm_status_command(const std::string& plan, bool json);

}  // namespace iblab
