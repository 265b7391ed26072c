#pragma once
// The timing of the curves of one trajectory (trajectory.hpp describes the scheme):
// candidate profiles above the TOPP-RA core, each brought within the sampled limits of
// sampled_limits.hpp, the shortest that fits winning.

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "sampled_limits.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::detail {

/// The mechanism, the options and the torque limit of one timing, the dynamics model built
/// once for all its curves. Each curve's timing is a deterministic function of the curve
/// and the options, so the same curve always gets the same timing.
class CurveTiming {
public:
    /// `wrench` is the payload wrench (PlanningSettings::wrench()), part of the torques.
    CurveTiming(const Mechanism& mechanism, const TrajectoryOptions& options, const Eigen::Vector3d& wrench);

    /// The curve's time scaling: TOPP-RA under limit_fraction of the velocity and
    /// acceleration limits (and the torque limit); with a jerk limit, the shortest of the
    /// jerk-limited profiles of jerk_profile.hpp, the averaged TOPP-RA profile and the
    /// profile optimised from the best of them (jerk_optimal.hpp), each dilated within the
    /// sampled limits.
    TimeScaling time(const SmoothCurve& curve) const;

    /// `scaling` (time() of `curve`) kept within the torque limit between TOPP-RA's grid
    /// points (docs/dynamics.md, "Torque-limited timing"): with the geometry's max_torque
    /// and no jerk limit, the torques are evaluated three times per output sample period (at
    /// least every millisecond) and inside every interval of the profile, the time dilated
    /// just enough, and the piece timed again on finer grids where that dilation is long;
    /// otherwise `scaling` is returned unchanged (without a limit there is nothing to keep;
    /// with a jerk limit every candidate is already dilated until its sampled torques are
    /// within the limit). A function of the curve and the options alone, not of where the
    /// piece starts. Throws vam::Error(Internal) if a bounded number of dilations does not
    /// suffice.
    TimeScaling between_grid_points(const SmoothCurve& curve, const TimeScaling& scaling) const;

    /// The mechanism's dynamics model (nothing without a dynamics object), for the
    /// output's torques.
    const DynamicsModel* dynamics_model() const noexcept { return model_.get(); }

private:
    TimeScaling time_with(const SmoothCurve& curve, const TrajectoryOptions& options) const;

    const Mechanism& mechanism_;
    TrajectoryOptions options_;
    std::shared_ptr<const DynamicsModel> model_;
    std::optional<TorqueLimit> torque_;
};

}  // namespace vam::detail
