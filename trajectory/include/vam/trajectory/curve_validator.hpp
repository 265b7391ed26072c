#pragma once
// The one place that decides whether a smoothed trajectory curve is valid (docs/conventions.md section 8):
// every check of the curve, while choosing corner blends and in the final re-check of the
// whole curve, goes through a CurveValidator built by make_curve_validator().

#include <optional>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"

namespace vam {

/// Validity of curve samples in one actuating mode. A curve is accepted when its samples,
/// spaced at most step() apart in the path metric (the re-check step of docs/conventions.md section 5),
/// pass pose_valid() at the first one and step_valid() from each to the next.
///
/// Thresholds: the exact ones of docs/conventions.md section 3 tightened by a tenth of the planning
/// margins (PlanningSettings::inv_kappa_margin, psi_margin_deg). A corner blend cuts the
/// inside of a corner, where a shortcut path runs close to the invalid set: the planning
/// margins themselves would leave almost no room to blend there, while the exact
/// thresholds would let a blend graze them and an output sample between two checked
/// samples fall below them. A tenth of the margin is ~50 times what sampling at the check
/// step was measured to use (settings.hpp), so every sample anyone takes of the curve is
/// valid under the exact thresholds.
class CurveValidator {
public:
    CurveValidator(const PlanningSettings& settings, const Thresholds& curve_thresholds);

    /// The pose is valid in `mode` under the curve thresholds, feasibility included
    /// (joint limits and scene, docs/conventions.md section 7).
    bool pose_valid(const Pose& pose, ActuatingMode mode) const;
    /// `b` is valid in `mode`, the chord from `a` to `b` is certified feasible
    /// (Feasibility::check_motion), and no singularity lies between them: the signs of
    /// det A and of every B_ii are those at `a` (the re-check's sign test, verify.hpp; a
    /// change means a thin invalid band was crossed between the samples). `a` and `b` are
    /// at most step() apart.
    bool step_valid(const Pose& a, const Pose& b, ActuatingMode mode) const;
    /// The pose is valid in `mode` under the exact thresholds: the final check of every
    /// output sample (which must never fail after the curve checks above).
    bool exactly_valid(const Pose& pose, ActuatingMode mode) const;
    /// The indices in `mode` (for the extremes plan.json reports).
    ModeIndices indices(const Pose& pose, ActuatingMode mode) const;
    /// Why a pose that fails pose_valid() fails it in `mode`, for messages: the static
    /// torques over the actuators' limit, or the indices against the curve thresholds;
    /// empty when neither says (a joint limit, the scene, or a singularity between samples).
    std::string why_invalid(const Pose& pose, ActuatingMode mode) const;
    /// Smallest distance between bodies and obstacles (or two bodies) at the pose, when a
    /// scene is configured (docs/conventions.md section 7); empty without one.
    std::optional<double> min_distance(const Pose& pose) const;

    double step() const noexcept { return step_; }
    double rho() const noexcept { return rho_; }
    const Mechanism& mechanism() const noexcept { return evaluator_.mechanism(); }

private:
    ModeEvaluator evaluator_;
    ModeEvaluator exact_;
    double rho_;
    double step_;
};

/// The validator of a planning query's smoothed curves: the settings' mechanism and index,
/// the curve thresholds described above, step = verification_step(rho). Validates the
/// settings (throws vam::Error naming the field).
CurveValidator make_curve_validator(const PlanningSettings& settings);

}  // namespace vam
