#include "vam/path/settings.hpp"

#include <cmath>
#include <string>

#include "vam/elastostatics/deflection_limit.hpp"
#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"

namespace vam {

double verification_step(double rho) {
    require_finite("rho", rho);
    if (!(rho > 0.0)) throw_invalid("rho", "must be positive");
    return 0.005 * rho / 2.887;  // docs/conventions.md section 5
}

void PlanningSettings::validate() const {
    index.validate();
    thresholds.validate();
    require_finite("settings.inv_kappa_margin", inv_kappa_margin);
    if (inv_kappa_margin < 0.0) throw_invalid("settings.inv_kappa_margin", "must not be negative");
    if (thresholds.min_inv_kappa + inv_kappa_margin >= 1.0)
        throw_invalid("settings.inv_kappa_margin", "leaves no kappa_F^-1 below 1 to plan in");
    require_finite("settings.torque_margin", torque_margin);
    if (!(torque_margin >= 0.0 && torque_margin < 1.0)) throw_invalid("settings.torque_margin", "must lie in [0, 1)");
    require_finite("settings.psi_margin_deg", psi_margin_deg);
    if (psi_margin_deg < 0.0) throw_invalid("settings.psi_margin_deg", "must not be negative");
    if (psi_margin_deg >= thresholds.max_psi_deg)
        throw_invalid("settings.psi_margin_deg", "must be below the psi threshold");
    require_finite("settings.switch_cost", switch_cost);
    if (switch_cost < 0.0) throw_invalid("settings.switch_cost", "must not be negative");
    require_finite("settings.check_step", check_step);
    if (!(check_step > 0.0)) throw_invalid("settings.check_step", "must be positive");
    // The step sets the work of every motion check (samples = length / step): below
    // 1e-4 of the platform's characteristic length a check costs thousands of times the
    // default's (0.01, about 0.0035 of it for the paper's platform), and above the length
    // itself it samples nothing between the ends.
    const double rho = mechanism.characteristic_length();
    if (check_step < 1e-4 * rho || check_step > rho) {
        throw_invalid("settings.check_step", "must lie in [1e-4, 1] times the platform's characteristic length " +
                                                 number_text(rho) + ", got " + number_text(check_step));
    }
    if (scene) scene->validate("settings.scene");
    if (modes.empty()) throw_invalid("settings.modes", "allows no actuating mode");
    require_finite("settings.deflection_margin", deflection_margin);
    if (!(deflection_margin >= 0.0 && deflection_margin < 1.0))
        throw_invalid("settings.deflection_margin", "must lie in [0, 1)");
    if (process_wrench) {
        for (int i = 0; i < 3; ++i)
            require_finite("settings.process_wrench[" + std::to_string(i) + "]", (*process_wrench)[i]);
        if (!mechanism.geometry().elastostatics)
            throw_invalid("settings.process_wrench", "needs an elastostatics object in the geometry (docs/elastostatics.md)");
    }
    if (max_deflection) {
        require_finite("settings.max_deflection", *max_deflection);
        if (!(*max_deflection > 0.0)) throw_invalid("settings.max_deflection", "must be > 0");
        if (!process_wrench) throw_invalid("settings.max_deflection", "needs settings.process_wrench, the load it bounds");
    }
    if (payload_wrench) {
        for (int i = 0; i < 3; ++i)
            require_finite("settings.payload_wrench[" + std::to_string(i) + "]", (*payload_wrench)[i]);
    }
}

Thresholds PlanningSettings::planning_thresholds() const {
    return thresholds.tightened(inv_kappa_margin, psi_margin_deg);
}

std::shared_ptr<const DeflectionLimit> PlanningSettings::deflection_limit(double fraction) const {
    if (!max_deflection) return nullptr;
    if (!process_wrench) throw_invalid("settings.max_deflection", "needs settings.process_wrench, the load it bounds");
    if (!mechanism.geometry().elastostatics)
        throw_invalid("settings.process_wrench", "needs an elastostatics object in the geometry (docs/elastostatics.md)");
    const ElastostaticModel model(mechanism);
    return std::make_shared<const DeflectionLimit>(model, *process_wrench,
                                                   *max_deflection * model.length_unit() * fraction);
}

ModeEvaluator PlanningSettings::with_criteria(ModeEvaluator evaluator, bool planning) const {
    if (auto limit = deflection_limit(planning ? 1.0 - deflection_margin : 1.0))
        return evaluator.with_criterion(std::move(limit));
    return evaluator;
}

ModeEvaluator PlanningSettings::exact_evaluator() const {
    return with_criteria(ModeEvaluator(mechanism, index, thresholds, scene, wrench()).restricted_to(modes), false);
}

ModeEvaluator PlanningSettings::planning_evaluator() const {
    return with_criteria(ModeEvaluator(mechanism, index, planning_thresholds(), scene, wrench(), 1.0 - torque_margin)
                             .restricted_to(modes),
                         true);
}

}  // namespace vam
