#pragma once
// Time-optimal parameterisation of a path by reachability analysis (TOPP-RA: Pham & Pham,
// "A new approach to time-optimal path parameterization based on reachability analysis",
// IEEE T-RO 2018), with the constraints as composable objects.
//
// On a grid s_0 < ... < s_N of the path parameter, the state is x_i = sdot^2 at s_i and the
// control u_i = sddot on [s_i, s_(i+1)], so x_(i+1) = x_i + 2 (s_(i+1) - s_i) u_i. Every
// constraint is a set of rows lo <= a u + b x <= hi at each grid point, imposed at both
// ends of every interval (with x_(i+1) written in terms of x_i and u_i). A backward pass
// computes the largest x_i from which rest at s_N is still reachable (a two-variable linear program per
// grid point); a forward pass from rest at s_0 takes the largest control that keeps x_(i+1)
// in that set. The profile is time-optimal on the grid; between grid points the limits hold
// to O(grid step), which the caller absorbs with a safety factor.

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace vam {

/// The path at one grid point: q' = dq/ds, q'' = d^2q/ds^2 and q''' = d^3q/ds^3 of the
/// actuated joints (q''' only where a constraint needs it).
struct PathGridPoint {
    double s = 0.0;
    Eigen::Vector3d qp = Eigen::Vector3d::Zero();
    Eigen::Vector3d qpp = Eigen::Vector3d::Zero();
    Eigen::Vector3d qppp = Eigen::Vector3d::Zero();
};

/// lo <= a * sddot + b * sdot^2 <= hi.
struct ConstraintRow {
    double a = 0.0, b = 0.0, lo = 0.0, hi = 0.0;
};

/// A constraint of the time parameterisation: its rows at a grid point.
class PathConstraint {
public:
    virtual ~PathConstraint() = default;
    /// Appends the rows at `point` to `out`, which already holds other rows (of other
    /// constraints and points): never clears or changes it otherwise.
    virtual void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const = 0;
};

/// |qdot_i| = |q'_i| sdot <= limit_i for each joint i: q'_i^2 sdot^2 <= limit_i^2. One
/// number is the limit of all three joints.
class JointVelocityConstraint : public PathConstraint {
public:
    explicit JointVelocityConstraint(double limit) : limit_(Eigen::Vector3d::Constant(limit)) {}
    explicit JointVelocityConstraint(const Eigen::Vector3d& limit) : limit_(limit) {}
    void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const override;

private:
    Eigen::Vector3d limit_;
};

/// |qddot_i| = |q'_i sddot + q''_i sdot^2| <= limit_i for each joint i (one number: all three).
class JointAccelerationConstraint : public PathConstraint {
public:
    explicit JointAccelerationConstraint(double limit) : limit_(Eigen::Vector3d::Constant(limit)) {}
    explicit JointAccelerationConstraint(const Eigen::Vector3d& limit) : limit_(limit) {}
    void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const override;

private:
    Eigen::Vector3d limit_;
};

/// The part of the joint jerk that the path's own third derivative causes, |q'''_i| sdot^3,
/// kept within `share` x limit_i: sdot^2 <= (share limit_i / |q'''_i|)^(2/3) (one limit
/// number: all three joints). The jerk
/// q''' sdot^3 + 3 q'' sdot sddot + q' sdddot is not linear in (sddot, sdot^2); this
/// term is the one that neither a smoother sddot nor slowing down elsewhere removes, and it
/// is large only where the path bends tightly (a small corner blend), so bounding it there
/// keeps the rest of the path fast (trajectory.hpp handles the other terms).
class JointJerkSpeedConstraint : public PathConstraint {
public:
    JointJerkSpeedConstraint(double limit, double share) : limit_(Eigen::Vector3d::Constant(limit)), share_(share) {}
    JointJerkSpeedConstraint(const Eigen::Vector3d& limit, double share) : limit_(limit), share_(share) {}
    void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const override;

private:
    Eigen::Vector3d limit_;
    double share_;
};

/// sdot^2 <= cap_k at the grid point s_k (exact matches of the grid's s; +inf: no cap). A
/// local speed limit, e.g. where a smoothed profile has to slow down.
class SpeedCapConstraint : public PathConstraint {
public:
    SpeedCapConstraint(std::vector<double> s, std::vector<double> cap) : s_(std::move(s)), cap_(std::move(cap)) {}
    void rows(const PathGridPoint& point, std::vector<ConstraintRow>& out) const override;

private:
    std::vector<double> s_, cap_;
};

/// One piece of a piecewise-cubic s(t): from t0 on, s = s0 + v0 tau + a0 tau^2 / 2 + jerk tau^3 / 6
/// (tau = t - t0).
struct JerkSegment {
    double t0 = 0.0, s0 = 0.0, v0 = 0.0, a0 = 0.0, jerk = 0.0;
};

/// s(t) of a rest-to-rest motion along a path of extent s_N: the grid profile (constant
/// sddot between grid points), optionally averaged over a moving time window (which bounds
/// the jerk, see trajectory.hpp) and dilated in time; or a piecewise-cubic profile of
/// constant jerk per segment (jerk_profile.hpp), optionally dilated.
class TimeScaling {
public:
    TimeScaling() = default;
    TimeScaling(std::vector<double> s, std::vector<double> x);
    /// The piecewise-cubic profile of `segments` (back to back from t0 = 0, starting at rest
    /// at s = 0), which reaches `extent` at rest at time `duration`.
    static TimeScaling from_jerk_segments(std::vector<JerkSegment> segments, double extent, double duration);

    double duration() const noexcept { return dilation_ * (base_duration() + window_); }
    /// The path parameter at time t (clamped to [0, duration()]).
    double s_at(double t) const;
    /// sdot and sddot at time t, exactly those of s_at (0 outside (0, duration())).
    void rates_at(double t, double& sdot, double& sddot) const;
    /// Averages s over the last `window` seconds of the grid profile's own time and then
    /// stretches time by `dilation` >= 1: rest at both ends is kept, the duration becomes
    /// dilation * (grid duration + window). A piecewise-cubic profile is only dilated
    /// (its window stays 0).
    TimeScaling with_smoothing(double window, double dilation) const;
    bool piecewise_cubic() const noexcept { return !jerk_.empty(); }

    const std::vector<double>& grid_s() const noexcept { return s_; }
    const std::vector<double>& grid_x() const noexcept { return x_; }
    const std::vector<double>& grid_t() const noexcept { return t_; }

private:
    double base_duration() const { return !jerk_.empty() ? jerk_duration_ : t_.empty() ? 0.0 : t_.back(); }
    /// The piecewise-cubic profile's s, sdot, sddot at (undilated) time t.
    void cubic_state(double t, double& s, double& sdot, double& sddot) const;
    double base_s(double t) const;
    /// sdot and sddot of the grid profile at t (constant sddot on each interval).
    void base_rates(double t, double& sdot, double& sddot) const;
    double base_integral(double t) const;  ///< integral of base_s from 0 to t

    std::vector<double> s_, x_, t_, integral_;
    std::vector<JerkSegment> jerk_;
    double jerk_duration_ = 0.0;
    double window_ = 0.0, dilation_ = 1.0;
};

/// The time-optimal rest-to-rest profile on `grid` (at least two points, s increasing)
/// under every constraint. Throws vam::Error(Internal) if the profile stalls (a grid point
/// where no motion is possible).
TimeScaling time_optimal_scaling(const std::vector<PathGridPoint>& grid,
                                 const std::vector<std::shared_ptr<const PathConstraint>>& constraints);

}  // namespace vam
