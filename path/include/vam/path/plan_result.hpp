#pragma once
// What a planner returns: the checked mode path and its report (plan.json's fields,
// docs/conventions.md section 6).

#include <cstddef>
#include <cstdint>
#include <string>

#include "vam/path/path.hpp"
#include "vam/path/planner_report.hpp"
#include "vam/path/settings.hpp"
#include "vam/path/verify.hpp"

namespace vam {

enum class PlanStatus { Solved, NoPath };
std::string to_string(PlanStatus status);  ///< "solved" / "no_path"

struct PlanResult {
    PlanStatus status = PlanStatus::NoPath;
    ModePath path;  ///< empty unless solved; start first, goal last
    /// length + switch_cost x switches (docs/conventions.md section 5); under the
    /// duration objective, the timed trajectory's duration in seconds.
    double cost = 0.0;
    double length = 0.0;  ///< in the path metric (docs/conventions.md section 5)
    int switches = 0;
    int clutch_changes = 0;
    double time_to_first_s = -1.0;  ///< negative when no solution was found
    double planning_time_s = 0.0;   ///< the planner's run, without the re-check
    /// The request's budget for the planner's own data (its estimate at the largest is in
    /// `report`: vam/planner/plan_report.hpp).
    double max_memory_mb = kDefaultMemoryBudgetMb;
    std::string planner;
    std::uint32_t seed = 1;
    double switch_cost = 1.0;
    /// Extremes over the re-check's samples, under the exact thresholds.
    double min_inv_kappa = 0.0;
    PathLocation min_inv_kappa_at;
    double max_psi_deg = 0.0;
    PathLocation max_psi_at;
    /// True when the returned path is the simplified one; false when simplification
    /// was off or its result failed the re-check and the planner's own path was kept.
    bool simplified = false;
    std::string reason;  ///< why there is no path; empty when solved
    /// What the planner reports of its own run (its memory estimate, the lattice's
    /// spacing, the duration objective's choice): the planner's typed accessors read it
    /// (vam/planner/plan_report.hpp), plan.json writes it.
    PlannerReport report;

    /// Takes `checked` as the path, with what describes it: its length in the metric of
    /// `rho`, switches, clutch changes, and the extremes of its exact re-check `check`.
    /// The cost (which depends on the objective) and the status are the caller's.
    void take_checked_path(ModePath checked, const PathCheck& check, double rho);
};

}  // namespace vam
