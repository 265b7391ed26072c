#pragma once
// Pieces of plan() shared by its source files. Internal.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/Goal.h>
#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"

#include "vam/planner/duration_cache.hpp"
#include "vam/planner/plan_report.hpp"
#include "vam/planner/planner.hpp"

namespace vam::planner::detail {

/// What a planner run hands back to plan(), before simplification and re-check.
struct PlannerRun {
    ModePath path;
    bool solved = false;
    double time_to_first_s = -1.0;
    double planning_time_s = 0.0;
    std::string reason;  ///< why not solved
    double memory_mb = 0.0;        ///< the planner's peak memory estimate (vamrm, lattice)
    /// vamrm: the improving solutions it simplified while planning (planner.cpp).
    std::vector<ModePath> improvements;
    std::size_t pruned_poses = 0;  ///< vamrm: poses forgotten to stay within the budget
    std::optional<LatticeSpacing> lattice;  ///< the lattice: the spacing it searched
};

/// Re-checks a run's path and reports it, as every planner's result is finished:
/// simplified (when `simplify`; off when the path's shape is the point: a given pose
/// path, a clearance-seeking path), re-checked under the exact thresholds, measured.
/// `name` is the planner the result reports ("vamrm", "schedule", "roadmap", ...).
PlanResult finish(const PlanRequest& request, const std::string& name, const PlannerRun& run, ModeSet start_modes,
                  ModeSet goal_modes, bool simplify);

/// A plan of a request under the length objective (plan(), or a prepared roadmap's).
using LengthPlanner = std::function<PlanResult(const PlanRequest&)>;
/// Re-checked plans of a request searched by the duration objective's estimate number
/// `search` (0: DurationBoundObjective; 1: the same weighing static torques), each with
/// what it is ("duration estimate, simplified"). With `until_first` the search ends at its
/// first path, or at the request's budget if it finds none before.
using BoundPlanner =
    std::function<std::vector<std::pair<PlanResult, std::string>>(const PlanRequest&, int search, bool until_first)>;

/// The duration objective (docs/planner.md, "Plans chosen by duration"): the candidates
/// of `bound_plan` (when given, for searches 0 .. bound_searches - 1) and of `length_plan` at each switch cost of
/// duration_sweep_switch_costs(), each as planned and rescheduled by time, timed exactly with
/// request.timing; the fastest is refined (refine_by_time) and returned, its cost the
/// duration in seconds. Each run gets the request's iterations, or a share of its time
/// (weighed by kPlainRunWeight, kTorqueRunWeight and kSweepRunWeight; under a wall-clock
/// cap kRunShareOfCap of it for all runs); the wall-clock cap and the cancel flag hold
/// over every step, checked between two timings. Under a cap and a time budget a quick
/// first search's path is timed coarsely at once (duration_first_timing: the first plan
/// that can be returned), timed exactly before it is returned, and the refinement keeps
/// a reserve of two exact timings before the cap. The fastest estimate-search path (by the rough timing)
/// is timed and refined before the sweep runs; then every candidate is compared, most
/// promising first by its rough duration, as planned and then rescheduled; each path is
/// timed once (TimedPathCache); one whose duration_lower_bound is no shorter than the
/// best duration so far is not timed, and one whose schedules' bound is not rescheduled.
PlanResult plan_by_duration(const PlanRequest& request, const LengthPlanner& length_plan,
                            const BoundPlanner& bound_plan, int bound_searches = 1);

/// The duration objective's refinement of a candidate `path` (timed `duration`
/// exactly): a pattern search moving each interior pose that is no switch pose by a
/// step along +-x, +-y and +-phi, keeping a move whose two motions stay valid in the
/// pose's mode under the planning thresholds and whose duration by the rough timing
/// (`rough`: the same timing on a coarser grid, several times cheaper) is shorter, the
/// step halved after a pass without one (three times): first on the path's own poses (a
/// tenth of its mean motion in the path metric), then with the midpoint of each
/// same-mode motion added (a path of at most 12 motions; a quarter), so that a straight
/// motion may bend; a kept step is tried again along its direction (four times at most)
/// and its opposite is then not tried. After each pass that moved a pose the path is
/// timed exactly (`durations`) and kept only when that is shorter than the best so far. At most
/// `max_timings` rough timings, half each phase; stops when `stopped()` says so (with the
/// last exactly faster path). Returns whether the path changed (`path` and `duration`
/// then hold the faster one and its exact duration; not yet re-checked).
bool refine_by_time(const PlanningSettings& settings, TimedPathCache& durations, TimedPathCache& rough,
                    ModePath& path, double& duration, int max_timings, const std::function<bool()>& stopped);

/// The lattice baseline on the request (planner "lattice").
PlannerRun run_lattice(const PlanRequest& request, ModeSet start_modes, ModeSet goal_modes);

/// Shortcutting and switch moving under the request's planning settings.
ModePath simplify_for_plan(const ModePath& path, const PlanningSettings& settings, unsigned seed);

/// The modes a start or goal may take (the path layer's, vam/path/plan_query.hpp).
using vam::endpoint_modes;

/// The OMPL planner of `kind`; null for the lattice.
ompl::base::PlannerPtr make_ompl_planner(PlannerKind kind, const ompl::base::SpaceInformationPtr& si);

/// Sets OMPL's declared parameters by name; throws vam::Error(InvalidInput) naming
/// "planner_params.NAME" for an unknown name (listing the known ones) or a bad value.
void apply_planner_params(ompl::base::Planner& planner, const std::map<std::string, std::string>& params);

/// The lattice's parameters (planner_parameters(PlannerKind::Lattice)).
std::vector<PlannerParameter> lattice_parameters();

/// The goal pose in any of `modes`: a GoalStates whose distance counts only goal
/// states of the same mode, so that arriving at the goal pose in another mode does not
/// satisfy it (OMPL's GoalStates ignores the mode, which has no length).
ompl::base::GoalPtr make_mode_goal(const ompl::base::SpaceInformationPtr& si, const Pose& pose, ModeSet modes);

/// Lets OMPL's own planners switch: with probability `rate` the space's sampler
/// returns an earlier valid sample's pose in another mode valid there. Tree and roadmap
/// planners then find the earlier sample at distance 0 (the mode has no length) and
/// connect the two by a switch, which they could otherwise never produce (a switch
/// needs bit-identical poses).
void use_switch_proposing_sampler(const ompl::base::SpaceInformationPtr& si, const ModeEvaluator& evaluator,
                                  double rate);

/// States to waypoints; consecutive duplicates (same pose and mode) are dropped.
ModePath to_mode_path(const ompl::geometric::PathGeometric& path);

}  // namespace vam::planner::detail
