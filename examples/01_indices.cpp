// Example 1: the kinetostatic indices of the paper's mechanism at one pose, in every
// actuating mode, and which modes are valid (kappa_F^-1 > 0.15 and psi < 75 degrees).
#include <cstdio>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/jacobian.hpp"

int main() {
    const vam::Mechanism mechanism;  // the paper's dimensions, working mode (+,+,+)
    const vam::ModeEvaluator evaluator(mechanism);
    const vam::Pose pose{5.0, 2.0, vam::deg_to_rad(17.5)};

    vam::PoseEvaluation e;
    evaluator.evaluate(pose, e);
    if (!e.reachable) return 1;
    std::printf("mode  active joints             inv_kappa  psi_deg  valid\n");
    for (vam::ActuatingMode mode : vam::all_actuating_modes()) {
        const vam::ModeIndices& m = e.modes[mode.number() - 1];
        std::printf("%4d  %-24s  %9.4f  %7.2f  %s\n", mode.number(), mode.active_joints().c_str(), m.inv_kappa,
                    m.psi_deg(), m.valid ? "yes" : "no");
    }
    std::printf("valid modes: %s\n", e.valid.str().c_str());

    // The Jacobians themselves, for mode 1.
    vam::Posture posture;
    vam::inverse_kinematics(mechanism, pose, posture);
    const auto k = vam::actuated_rates_jacobian(mechanism, posture, vam::ActuatingMode::from_number(1));
    if (!k) return 1;
    std::printf("K = B^-1 A (mode 1), first row: %.4f %.4f %.4f\n", (*k)(0, 0), (*k)(0, 1), (*k)(0, 2));
    return 0;
}
