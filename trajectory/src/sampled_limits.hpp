#pragma once
// Limits checked on the samples of a timed curve, above the TOPP-RA core (docs/planner.md,
// "Jerk"; docs/dynamics.md, "Torque-limited timing"). TOPP-RA keeps its constraints at its
// grid points only, and the jerk is not one of them: each limit here samples a profile
// and returns the uniform time dilation that the profile needs, and one loop dilates a
// profile until every limit is met.
//
// Time dilated uniformly by lambda, t' = lambda t, gives s'(t') = s(t' / lambda), so
// sdot' = sdot / lambda, sddot' = sddot / lambda^2 and sdddot' = sdddot / lambda^3. With
// q' and q'' the curve's own derivatives, qdot = q' sdot, qddot = q' sddot + q'' sdot^2 and
// the jerk scale as 1 / lambda, 1 / lambda^2 and 1 / lambda^3; the inertial and
// velocity-product terms of the torques tau = J^T (M xddot + c(x, xdot) + grad V + w) are
// linear in xddot and quadratic in xdot and scale as 1 / lambda^2, while gravity and the
// payload do not change.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "trajectory_timing.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"

namespace vam::detail {

/// The actuator torque limit of a mechanism's dynamics object, with the dynamics model
/// built once for a whole timing.
struct TorqueLimit {
    std::shared_ptr<const DynamicsModel> model;
    Eigen::Vector3d limit = Eigen::Vector3d::Zero();   ///< N m, per actuator of the curve's mode
    Eigen::Vector3d wrench = Eigen::Vector3d::Zero();  ///< the payload wrench
};
/// The dynamics model of a mechanism with a dynamics object (nothing without one).
std::shared_ptr<const DynamicsModel> dynamics_model_of(const Mechanism& mechanism);
/// With `model` (dynamics_model_of(mechanism)) and the dynamics object's max_torque;
/// nothing without either.
std::optional<TorqueLimit> torque_limit_of(const Mechanism& mechanism, std::shared_ptr<const DynamicsModel> model,
                                           const Eigen::Vector3d& wrench);

/// A limit checked on the samples of a timed curve.
class SampledConstraint {
public:
    virtual ~SampledConstraint() = default;
    /// The dilation lambda that brings the samples of `scaling` along `curve` within the
    /// limit; at most 1 when they already are.
    virtual double dilation(const SmoothCurve& curve, const TimeScaling& scaling) const = 0;
};

/// Velocity, acceleration and jerk of each actuated joint, by the finite differences of
/// sampled_peaks() at step h: lambda = the largest max(v_i / vmax_i, sqrt(a_i / amax_i),
/// cbrt(j_i / jmax_i)) over the samples and joints.
class SampledJointRates final : public SampledConstraint {
public:
    SampledJointRates(const Mechanism& mechanism, const JointRateLimits& limits, double h)
        : mechanism_(mechanism), limits_(limits), h_(h) {}
    double dilation(const SmoothCurve& curve, const TimeScaling& scaling) const override;

private:
    const Mechanism& mechanism_;  ///< outlives the constraint (one timing call)
    JointRateLimits limits_;
    double h_;
};

/// The torques of the curve's mode, evaluated every h seconds as the output evaluates
/// them and, with `at_knots`, also inside every interval of a grid profile (TOPP-RA's,
/// undilated or dilated, not averaged: piecewise-constant sddot) near both its ends and at
/// its middle, so that no interval shorter than h goes unseen and the check depends on the
/// profile alone, not on where the output's samples fall. With c the static torques at a
/// sample's pose and d the rest (which scales as 1 / lambda^2), each d_i is kept within
/// [-f (limit_i + c_i), f (limit_i - c_i)] with f = `share`: the largest mu = 1 / lambda^2
/// (at most 1) that does so is that of the sample nearest its bound, and lambda =
/// 1 / sqrt(mu). A sample whose static torque is not within the limit (a curve that
/// touches the static limit between the checks of its validity) is no matter of timing:
/// the output's own validity check judges it.
class SampledTorque final : public SampledConstraint {
public:
    SampledTorque(const TorqueLimit& limit, double share, double h, bool at_knots = false)
        : limit_(limit), share_(share), h_(h), at_knots_(at_knots) {}
    double dilation(const SmoothCurve& curve, const TimeScaling& scaling) const override;

private:
    TorqueLimit limit_;
    double share_, h_;
    bool at_knots_;
};

/// The one dilation loop: base.with_smoothing(window, lambda), lambda growing each round
/// by the largest dilation any constraint asks for (and a small margin, so that what lies
/// between the samples is met too), until every constraint is met; nothing when a bounded
/// number of rounds does not suffice.
std::optional<TimeScaling> dilate_within(const SmoothCurve& curve, const TimeScaling& base, double window,
                                         const std::vector<const SampledConstraint*>& constraints);

}  // namespace vam::detail
