#include "vam/trajectory/torque_constraint.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "vam/base/error.hpp"
#include "vam/kinematics/pose_text.hpp"

namespace vam {
namespace {

std::string where(const Pose& p, ActuatingMode mode) {
    return pose_text(p) + " in mode " + std::to_string(mode.number());
}

[[noreturn]] void throw_no_torques(const Pose& pose, ActuatingMode mode) {
    throw Error(Error::Kind::InvalidInput, "path",
                "its torques do not exist at " + where(pose, mode) + " (a singularity or an unreachable pose)");
}

// The torques of the curve's mode at the state `data` holds, as inverse_dynamics gives them.
Eigen::Vector3d mode_torque(const DynamicsModel& model, const DynamicsData& data, const Pose& pose, ActuatingMode mode,
                            const Eigen::Vector3d& accel, const Eigen::Vector3d& wrench) {
    const ModeTorques t = mode_inverse_dynamics(model, data, mode, accel, wrench);
    if (!t.valid()) throw_no_torques(pose, mode);
    return t.torque;
}

}  // namespace

TorqueCoefficients torque_coefficients(const DynamicsModel& model, const SmoothCurve& curve, double s,
                                       const Eigen::Vector3d& wrench) {
    const Pose pose = curve.pose(s);
    Eigen::Vector3d d1, d2;
    curve.derivatives(s, d1, d2);
    const Eigen::Vector3d si(model.length_unit(), model.length_unit(), 1.0);  // geometry units -> metres
    d1 = d1.cwiseProduct(si);
    d2 = d2.cwiseProduct(si);
    DynamicsData data;
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const ActuatingMode mode = curve.mode();
    TorqueCoefficients k;
    // c: at rest; a: unit sddot (xddot = x'); b: unit sdot (xdot = x', xddot = x''). The
    // state at rest serves c and a, the same state set to xdot = x' serves b (only its
    // twist's terms computed again); only the curve's mode is solved for.
    if (compute_dynamics_state(model, data, pose, zero) != DynamicsStatus::Ok) throw_no_torques(pose, mode);
    k.c = mode_torque(model, data, pose, mode, zero, wrench);
    k.a = mode_torque(model, data, pose, mode, d1, wrench) - k.c;
    update_dynamics_twist(model, data, d1);
    k.b = mode_torque(model, data, pose, mode, d2, wrench) - k.c;
    return k;
}

JointTorqueConstraint::JointTorqueConstraint(std::shared_ptr<const DynamicsModel> model, const SmoothCurve& curve,
                                             const Eigen::Vector3d& limit, double fraction,
                                             const Eigen::Vector3d& wrench)
    : model_(std::move(model)), curve_(&curve), limit_(limit), fraction_(fraction), wrench_(wrench) {}

void JointTorqueConstraint::rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const {
    const TorqueCoefficients k = torque_coefficients(*model_, *curve_, point.s, wrench_);
    for (int i = 0; i < 3; ++i) {
        if (!(std::abs(k.c[i]) < limit_[i])) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "actuator %d needs %.9g N m at rest, beyond its limit %.9g N m", i + 1,
                          k.c[i], limit_[i]);
            throw Error(Error::Kind::InvalidInput, "path",
                        "is not slow-feasible at " + where(curve_->pose(point.s), curve_->mode()) + ": " + buf);
        }
        out.push_back(ConstraintRow{k.a[i], k.b[i], -fraction_ * (limit_[i] + k.c[i]), fraction_ * (limit_[i] - k.c[i])});
    }
}

}  // namespace vam
