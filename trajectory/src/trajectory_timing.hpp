#pragma once
// The joint path of a smoothed curve and its sampled joint rates (trajectory.hpp describes
// the timing scheme; curve_timing.hpp times a curve).

#include <array>
#include <vector>

#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::detail {

/// The actuated joints of `mode` at `pose`; throws vam::Error(InvalidInput) when the pose
/// is unreachable.
std::array<double, 3> actuated_at(const Mechanism& mechanism, const Pose& pose, ActuatingMode mode);

/// q' and q'' of the curve's actuated joints on the time-scaling grid: every piece gets at
/// least 32 points, the spacing is at most options.grid_step, the curve at least
/// options.grid_per_motion points. q' = K du/ds (Eq. 8); q'' = dK/ds du/ds + K d^2u/ds^2 with
/// dK/ds by central differences along the curve. Throws vam::Error(InvalidInput) at a
/// serial singularity.
std::vector<PathGridPoint> joint_path_grid(const Mechanism& mechanism, const SmoothCurve& curve,
                                           const TrajectoryOptions& options);

/// The rate limits of each actuated joint (index 0-2), rad/s, rad/s^2, rad/s^3.
struct JointRateLimits {
    Eigen::Vector3d velocity, acceleration, jerk;
};
/// The limits in force of `options` (TrajectoryOptions::velocity_limits_deg_s(), ...) times
/// `factor`, in radians.
JointRateLimits joint_rate_limits(const TrajectoryOptions& options, double factor);

/// Largest finite differences of the actuated joints at step h over the whole timed curve
/// (rest before and after included): velocity, acceleration and jerk, rad/s^k, the
/// largest over the joints. With limits given, also the largest ratio over the samples and
/// joints, max(v_i / vmax_i, sqrt(a_i / amax_i), cbrt(j_i / jmax_i)), and, with `where`,
/// where (the path parameter s) and by how much the samples exceed them (ratio > 1).
struct SampledPeaks {
    double velocity = 0.0, acceleration = 0.0, jerk = 0.0;
    double ratio = 0.0;                           ///< with limits: the largest ratio to them
    std::vector<std::pair<double, double>> over;  ///< (s, ratio)
};
SampledPeaks sampled_peaks(const Mechanism& mechanism, const SmoothCurve& curve, const TimeScaling& scaling,
                           double h, const JointRateLimits* limits = nullptr, bool where = true);

}  // namespace vam::detail
