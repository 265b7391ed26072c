#pragma once
// What a planner returns: the checked mode path and its report (plan.json's fields,
// docs/conventions.md section 6).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "vam/path/path.hpp"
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
    /// The planner's own data at its largest, by its estimate (vamrm's roadmap, the
    /// lattice's search; 0 for OMPL's planners), and the request's budget for it.
    double planner_memory_mb = 0.0;
    double max_memory_mb = kDefaultMemoryBudgetMb;
    std::size_t pruned_poses = 0;  ///< vamrm: poses forgotten by pruning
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
    /// The lattice planner's spacing (plan.json's "lattice"): of the level that produced
    /// the path (it runs coarse to fine within the budget), or of the last level tried
    /// when none did. Empty for every other planner.
    struct LatticeSpacing {
        double xy_resolution = 0.0;       ///< node spacing in x and y
        double phi_resolution_deg = 0.0;  ///< node spacing in phi
    };
    std::optional<LatticeSpacing> lattice;
    /// The duration objective's choice (plan.json's "duration"): which candidate won,
    /// how many candidates were found, timed, and skipped (a path already timed, or one
    /// whose lower bound is no shorter than the best duration so far). Empty
    /// under every other objective; with it, `cost` is the trajectory's duration in s.
    struct DurationChoice {
        std::string candidate;  ///< e.g. "length, switch cost 3, schedule time"
        int candidates = 0;
        int timed = 0;
        int skipped = 0;
        /// Since the plan began, when the first candidate had been timed: the wall-clock
        /// time and this thread's CPU time, s (negative: none was).
        double first_timed_s = -1.0;
        double first_timed_cpu_s = -1.0;
    };
    std::optional<DurationChoice> duration;

    /// Takes `checked` as the path, with what describes it: its length in the metric of
    /// `rho`, switches, clutch changes, and the extremes of its exact re-check `check`.
    /// The cost (which depends on the objective) and the status are the caller's.
    void take_checked_path(ModePath checked, const PathCheck& check, double rho);
};

}  // namespace vam
