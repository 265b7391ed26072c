#pragma once
// What every plan answers, whoever makes it (a planner from scratch, a prepared roadmap,
// or the modes scheduled along a given pose path, along.hpp), and the checks of its start
// and goal in the words of every planner's errors. No OMPL: the planner-off tree has it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vam/kinematics/indices.hpp"
#include "vam/path/settings.hpp"

namespace vam {

/// From where to where, in which modes at the ends, and the seed of the random choices.
/// Angles in radians, as everywhere in the library. (Also vam::planner::PlanQuery.)
struct PlanQuery {
    Pose start;  ///< phi in radians
    Pose goal;
    /// Mode at the start / goal; empty: any mode valid there (the planner chooses).
    std::optional<ActuatingMode> start_mode, goal_mode;
    /// Empty: plan a path from start to goal. Otherwise a given pose path (at least two
    /// poses, the first equal to start and the last to goal: set_along() sets all three)
    /// whose modes are scheduled instead of planning one (`vam plan --along`,
    /// plan_along()): the modes with the fewest switches (then fewest clutch changes),
    /// switching at the given poses or between them (motions are split every 0.05 in the
    /// metric); never simplified. A pose unreachable or valid in no mode is invalid input
    /// naming it ("pose 3 ..."); a motion no mode serves is NoPath with the reason.
    std::vector<Pose> along;
    /// The seed of every random choice (OMPL's generator, the simplifier's shortcuts); >= 1.
    std::uint32_t seed = 1;
    bool simplify = true;  ///< shortcut the planner's path and move its switches

    /// along = poses, start = its first pose, goal = its last.
    void set_along(std::vector<Pose> poses);

    /// Throws vam::Error(InvalidInput) naming the field ("start.x", "goal.phi", "along",
    /// "along[2].y"): non-finite poses, a pose path of fewer than two poses, or one whose
    /// ends are not start and goal. Values only; whether the poses are valid is the
    /// planner's (or plan_along()'s) job.
    void validate() const;
};

/// Why `pose` cannot be a start or goal in `mode` (or in any mode when empty), in the
/// words of every planner's errors (whose field is `what`, e.g. "goal"): "the pose (x, y,
/// phi deg) is reachable but valid in no actuating mode: mode 1: kappa_F^-1 = ... <=
/// 0.15 (short by ...), psi = ... deg >= 75 deg (over by ... deg); mode 2: ...".
/// Empty when it can. Throws vam::Error for non-finite values or invalid settings.
/// (Also vam::planner::describe_endpoint_problem.)
std::string describe_endpoint_problem(const std::string& what, const Pose& pose,
                                      const std::optional<ActuatingMode>& mode,
                                      const PlanningSettings& settings);

/// The modes a start or goal may take: `mode` when given, else every mode valid there
/// under the planning thresholds. Throws vam::Error(InvalidInput) naming `what` with
/// describe_endpoint_problem()'s message when there is none.
ModeSet endpoint_modes(const std::string& what, const Pose& pose, const std::optional<ActuatingMode>& mode,
                       const PlanningSettings& settings);

}  // namespace vam
