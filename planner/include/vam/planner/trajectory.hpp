#pragma once
// Time parameterisation of a planned path in the actuated joints (switches at rest).
//
// Scheme: every motion of a ModePath is a straight line in (x, y) and the shortest arc in
// phi. Following a polyline exactly with bounded joint accelerations forces a stop at each
// corner (the joint velocity direction jumps there), so each motion is timed rest to rest,
// and each switch holds the pose still for the clutch-switch duration. Along a motion the
// path parameter s in [0, 1] is timed by the classical phase-plane method (TOPP by
// numerical integration): with q' = dq/ds = K dpose/ds (K = B^-1 A, Eq. 8) and q'' its
// derivative, the limits |q'_i sdot| <= v and |q'_i sddot + q''_i sdot^2| <= a bound
// x = sdot^2 by a maximum-velocity curve; a backward pass at maximum deceleration and a
// forward pass at maximum acceleration give the fastest profile under that curve on the
// grid. Limits are applied with a safety factor (`limit_fraction`) that absorbs the
// grid's discretisation error, so the sampled output respects the full limits.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/geometry.hpp"
#include "vam/planner/path.hpp"

namespace vam::planner {

struct TrajectoryOptions {
    double max_velocity_deg_s = 45.0;        ///< |qdot_i| of every actuated joint
    double max_acceleration_deg_s2 = 90.0;   ///< |qddot_i| of every actuated joint
    double switch_duration_s = 0.5;          ///< the mechanism stands still while clutches change
    double dt = 0.01;                        ///< output sample period, seconds
    double limit_fraction = 0.97;            ///< share of the limits used while timing
    int grid_per_motion = 400;               ///< phase-plane grid points per motion (minimum)
    std::optional<Eigen::Vector3d> payload;  ///< wrench (Fx, Fy, Mz) on the platform at P

    void validate() const;  ///< throws vam::Error naming the field
};

/// One output sample. Angles in radians, unwrapped along the trajectory.
struct TrajectorySample {
    double t = 0.0;
    Pose pose;
    ActuatingMode mode;
    std::array<double, 3> q{};      ///< the actuated joints of `mode`
    std::array<double, 3> alpha{};  ///< direction of A_iB_i
    std::array<double, 3> delta{};  ///< as the drive model defines it
    std::array<double, 3> theta{};  ///< direction of B_iC_i (the parallelogram motor angle)
    std::array<double, 3> torque{}; ///< J^T w for the payload (zero without one)
};

/// A switch: the pose is still from t_start to t_end while the clutches change.
struct SwitchEvent {
    double t_start = 0.0;
    double t_end = 0.0;
    ActuatingMode from, to;
    Pose pose;
};

struct Trajectory {
    std::vector<TrajectorySample> samples;  ///< uniform in t, plus every rest instant
    std::vector<SwitchEvent> switches;
    double duration = 0.0;
    std::array<double, 3> peak_torque{};     ///< max |tau_i| over the samples
};

/// Times `path` under `options`. Throws vam::Error for an empty path, bad options, or a
/// pose the mechanism cannot reach or at which K is singular.
Trajectory time_parameterize(const Mechanism& mechanism, const ModePath& path, const TrajectoryOptions& options);

}  // namespace vam::planner
