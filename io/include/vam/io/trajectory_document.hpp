#pragma once
// The documents made from a timed trajectory: the joint CSV and the summary in plan.json.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::io {

/// Columns t,x,y,phi_deg,mode,q1,q2,q3,alpha1,alpha2,alpha3,delta1,delta2,delta3 (angles in
/// degrees, unwrapped); motor1..3 (the parallelogram's absolute angle) under the
/// parallelogram drive; tau1..3 when the trajectory has torques (a payload wrench or a
/// dynamics object: Trajectory::has_torques()); then always the platform's velocity and acceleration
/// xd,yd,phid_deg_s,xdd,ydd,phidd_deg_s2 (geometry units, degrees).
std::string trajectory_csv(const Mechanism& mechanism, const vam::Trajectory& trajectory);

/// {"duration_s", "samples", "switch_events": [{"t_start_s", "t_end_s", "from_mode", "to_mode",
/// "clutch_changes", "x", "y", "phi_deg"}], "stops", "stop_events": [{"t_s", "x", "y",
/// "phi_deg", "mode", "reason"}], "blends", "min_inv_kappa", "max_psi_deg", "min_distance"
/// (with a scene), "peak_torque" (with a payload), "limits"}; with a dynamics object also
/// "max_abs_torque" (per actuator, N m) and "limits": {"max_torque"} (null without a limit).
/// "limits" holds the joint limits in force: per joint (legs 1-3) "max_joint_velocity_deg_s",
/// "max_joint_acceleration_deg_s2", "max_joint_jerk_deg_s3" (null: no jerk limit), and
/// "max_velocity_deg_s", "max_acceleration_deg_s2", "max_jerk_deg_s3", the largest of the
/// three (each joint's when they agree).
nlohmann::json trajectory_summary(const vam::Trajectory& trajectory, const vam::TrajectoryOptions& options);

/// The samples for a player: {"t", "x", "y", "phi_deg", "mode", "q_deg": [[q1, q2, q3], ...]}
/// as arrays, every `stride`-th sample and the last (stride >= 1).
nlohmann::json trajectory_samples(const vam::Trajectory& trajectory, std::size_t stride = 1);

}  // namespace vam::io
