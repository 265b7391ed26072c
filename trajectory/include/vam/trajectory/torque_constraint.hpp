#pragma once
// The actuator torque limit as a time-parameterisation constraint (docs/dynamics.md,
// "Torque-limited timing"). Along a curve x(s) in one mode, with xdot = x' sdot and
// xddot = x'' sdot^2 + x' sddot, the inverse dynamics tau = J^T (M xddot + c + grad V + w)
// is linear in sddot and in sdot^2 (c and the rotors' velocity terms are quadratic in
// xdot): tau = a(s) sddot + b(s) sdot^2 + c(s), each coefficient one inverse-dynamics
// evaluation.

#include <memory>

#include <Eigen/Core>

#include "vam/dynamics/dynamics.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"

namespace vam {

/// tau = a sddot + b sdot^2 + c at one point of a curve, per actuator of its mode, N m
/// (s in the curve's own parameter).
struct TorqueCoefficients {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
};

/// The coefficients at `s` of `curve` with the wrench w the platform delivers. Throws
/// vam::Error(InvalidInput) naming the pose and mode where the torques do not exist.
TorqueCoefficients torque_coefficients(const DynamicsModel& model, const SmoothCurve& curve, double s,
                                       const Eigen::Vector3d& wrench);

/// |tau_i| <= limit_i on the curve's three active actuators. The safety factor f of the
/// timing (TrajectoryOptions::limit_fraction) applies to what the static load leaves:
/// -f (limit + c) <= a sddot + b sdot^2 <= f (limit - c), so that a pose whose static
/// torques are within the limit (the validity criterion) stays slow-feasible. Where the
/// curve is not (|c_i| >= limit_i), rows() throws vam::Error(InvalidInput) naming the
/// pose, the mode and the actuator.
class JointTorqueConstraint : public PathConstraint {
public:
    JointTorqueConstraint(std::shared_ptr<const DynamicsModel> model, const SmoothCurve& curve,
                          const Eigen::Vector3d& limit, double fraction, const Eigen::Vector3d& wrench);
    void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const override;

private:
    std::shared_ptr<const DynamicsModel> model_;
    const SmoothCurve* curve_;  ///< outlives the constraint (one timing call)
    Eigen::Vector3d limit_;
    double fraction_;
    Eigen::Vector3d wrench_;
};

}  // namespace vam
