#include "vam/planner/validity.hpp"

#include <cmath>
#include <limits>

#include "vam/path/motion_check.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"

namespace ob = ompl::base;

namespace vam::planner {

double threshold_margin(const ModeIndices& indices, const Thresholds& thresholds) {
    const double k_min = thresholds.min_inv_kappa;
    const double c_min = std::cos(deg_to_rad(thresholds.max_psi_deg));
    const double k = (indices.inv_kappa - k_min) / (1.0 - k_min);
    // max_psi_deg = 90 makes c_min ~ 0 and the scale 1; psi = 0 gives cos 1.
    const double c = (indices.cos_psi - c_min) / (1.0 - c_min);
    return std::min(k, c);
}

ModeValidityChecker::ModeValidityChecker(ob::SpaceInformation* si, std::shared_ptr<const ModeEvaluator> evaluator)
    : ob::StateValidityChecker(si), evaluator_(std::move(evaluator)) {
    if (!evaluator_) throw_invalid("evaluator", "must not be null");
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool ModeValidityChecker::isValid(const ob::State* state) const {
    return evaluator_->is_valid(ModeStateSpace::pose(state), ModeStateSpace::mode(state));
}

bool ModeValidityChecker::isValid(const ob::State* state, double& dist) const {
    const ModeIndices m = evaluator_->evaluate(ModeStateSpace::pose(state), ModeStateSpace::mode(state));
    dist = std::min(threshold_margin(m, evaluator_->thresholds()), obstacle_margin(ModeStateSpace::pose(state)));
    return m.valid;
}

double ModeValidityChecker::clearance(const ob::State* state) const {
    const Pose pose = ModeStateSpace::pose(state);
    return std::min(threshold_margin(evaluator_->evaluate(pose, ModeStateSpace::mode(state)), evaluator_->thresholds()),
                    obstacle_margin(pose));
}

double ModeValidityChecker::obstacle_margin(const Pose& pose) const {
    const Feasibility* f = evaluator_->feasibility();
    if (!f || !f->scene()) return std::numeric_limits<double>::infinity();
    const FeasibilityReport r = f->check(pose);
    return (r.distance - f->scene()->clearance) / evaluator_->mechanism().characteristic_length();
}

ModeMotionValidator::ModeMotionValidator(ob::SpaceInformation* si, std::shared_ptr<const ModeEvaluator> evaluator,
                                         double step)
    : ob::MotionValidator(si), evaluator_(std::move(evaluator)), step_(step) {
    if (!evaluator_) throw_invalid("evaluator", "must not be null");
    require_finite("step", step);
    if (!(step > 0.0)) throw_invalid("step", "must be positive");
    rho_ = evaluator_->mechanism().characteristic_length();
}

bool ModeMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
    const Pose a = ModeStateSpace::pose(s1), b = ModeStateSpace::pose(s2);
    const ActuatingMode ma = ModeStateSpace::mode(s1), mb = ModeStateSpace::mode(s2);
    bool ok;
    if (ma != mb)  // a switch: at rest, valid on both sides (docs/conventions.md section 5)
        ok = motion::same_pose(a, b) && evaluator_->is_valid(a, ma) && evaluator_->is_valid(b, mb);
    else
        ok = motion::motion_valid(*evaluator_, a, b, ma, rho_, step_);
    if (ok)
        ++valid_;
    else
        ++invalid_;
    return ok;
}

bool ModeMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& lastValid) const {
    const Pose a = ModeStateSpace::pose(s1), b = ModeStateSpace::pose(s2);
    const ActuatingMode ma = ModeStateSpace::mode(s1), mb = ModeStateSpace::mode(s2);
    double t;
    if (ma != mb) {
        const bool ok = motion::same_pose(a, b) && evaluator_->is_valid(a, ma) && evaluator_->is_valid(b, mb);
        t = ok ? 1.0 : 0.0;
    } else {
        // -1 (s1 invalid) is reported as fraction 0 at s1, as OMPL's validators do.
        t = std::max(0.0, motion::last_valid_fraction(*evaluator_, a, b, ma, rho_, step_));
    }
    if (t >= 1.0) {
        ++valid_;
        return true;
    }
    lastValid.second = t;
    if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, lastValid.first);
    ++invalid_;
    return false;
}

ob::SpaceInformationPtr make_space_information(const PlanningSettings& settings) {
    settings.validate();
    auto space = std::make_shared<ModeStateSpace>(settings.mechanism);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto evaluator =
        std::make_shared<const ModeEvaluator>(settings.planning_evaluator());
    si->setStateValidityChecker(std::make_shared<ModeValidityChecker>(si.get(), evaluator));
    si->setMotionValidator(std::make_shared<ModeMotionValidator>(si.get(), evaluator, settings.check_step));
    // Keeps validSegmentCount() (used by OMPL's path interpolation and some planners)
    // at the validator's resolution.
    si->setStateValidityCheckingResolution(
        std::min(1.0, settings.check_step / space->getMaximumExtent()));
    si->setup();
    return si;
}

}  // namespace vam::planner
