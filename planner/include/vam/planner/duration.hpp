#pragma once
// The duration objective's pieces (docs/planner.md, "Plans chosen by duration"): a cheap
// lower bound of a path's timed duration, the search cost OMPL's planners use for it,
// and the switch costs of the length-objective candidates it always times.

#include <array>
#include <memory>
#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

#include "vam/dynamics/dynamics.hpp"
#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::planner {

/// The switch costs at which the duration objective also plans by length (each path
/// under the default schedule and under the schedule by time): 0.1, 1, 3, 10.
const std::vector<double>& duration_sweep_switch_costs();

/// The coarse timing of the duration objective's first plan under a wall-clock cap
/// (docs/planner.md, "Plans chosen by duration"): `timing` on a grid of at least 0.05
/// spacing (grid_step) and at most 10 points a rest-to-rest piece (grid_per_motion), each
/// kept when the request's is already coarser. time_parameterize samples the timed
/// profile and dilates it until every limit holds (velocity, acceleration, jerk, torque),
/// whatever the grid, so this is a timing of the same smoothed curve within every
/// limit, a few times cheaper than the request's and slower than it by a few per cent
/// to some tens of per cent.
TrajectoryOptions duration_first_timing(const TrajectoryOptions& timing);

/// The shortest time a joint can travel `distance` (radians, >= 0) from rest to rest
/// under the speed limit `v` (rad/s) and acceleration limit `a` (rad/s^2): d/v + v/a
/// once it reaches full speed (d >= v^2/a), 2 sqrt(d/a) otherwise.
double rest_to_rest_time(double distance, double v, double a);

/// A lower bound of time_parameterize(settings, path, timing).duration: over the
/// path's same-mode runs (cut at its switches, where the trajectory stands still), the
/// largest rest-to-rest time of any actuated joint over its net travel along the run
/// (rest_to_rest_time at the full velocity and acceleration limits), plus one hold
/// (switch_duration_s) per switch. The timed trajectory passes exactly through every
/// switch pose and stops there, uses only limit_fraction of the limits, and also obeys
/// the jerk and torque limits and the blends' curvature, so it is never faster.
/// Throws vam::Error(InvalidInput) for an empty path or a pose that is not reachable.
double duration_lower_bound(const PlanningSettings& settings, const ModePath& path, const TrajectoryOptions& timing);

/// The search cost of the duration objective for OMPL's planners (and vamrm): a
/// same-mode motion costs the largest |dq_i| / v_max over its mode's actuated joints,
/// a switch its hold plus v_max / a_max (the stop before it and the start after it,
/// each half of a full-speed ramp). With `torque_share` and a torque limit (a dynamics
/// object with max_torque) a motion's cost is also divided by sqrt(1 - u), u the
/// larger, over its two ends, of the mode's static torque share max_i |tau_i| / limit_i
/// (1 - u floored at 0.05): what is left for accelerating shrinks as gravity takes the
/// motors' torque. A path's cost estimates its timed duration without
/// timing it; the planner then times its candidates exactly (docs/planner.md).
/// motionCostHeuristic: for a motion, the smallest joint-travel cost over every mode,
/// without the torque weighing (a lower bound of the motion's cost in any mode); for a
/// switch, its cost. The cost-to-go
/// heuristic is none (0), as there is no cheap bound from a pose to the goal that holds
/// in every mode.
class DurationBoundObjective : public ompl::base::OptimizationObjective {
public:
    /// Throws vam::Error unless si's space is a ModeStateSpace and `timing` is valid.
    DurationBoundObjective(const ompl::base::SpaceInformationPtr& si, const Mechanism& mechanism,
                           const TrajectoryOptions& timing, bool torque_share = false);

    ompl::base::Cost stateCost(const ompl::base::State* s) const override;
    ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
    ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override;

private:
    /// 1 / sqrt(1 - u) of the static torque share u in `mode` at `pose` (1 without a limit).
    double torque_factor(const Pose& pose, ActuatingMode mode) const;

    Mechanism mechanism_;
    std::array<double, 3> v_{};  ///< rad/s, each joint's velocity limit
    double hold_;  ///< s, with the stops around a switch
    std::shared_ptr<const DynamicsModel> dynamics_;  ///< with a torque limit only
    std::array<double, 3> max_torque_{};
    mutable DynamicsData data_;  ///< scratch of the static torques (one planner thread)
};

}  // namespace vam::planner
