#include "vam/planner/objective.hpp"

#include <algorithm>
#include <cmath>

#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"

namespace ob = ompl::base;

namespace vam::planner {

PathCostObjective::PathCostObjective(const ob::SpaceInformationPtr& si, double switch_cost)
    : ob::OptimizationObjective(si), switch_cost_(switch_cost) {
    if (!si || !dynamic_cast<const ModeStateSpace*>(si->getStateSpace().get()))
        throw_invalid("si", "needs a SpaceInformation on a ModeStateSpace");
    require_finite("switch_cost", switch_cost);
    if (switch_cost < 0.0) throw_invalid("switch_cost", "must not be negative");
    description_ = "length + switch cost (docs/conventions.md section 5)";
    setCostToGoHeuristic(&ob::goalRegionCostToGo);
}

ob::Cost PathCostObjective::stateCost(const ob::State*) const { return identityCost(); }

ob::Cost PathCostObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
    if (ModeStateSpace::mode(s1) != ModeStateSpace::mode(s2))
        return ob::Cost(si_->distance(s1, s2) + switch_cost_);
    return ob::Cost(motion_length_cost(s1, s2));
}

ob::Cost PathCostObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
    const double sw = ModeStateSpace::mode(s1) != ModeStateSpace::mode(s2) ? switch_cost_ : 0.0;
    return ob::Cost(si_->distance(s1, s2) + sw);
}

double PathCostObjective::motion_length_cost(const ob::State* s1, const ob::State* s2) const {
    return si_->distance(s1, s2);
}

ClearanceCostObjective::ClearanceCostObjective(const ob::SpaceInformationPtr& si, double switch_cost,
                                               double weight, double floor)
    : PathCostObjective(si, switch_cost), weight_(weight), floor_(floor) {
    require_finite("clearance.weight", weight);
    if (weight < 0.0) throw_invalid("clearance.weight", "must not be negative");
    require_finite("clearance.floor", floor);
    if (!(floor > 0.0 && floor <= 1.0)) throw_invalid("clearance.floor", "must be in (0, 1]");
    if (!si->getStateValidityChecker()) throw_invalid("si", "needs a state validity checker for clearance");
    description_ = "length weighted by 1 + w / clearance, + switch cost";
}

double ClearanceCostObjective::inverse_clearance(const ob::State* s) const {
    return 1.0 / std::max(floor_, si_->getStateValidityChecker()->clearance(s));
}

double ClearanceCostObjective::motion_length_cost(const ob::State* s1, const ob::State* s2) const {
    const double d = si_->distance(s1, s2);
    if (d == 0.0) return 0.0;
    return d * (1.0 + weight_ * 0.5 * (inverse_clearance(s1) + inverse_clearance(s2)));
}

ob::Cost ClearanceCostObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
    // Clearance never exceeds 1, so every motion costs at least (1 + weight) d; switches
    // are at least switch_cost.
    const double sw = ModeStateSpace::mode(s1) != ModeStateSpace::mode(s2) ? switch_cost() : 0.0;
    return ob::Cost((1.0 + weight_) * si_->distance(s1, s2) + sw);
}

const std::vector<std::string>& objective_names() {
    static const std::vector<std::string> names{"length", "clearance", "duration"};
    return names;
}

Objective parse_objective(const std::string& name) {
    if (name == "length") return Objective::Length;
    if (name == "clearance") return Objective::Clearance;
    if (name == "duration") return Objective::Duration;
    throw_invalid("objective", "unknown objective \"" + name + "\"; known: length, clearance, duration");
}

const std::string& to_string(Objective objective) {
    return objective_names()[objective == Objective::Length ? 0 : objective == Objective::Clearance ? 1 : 2];
}

ob::OptimizationObjectivePtr make_objective(Objective objective, const ob::SpaceInformationPtr& si,
                                            double switch_cost) {
    if (objective == Objective::Length) return std::make_shared<PathCostObjective>(si, switch_cost);
    return std::make_shared<ClearanceCostObjective>(si, switch_cost);
}

}  // namespace vam::planner
