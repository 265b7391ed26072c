#pragma once
// The full torques of one trajectory sample (docs/dynamics.md).

#include <array>

#include <Eigen/Core>

#include "vam/dynamics/dynamics.hpp"

namespace vam::detail {

/// tau = J^T (M xddot + c + grad V + w) in `mode`, with the platform's velocity and
/// acceleration in geometry units (and radians) per second, converted to SI here.
/// Throws vam::Error(InvalidInput) naming the pose where the torques do not exist
/// (unreachable, serial or parallel singularity).
std::array<double, 3> sample_torques(const DynamicsModel& model, const Pose& pose, ActuatingMode mode,
                                     const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                                     const Eigen::Vector3d& wrench);
/// The same, with `data` as the scratch: it keeps the sample's state, from which
/// mode_static_torques gives the static torques at the pose.
std::array<double, 3> sample_torques(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                     ActuatingMode mode, const Eigen::Vector3d& velocity,
                                     const Eigen::Vector3d& acceleration, const Eigen::Vector3d& wrench);

}  // namespace vam::detail
