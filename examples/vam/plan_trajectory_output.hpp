#pragma once
// Files made from a timed trajectory: the joint CSV and a self-contained animation page.

#include <string>

#include <nlohmann/json.hpp>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/scene.hpp"
#include "vam/planner/trajectory.hpp"

namespace vam::cli {

/// Columns t,x,y,phi_deg,mode,q1,q2,q3,alpha1,alpha2,alpha3,delta1,delta2,delta3 (angles in
/// degrees, unwrapped); motor1..3 (the parallelogram's absolute angle) under the
/// parallelogram drive; tau1..3 when a payload is given.
std::string trajectory_csv(const Mechanism& mechanism, const planner::Trajectory& trajectory, bool with_torques);

/// {"duration_s", "samples", "switch_events": [{"t_start_s", "t_end_s", "from_mode", "to_mode",
/// "clutch_changes", "x", "y", "phi_deg"}], "peak_torque" (with a payload), "limits"}.
nlohmann::json trajectory_summary(const planner::Trajectory& trajectory, const planner::TrajectoryOptions& options);

/// An HTML page (inline SVG and a short script, no network) that plays the mechanism
/// along the trajectory: base, legs, platform, the driven joints highlighted, mode shown.
/// With a scene, the page draws its obstacles and the links at their width.
std::string animation_html(const Mechanism& mechanism, const planner::Trajectory& trajectory,
                           const Scene* scene = nullptr);

}  // namespace vam::cli
