#pragma once
// OMPL validity checking for the mode-switching problem (docs/conventions.md section 5): a state is
// valid when its pose is valid in its mode; a motion keeps its mode and is valid at
// every sample; a switch changes the mode at a bit-identical pose valid in both modes.

#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"

namespace vam::planner {

/// Scale-free margin of a mode's indices to the thresholds:
/// min((inv_kappa - min) / (1 - min), (cos_psi - cos max) / (1 - cos max)).
/// Each term is 1 at the ideal value (isotropic; psi = 0) and 0 on its threshold, so the
/// margin is > 0 exactly when both thresholds hold strictly (the validity rule of
/// docs/conventions.md section 3 for a reachable pose; an unreachable pose gives a negative margin).
double threshold_margin(const ModeIndices& indices, const Thresholds& thresholds);

/// Valid when the pose is valid in the state's mode under the evaluator's thresholds
/// (make_space_information passes the tightened planning thresholds).
class ModeValidityChecker : public ompl::base::StateValidityChecker {
public:
    ModeValidityChecker(ompl::base::SpaceInformation* si, std::shared_ptr<const ModeEvaluator> evaluator);

    bool isValid(const ompl::base::State* state) const override;
    bool isValid(const ompl::base::State* state, double& dist) const override;
    /// threshold_margin() of the state's mode at its pose, under the evaluator's
    /// thresholds; with a scene, the smaller of that and obstacle_margin().
    double clearance(const ompl::base::State* state) const override;
    /// (smallest body distance - scene clearance) / rho: scale-free like the threshold
    /// margin, 0 on contact; +infinity without a scene.
    double obstacle_margin(const Pose& pose) const;

    const ModeEvaluator& evaluator() const noexcept { return *evaluator_; }

private:
    std::shared_ptr<const ModeEvaluator> evaluator_;
};

/// Motions and switches as in docs/conventions.md section 5. Same mode: the pose path of
/// ModeStateSpace::interpolate sampled uniformly with both ends, at a step <= `step`
/// in the path metric, every sample valid. Different modes: valid only when the two
/// poses are bit-identical and valid in their modes; any pose change is invalid.
class ModeMotionValidator : public ompl::base::MotionValidator {
public:
    /// Throws vam::Error unless step is positive and finite.
    ModeMotionValidator(ompl::base::SpaceInformation* si, std::shared_ptr<const ModeEvaluator> evaluator,
                        double step);

    bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
    /// On failure, lastValid.second is the fraction of the last valid sample and, when
    /// lastValid.first is not null, it receives that state (s1 itself, fraction 0, when
    /// s1 is invalid or the motion is an invalid switch).
    bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                     std::pair<ompl::base::State*, double>& lastValid) const override;

    double step() const noexcept { return step_; }

private:
    std::shared_ptr<const ModeEvaluator> evaluator_;
    double rho_;
    double step_;
};

/// A ready SpaceInformation: ModeStateSpace, ModeValidityChecker and ModeMotionValidator
/// sharing one evaluator with settings.planning_thresholds(), checking resolution
/// matched to settings.check_step, setup() called. Validates the settings.
ompl::base::SpaceInformationPtr make_space_information(const PlanningSettings& settings);

}  // namespace vam::planner
