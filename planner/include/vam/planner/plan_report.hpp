#pragma once
// The planner's figures of its own run, typed: what it records in PlanResult::report
// (vam/path/planner_report.hpp) and how a caller reads them back. plan.json writes
// them under the keys named here (docs/conventions.md section 6).

#include <cstddef>
#include <optional>
#include <string>

#include "vam/path/plan_result.hpp"

namespace vam::planner {

/// The lattice planner's spacing (plan.json's "lattice"): of the level that produced the
/// path (it runs coarse to fine within the budget), or of the last level tried when
/// none did.
struct LatticeSpacing {
    double xy_resolution = 0.0;       ///< node spacing in x and y
    double phi_resolution_deg = 0.0;  ///< node spacing in phi
};

/// The duration objective's choice (plan.json's "duration", beside "objective":
/// "duration"): which candidate won, how many candidates were found, timed, and skipped
/// (a path already timed, or one whose lower bound is no shorter than the best duration
/// so far). With it, PlanResult::cost is the trajectory's duration in s.
struct DurationChoice {
    std::string candidate;  ///< e.g. "length, switch cost 3, schedule time"
    int candidates = 0;
    int timed = 0;
    int skipped = 0;
    /// Since the plan began, when the first candidate had been timed: the wall-clock
    /// time and this thread's CPU time, s (negative: none was). Not in plan.json.
    double first_timed_s = -1.0;
    double first_timed_cpu_s = -1.0;
    /// The first timed candidate: its duration, s (negative: none), and what it is. Under
    /// a wall-clock cap that is the first search's first path, timed coarsely (its
    /// candidate name ends in ", coarse timing"; docs/planner.md). Not in plan.json.
    double first_duration_s = -1.0;
    std::string first_candidate;
};

/// The planner's own data at its largest, by its estimate (vamrm's roadmap, the
/// lattice's search; 0 for OMPL's planners): plan.json's "planner_memory_mb".
double planner_memory_mb(const PlanResult& result);
void set_planner_memory_mb(PlanResult& result, double mb);

/// vamrm: the poses forgotten by pruning to stay within the memory budget (0 for the
/// other planners). Not in plan.json.
std::size_t pruned_poses(const PlanResult& result);
void set_pruned_poses(PlanResult& result, std::size_t count);

/// The lattice's spacing; empty for every other planner.
std::optional<LatticeSpacing> lattice_spacing(const PlanResult& result);
void set_lattice_spacing(PlanResult& result, const LatticeSpacing& spacing);

/// The duration objective's choice; empty under every other objective.
std::optional<DurationChoice> duration_choice(const PlanResult& result);
void set_duration_choice(PlanResult& result, const DurationChoice& choice);

}  // namespace vam::planner
