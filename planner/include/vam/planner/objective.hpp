#pragma once
// Optimisation objectives on ModeStateSpace (docs/conventions.md section 5): cost = length +
// switch_cost x switches, and a variant that also keeps away from the thresholds.

#include <string>
#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

#include "vam/planner/objective_kind.hpp"

namespace vam::planner {

/// motionCost: the path-metric length of a same-mode motion; switch_cost for a switch
/// (a mode change at an identical pose, whose length is 0; a mode change with a pose
/// change, which the motion validator rejects anyway, costs its length plus the switch).
/// stateCost is 0, so a path's cost is length + switch_cost x switches.
/// motionCostHeuristic (distance, plus switch_cost when the modes differ) is a lower
/// bound of any path between two states; the cost-to-go heuristic is OMPL's
/// goalRegionCostToGo (distance to the goal in the same metric), for informed planners.
class PathCostObjective : public ompl::base::OptimizationObjective {
public:
    /// Throws vam::Error unless si's space is a ModeStateSpace and switch_cost >= 0.
    PathCostObjective(const ompl::base::SpaceInformationPtr& si, double switch_cost);

    ompl::base::Cost stateCost(const ompl::base::State* s) const override;
    ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
    ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override;

    double switch_cost() const noexcept { return switch_cost_; }

protected:
    /// Length part of motionCost for a same-mode motion; overridden by subclasses.
    virtual double motion_length_cost(const ompl::base::State* s1, const ompl::base::State* s2) const;

private:
    double switch_cost_;
};

/// Length weighted by closeness to the thresholds: a motion costs
/// d x (1 + weight x (1/c1 + 1/c2)/2), c_i = max(clearance at each end, floor), the
/// clearance being ModeValidityChecker::clearance (1 at the ideal indices, 0 on the
/// planning thresholds); switches cost switch_cost. The trapezoid rule of OMPL's
/// StateCostIntegralObjective with a state cost of 1 + weight / clearance: it prefers
/// paths that stay well inside kappa_F^-1 and psi at the price of some length.
/// (For a pure bottleneck objective use OMPL's MaximizeMinClearanceObjective, which
/// works unchanged on this space.)
class ClearanceCostObjective : public PathCostObjective {
public:
    /// weight >= 0, floor in (0, 1]; throws vam::Error naming the field.
    ClearanceCostObjective(const ompl::base::SpaceInformationPtr& si, double switch_cost, double weight = 0.1,
                           double floor = 0.01);
    ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override;

protected:
    double motion_length_cost(const ompl::base::State* s1, const ompl::base::State* s2) const override;

private:
    double inverse_clearance(const ompl::base::State* s) const;
    double weight_;
    double floor_;
};

/// PathCostObjective for Length, ClearanceCostObjective (with its defaults) for Clearance.
ompl::base::OptimizationObjectivePtr make_objective(Objective objective, const ompl::base::SpaceInformationPtr& si,
                                                    double switch_cost);

}  // namespace vam::planner
