#pragma once
// Timed trajectories in the actuated joints that stop only where the clutches change
// (docs/conventions.md section 8).
//
// Scheme: the path is cut into same-mode runs at its switches. Each run's polyline is
// smoothed (smooth_path.hpp): every corner replaced by a quintic Bezier blend in the metric
// space (x, y, rho phi), as large as the curve validator (curve_validator.hpp) accepts,
// so that the curve passes exactly through the start, the goal and every switch pose and
// the mechanism stops nowhere else, except where no blend is valid (a fallback), where the
// path reverses on itself, or where blends are off. Each piece between stops is timed rest
// to rest by TOPP-RA (time_optimal.hpp) under the velocity and acceleration limits of the
// three actuated joints of its mode, with q' = K du/ds (K = B^-1 A, Eq. 8) and q'' its
// derivative along the curve. Limits are applied with a safety factor (`limit_fraction`)
// that absorbs the grid's discretisation error, so the sampled output respects the full
// limits. Under a jerk limit each piece is timed by several candidates: third-order
// (S-curve) profiles with conservative bounds per piece (jerk_profile.hpp; the pieces
// whole and cut where the local speed bound varies), and the TOPP-RA profile averaged
// over moving time windows (with a jerk speed bound where the path's third derivative is
// large, plain and with local speed caps); then, started from the shortest of these, the
// path speed optimised at knots of s (every piece, a short blend too, with knots of its
// own) under the joint velocity, acceleration and jerk limits (jerk_optimal.hpp). Each
// candidate is dilated in time until its sampled velocity, acceleration, jerk and torques
// are within the limits; the shortest wins. A blended piece is kept only where it is
// faster than the rest-to-rest motions along the segments it replaces (as blend = 0 times
// them); otherwise the trajectory stops at those corners (StopReason::Faster), so under a
// jerk limit smoothing is never slower than stopping (docs/planner.md, "Jerk": neither
// is time-optimal under the jerk limit). Each switch holds the pose still for the
// clutch-switch duration.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/smooth_path.hpp"

namespace vam {

/// How a path is timed. Units are in each name: the joint limits are in degrees (as on
/// the command line and in files: `_deg_s`, `_deg_s2`, `_deg_s3`), times in seconds, the
/// blend in the path metric. The payload wrench is not here: it is the settings' one
/// (PlanningSettings::payload_wrench), read by the validity checks and the timing alike.
struct TrajectoryOptions {
    double max_velocity_deg_s = 45.0;        ///< |qdot_i| of every actuated joint (unless per joint below)
    double max_acceleration_deg_s2 = 90.0;   ///< |qddot_i| of every actuated joint (unless per joint below)
    double max_jerk_deg_s3 = 0.0;            ///< |qdddot_i| of every actuated joint; 0: no limit (unless per joint below)
    /// Limits per actuated joint (index 0-2: the joint leg 1-3 drives in the piece's mode).
    /// When given, each replaces its scalar above, which is then unused; the timing uses
    /// the limits in force (velocity_limits(), ...). Jerk: all three 0 (no limit) or all
    /// three positive (a joint without a jerk limit beside others with one is refused).
    std::optional<std::array<double, 3>> max_joint_velocity_deg_s;
    std::optional<std::array<double, 3>> max_joint_acceleration_deg_s2;
    std::optional<std::array<double, 3>> max_joint_jerk_deg_s3;
    double switch_duration_s = 0.5;          ///< the mechanism stands still while clutches change
    double dt = 0.01;                        ///< output sample period, seconds (1 / rate)
    /// Corner blends: empty: as large as validity allows; 0: none (a stop at every corner,
    /// each motion timed rest to rest); D > 0: each blend passes within D of its corner
    /// (path metric).
    std::optional<double> blend;
    double limit_fraction = 0.97;            ///< share of the limits used while timing
    int grid_per_motion = 400;               ///< time-scaling grid points per rest-to-rest piece (minimum)
    double grid_step = 0.002;                ///< time-scaling grid spacing along the curve (maximum)
    /// Also evaluate Trajectory::plot_samples (for the torque plot); off where only the
    /// duration is wanted (the schedules and objectives time many candidates).
    bool plot_samples = false;

