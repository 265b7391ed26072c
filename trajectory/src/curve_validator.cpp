#include "vam/trajectory/curve_validator.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "vam/path/motion_check.hpp"

namespace vam {
namespace {

/// The share of the planning margins a smoothed curve keeps (see the class comment).
constexpr double kCurveMarginFraction = 0.1;

}  // namespace

CurveValidator::CurveValidator(const PlanningSettings& settings, const Thresholds& curve_thresholds)
    // The static torques count with the payload wrench, as in the exact check (a curve
    // checked without it could be valid here and fail there), at the full limit: the
    // timing's own slow-feasibility check names a pose over it. The deflection bound
    // likewise, at the bound itself.
    : evaluator_(settings.with_criteria(
          ModeEvaluator(settings.mechanism, settings.index, curve_thresholds, settings.scene, settings.wrench()), false)),
      exact_(settings.exact_evaluator()),
      rho_(settings.mechanism.characteristic_length()),
      step_(verification_step(rho_)) {}

std::string CurveValidator::why_invalid(const Pose& pose, ActuatingMode mode) const {
    char text[160];
    if (const StaticTorqueLimit* limit = evaluator_.torque_limit()) {
        const double ratio = limit->ratios(pose)[static_cast<std::size_t>(mode.number() - 1)];
        if (!limit->passes(ratio)) {
            std::snprintf(text, sizeof text, "its static torques reach %.4g times the actuators' limit (max |tau_i| / limit)",
                          ratio);
            return text;
        }
    }
    for (const auto& criterion : evaluator_.criteria()) {  // the others: the deflection bound
        if (criterion.get() == evaluator_.torque_limit()) continue;
        std::string why = criterion->why_fails(pose, mode);
        if (!why.empty()) return why;
    }
    const ModeIndices m = evaluator_.evaluate(pose, mode);
    const Thresholds& t = evaluator_.thresholds();
    if (!(m.inv_kappa > t.min_inv_kappa) || !(m.psi_deg() < t.max_psi_deg)) {
        std::snprintf(text, sizeof text, "kappa_F^-1 = %.4g, psi = %.4g deg against %.4g and %.4g deg", m.inv_kappa,
                      m.psi_deg(), t.min_inv_kappa, t.max_psi_deg);
        return text;
    }
    return {};
}

bool CurveValidator::pose_valid(const Pose& pose, ActuatingMode mode) const {
    return evaluator_.is_valid(pose, mode);
}

bool CurveValidator::step_valid(const Pose& a, const Pose& b, ActuatingMode mode) const {
    if (!evaluator_.is_valid(b, mode)) return false;
    // Joint limits and scene: the conservative certificate of the chord a -> b
    // (docs/conventions.md section 7: no body can touch anything between the two samples). Between two
    // samples at most step() apart the curve stays within step^2 / (8 R) of the chord
    // (R its smallest radius of curvature), a few 1e-5 for the blends, far inside the
    // certificate's slack at every check.
    if (const Feasibility* f = evaluator_.feasibility()) {
        if (!f->check_motion(a, b).feasible) return false;
    }
    ModeSet only;
    only.insert(mode);
    std::array<std::uint8_t, 8> sa{}, sb{};
    const Mechanism& m = evaluator_.mechanism();
    if (!motion::singularity_signs(m, a, only, sa) || !motion::singularity_signs(m, b, only, sb)) return false;
    return sa[mode.number() - 1] == sb[mode.number() - 1];
}

bool CurveValidator::exactly_valid(const Pose& pose, ActuatingMode mode) const {
    return exact_.is_valid(pose, mode);
}

ModeIndices CurveValidator::indices(const Pose& pose, ActuatingMode mode) const {
    return evaluator_.evaluate(pose, mode);
}

std::optional<double> CurveValidator::min_distance(const Pose& pose) const {
    const Feasibility* f = exact_.feasibility();
    if (f == nullptr || f->scene() == nullptr) return std::nullopt;
    return f->check(pose).distance;
}

CurveValidator make_curve_validator(const PlanningSettings& settings) {
    settings.validate();
    return CurveValidator(settings, settings.thresholds.tightened(kCurveMarginFraction * settings.inv_kappa_margin,
                                                                  kCurveMarginFraction * settings.psi_margin_deg));
}

}  // namespace vam
