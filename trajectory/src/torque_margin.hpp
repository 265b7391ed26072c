#pragma once
// The torque limit between the grid points of a torque-limited timing (docs/dynamics.md,
// "Torque-limited timing"): TOPP-RA keeps |tau_i| <= limit_i at its grid points only.

#include <Eigen/Core>

#include "vam/kinematics/dynamics.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::detail {

/// `scaling` (a rest-to-rest profile of `curve`, neither averaged nor dilated) with time
/// dilated uniformly just enough that the torques evaluated every `h` seconds, and at the
/// output's samples (every `period` seconds of a clock at which the piece starts at
/// `start`; none for a period of 0), are within `limit` (N m, per actuator of the curve's
/// mode) with the wrench `wrench`; `scaling` itself where they already are. A sample whose static torque is not within the limit
/// is left to the validity checks (no dilation changes it). Throws vam::Error(Internal) if
/// a bounded number of dilations does not suffice.
TimeScaling within_torque_limit(const DynamicsModel& model, const SmoothCurve& curve, const TimeScaling& scaling,
                                const Eigen::Vector3d& limit, const Eigen::Vector3d& wrench, double h,
                                double start = 0.0, double period = 0.0);

/// The same for the timing of `curve` by time_curve() under `options`, the piece starting
/// at `start` of the trajectory's time: with the geometry's max_torque and no jerk limit,
/// the torques are evaluated at each output sample (options.dt) and three times between
/// (at least every millisecond) with the payload `wrench`; otherwise `scaling` is
/// returned unchanged (without a limit there is nothing to keep; with a jerk limit the
/// averaged profile is already dilated until its sampled torques are within the limit).
TimeScaling within_torque_limit(const Mechanism& mechanism, const SmoothCurve& curve, const TimeScaling& scaling,
                                const TrajectoryOptions& options, const Eigen::Vector3d& wrench, double start);

}  // namespace vam::detail