    /// The limits in force per joint, in degrees: the per-joint value when given, the
    /// scalar for all three otherwise.
    std::array<double, 3> velocity_limits_deg_s() const;
    std::array<double, 3> acceleration_limits_deg_s2() const;
    std::array<double, 3> jerk_limits_deg_s3() const;
    /// Whether a jerk limit is in force (every joint's is positive).
    bool has_jerk_limit() const;
    /// Sets one limit for all three joints (the scalar, and clears the per-joint value).
    void set_velocity_limit(double deg_s);
    void set_acceleration_limit(double deg_s2);
    void set_jerk_limit(double deg_s3);

    /// Throws vam::Error naming the field: "max_velocity_deg_s", or a joint of a per-joint
    /// limit, "max_joint_velocity_deg_s[1]" (index 0-2). Each limit finite and > 0; each
    /// jerk finite and >= 0, all 0 or all positive.
    void validate() const;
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
    /// The platform's velocity (xdot, ydot in geometry units/s, phidot rad/s) and
    /// acceleration (geometry units/s^2, rad/s^2) along the timed curve; zero at rest.
    std::array<double, 3> velocity{}, acceleration{};
    /// With a dynamics object in the geometry, the full inverse dynamics of the active
    /// mode, tau = J^T (M xddot + c + grad V + w) (docs/dynamics.md); otherwise J^T w for
    /// the payload wrench (zero without one). N m with dynamics; in the wrench's units otherwise.
    std::array<double, 3> torque{};
};

/// A switch: the pose is still from t_start to t_end while the clutches change.
struct SwitchEvent {
    double t_start = 0.0;
    double t_end = 0.0;
    ActuatingMode from, to;
    Pose pose;
};

/// An interior rest that is not a switch (`stops`, docs/conventions.md section 8).
struct StopEvent {
    double t = 0.0;
    Pose pose;
    ActuatingMode mode;
    StopReason reason = StopReason::Fallback;
};

struct Trajectory {
    std::vector<TrajectorySample> samples;  ///< uniform in t, plus every rest instant
    std::vector<SwitchEvent> switches;
    std::vector<StopEvent> stops;
    /// The same evaluation as `samples` on a finer grid, for plots: the output period
    /// divided by the smallest whole number that gives at least 1000 points or one every
    /// 1 ms, whichever is fewer (so every output sample is among them), plus every rest
    /// instant. Empty when `samples` are already as fine (plot_points() then gives them)
    /// or TrajectoryOptions::plot_samples is off.
    std::vector<TrajectorySample> plot_samples;
    const std::vector<TrajectorySample>& plot_points() const { return plot_samples.empty() ? samples : plot_samples; }
    double duration = 0.0;
    std::array<double, 3> peak_torque{};    ///< max |tau_i| over the samples
    bool dynamic_torques = false;           ///< torque is the full inverse dynamics (a dynamics object)
    std::optional<std::array<double, 3>> max_torque;  ///< the geometry's torque limit, N m
    /// The payload wrench it was timed with (the settings'); empty: none.
    std::optional<Eigen::Vector3d> payload_wrench;
    /// Whether the samples carry torques: a dynamics object or a payload wrench.
    bool has_torques() const { return dynamic_torques || payload_wrench.has_value(); }
    int blends = 0;                         ///< corners passed without stopping
    int shrunk_blends = 0;                  ///< of which shrunk below their geometric bound
    /// Extremes of the smoothed path over the re-check samples (at verification_step)
    /// and the output samples, each in its mode; every one is valid under the exact thresholds.
    double min_inv_kappa = 1.0;
    double max_psi_deg = 0.0;
    std::optional<double> min_distance;     ///< with a scene (docs/conventions.md section 7); empty without one
};

/// Smooths and times `path` (a re-checked plan) under `settings` (mechanism, index,
/// thresholds, margins) and `options`. Throws vam::Error(InvalidInput) for an empty path,
/// bad options or settings, or a path that is unreachable, singular or not valid in its
/// modes; vam::Error(Internal) if an output sample fails the exact thresholds (never
/// expected: the curve was checked at the re-check step).
Trajectory time_parameterize(const PlanningSettings& settings, const ModePath& path,
                             const TrajectoryOptions& options);

}  // namespace vam
