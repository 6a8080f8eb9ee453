#include "farm/references.h"

#include <fmt/core.h>

#include <filesystem>

#include "core/error.h"
#include "farm/completion.h"
#include "farm/plan.h"

namespace iblab {

farm_reference_lookup find_farm_reference(const std::string& plan_dir, const std::string& card) {
    farm_reference_lookup out;
    farm_plan plan;
    try {
        plan = read_plan(plan_dir);
    } catch (const error& e) {
        out.problem = e.what();
        return out;
    }
    std::error_code ec;
    std::filesystem::path wanted = std::filesystem::weakly_canonical(std::filesystem::absolute(card), ec);
    for (const farm_scene& s : plan.scenes) {
        if (std::filesystem::path(s.card) != wanted) continue;
        if (s.halves.size() != 2) {
            out.problem = fmt::format("{}: scene {} has {} halves, not 2", plan_path(plan_dir), s.name,
                                      s.halves.size());
            return out;
        }
        for (const farm_half& h : s.halves)
            if (std::string why = merge_incomplete_reason(plan, h); !why.empty()) {
                out.problem = fmt::format(
                    "the farm's reference of {} (seed {}) is not ready: {} (see iblab farm "
                    "status {})",
                    card, h.seed, why, plan_path(plan_dir));
                return out;
            }
        out.reference = farm_reference{s.halves[0].output, s.halves[1].output, plan.spp};
        return out;
    }
    out.problem =
        fmt::format("{}: no scene of the plan has the card {}", plan_path(plan_dir), wanted.string());
    return out;
}

farm_reference require_farm_reference(const std::string& plan_dir, const std::string& card) {
    farm_reference_lookup found = find_farm_reference(plan_dir, card);
    if (!found.reference) throw error("", found.problem);
    return *found.reference;
}

}  // namespace iblab
