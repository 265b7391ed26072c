#pragma once
// The dynamics state without the inertial terms, for the static torques (dynamics.cpp,
// static_torque_limit.cpp).

#include "vam/dynamics/dynamics.hpp"

namespace vam::detail {

/// compute_dynamics_state; with `inertial` false only the kinematic rows and grad V are
/// filled (data.body_mass and data.body_bias are left zero), enough for
/// mode_static_torques and no more, and each filled value is the one
/// compute_dynamics_state gives.
DynamicsStatus fill_dynamics_state(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                   const Eigen::Vector3d& twist, bool inertial);

}  // namespace vam::detail
