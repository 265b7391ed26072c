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

Eigen::Vector3d mode_torque(const DynamicsModel& model, DynamicsData& data, const Pose& pose, ActuatingMode mode,
                            const Eigen::Vector3d& twist, const Eigen::Vector3d& accel, const Eigen::Vector3d& wrench) {
    const ModeTorques& t = inverse_dynamics(model, data, pose, twist, accel, wrench)[mode.number() - 1];
    if (!t.valid())
        throw Error(Error::Kind::InvalidInput, "path",
                    "its torques do not exist at " + where(pose, mode) + " (a singularity or an unreachable pose)");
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
    TorqueCoefficients k;
    // c: at rest; a: unit sddot (xddot = x'); b: unit sdot (xdot = x', xddot = x'').
    k.c = mode_torque(model, data, pose, curve.mode(), zero, zero, wrench);
    k.a = mode_torque(model, data, pose, curve.mode(), zero, d1, wrench) - k.c;
    k.b = mode_torque(model, data, pose, curve.mode(), d1, d2, wrench) - k.c;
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
