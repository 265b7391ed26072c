#include "trajectory_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "vam/kinematics/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/trajectory/jerk_profile.hpp"
#include "vam/trajectory/torque_constraint.hpp"

namespace vam::detail {
namespace {

constexpr int kMinPerPiece = 32;

Posture posture_at(const Mechanism& m, const Pose& p) {
    Posture q;
    if (!inverse_kinematics(m, p, q)) throw Error(Error::Kind::InvalidInput, "path", reachability(m, p).describe());
    return q;
}

// dq/ds = K du/ds at s (Eq. 8).
Eigen::Vector3d joint_tangent(const Mechanism& m, const SmoothCurve& c, double s) {
    const auto k = actuated_rates_jacobian(m, posture_at(m, c.pose(s)), c.mode());
    if (!k) throw Error(Error::Kind::InvalidInput, "path", "passes through a serial singularity");
    Eigen::Vector3d d1, d2;
    c.derivatives(s, d1, d2);
    return *k * d1;
}

// The torque limit of the mechanism's dynamics object, if any.
struct TorqueLimit {
    std::shared_ptr<const DynamicsModel> model;
    Eigen::Vector3d limit = Eigen::Vector3d::Zero();
    Eigen::Vector3d wrench = Eigen::Vector3d::Zero();
};

std::optional<TorqueLimit> torque_limit_of(const Mechanism& m, const Eigen::Vector3d& wrench) {
    const auto& d = m.geometry().dynamics;
    if (!d || !d->max_torque) return std::nullopt;
    TorqueLimit t;
    t.model = std::make_shared<const DynamicsModel>(m);
    t.limit = Eigen::Vector3d((*d->max_torque)[0], (*d->max_torque)[1], (*d->max_torque)[2]);
    t.wrench = wrench;
    return t;
}

// The time dilation squared that brings every sampled torque within the limit:
// tau = c + d with d = a sddot + b sdot^2 scaling as 1 / lambda^2, so
// lambda^2 >= max |d_i| / (limit_i - |c_i|) suffices.
double torque_dilation_sq(const TorqueLimit& t, const SmoothCurve& c, const TimeScaling& scaling, double h) {
    double need = 0.0;
    const long n = static_cast<long>(std::ceil(scaling.duration() / h));
    for (long j = 0; j <= n; ++j) {
        const double time = std::min(j * h, scaling.duration());
        double sdot = 0.0, sddot = 0.0;
        scaling.rates_at(time, sdot, sddot);
        const TorqueCoefficients k = torque_coefficients(*t.model, c, scaling.s_at(time), t.wrench);
        const Eigen::Vector3d d = k.a * sddot + k.b * (sdot * sdot);
        for (int i = 0; i < 3; ++i) need = std::max(need, std::abs(d[i]) / (t.limit[i] - std::abs(k.c[i])));
    }
    return need;
}

}  // namespace

std::array<double, 3> actuated_at(const Mechanism& m, const Pose& pose, ActuatingMode mode) {
    return actuated_joints(m, posture_at(m, pose), mode);
}

std::vector<PathGridPoint> joint_path_grid(const Mechanism& m, const SmoothCurve& c, const TrajectoryOptions& o) {
    std::vector<double> s{0.0};
    const double scale = std::max(1.0, o.grid_per_motion / (c.length() / o.grid_step));
    for (const SmoothCurve::Piece& p : c.pieces()) {
        // The cap keeps the count an int for any length (a path that long is rejected by
        // its re-check before it is timed).
        const int n = std::max(kMinPerPiece, static_cast<int>(std::min(1e6, std::ceil(scale * p.len / o.grid_step))));
        for (int j = 1; j <= n; ++j) s.push_back(j == n ? p.s0 + p.len : p.s0 + p.len * j / n);
    }
    s.back() = c.length();
    std::vector<PathGridPoint> grid(s.size());
    const double eps = 1e-6 * std::max(1.0, c.length());
    for (std::size_t i = 0; i < s.size(); ++i) {
        PathGridPoint& g = grid[i];
        g.s = s[i];
        g.qp = joint_tangent(m, c, s[i]);
        // q'' = d/ds (K du/ds): central differences of q' (one-sided at the ends), whose
        // error O(eps^2) is far below the grid's own.
        const double lo = std::max(0.0, s[i] - eps), hi = std::min(c.length(), s[i] + eps);
        g.qpp = (joint_tangent(m, c, hi) - joint_tangent(m, c, lo)) / (hi - lo);
    }
    return grid;
}

JointRateLimits joint_rate_limits(const TrajectoryOptions& o, double factor) {
    JointRateLimits l;
    const std::array<double, 3> v = o.velocity_limits_deg_s(), a = o.acceleration_limits_deg_s2(), j = o.jerk_limits_deg_s3();
    for (int i = 0; i < 3; ++i) {
        l.velocity[i] = factor * deg_to_rad(v[i]);
        l.acceleration[i] = factor * deg_to_rad(a[i]);
        l.jerk[i] = factor * deg_to_rad(j[i]);
    }
    return l;
}

SampledPeaks sampled_peaks(const Mechanism& m, const SmoothCurve& c, const TimeScaling& scaling, double h,
                           const JointRateLimits* limits, bool where) {
    const double duration = scaling.duration();
    const long n = static_cast<long>(std::ceil(duration / h));
    std::vector<std::array<double, 3>> q;
    std::vector<double> at;
    // Three samples of rest on each side: the differences see the start and the stop.
    for (long j = -3; j <= n + 3; ++j) {
        const double t = std::clamp(j * h, 0.0, duration);
        at.push_back(scaling.s_at(t));
        std::array<double, 3> v = actuated_at(m, c.pose(at.back()), c.mode());
        if (!q.empty())
            for (int i = 0; i < 3; ++i) v[i] = q.back()[i] + std::remainder(v[i] - q.back()[i], 2.0 * kPi);
        q.push_back(v);
    }
    SampledPeaks p;
    for (std::size_t j = 3; j < q.size(); ++j) {
        for (int i = 0; i < 3; ++i) {
            const double d1 = q[j][i] - q[j - 1][i];
            const double d2 = q[j][i] - 2 * q[j - 1][i] + q[j - 2][i];
            const double d3 = q[j][i] - 3 * q[j - 1][i] + 3 * q[j - 2][i] - q[j - 3][i];
            p.velocity = std::max(p.velocity, std::abs(d1) / h);
            p.acceleration = std::max(p.acceleration, std::abs(d2) / (h * h));
            p.jerk = std::max(p.jerk, std::abs(d3) / (h * h * h));
            if (limits) {
                const double r = std::max({std::abs(d1) / h / limits->velocity[i],
                                           std::sqrt(std::abs(d2) / (h * h) / limits->acceleration[i]),
                                           std::cbrt(std::abs(d3) / (h * h * h) / limits->jerk[i])});
                p.ratio = std::max(p.ratio, r);
                if (where && r > 1.0) p.over.emplace_back(at[j - 1], r);
            }
        }
    }
    return p;
}

namespace {

// The time dilation that brings `scaling` within the limits as sampled at step h (the
// velocity, acceleration and jerk of the actuated joints, and the torques with a torque
// limit): velocity / lambda, acceleration / lambda^2, jerk / lambda^3, and the dynamic part
// of the torques / lambda^2. Returns the dilated scaling, or nothing after 12 rounds.
std::optional<TimeScaling> within_limits(const Mechanism& m, const SmoothCurve& c, const TimeScaling& base,
                                         double window, const JointRateLimits& limits,
                                         const std::optional<TorqueLimit>& torque, double h) {
    double lambda = 1.0;
    for (int it = 0; it < 12; ++it) {
        TimeScaling candidate = base.with_smoothing(window, lambda);
        // Each joint against its own limits.
        const SampledPeaks p = sampled_peaks(m, c, candidate, h, &limits, false);
        double over = p.ratio;
        if (torque) over = std::max(over, std::sqrt(torque_dilation_sq(*torque, c, candidate, h) / 0.995));
        if (over <= 1.0) return candidate;
        lambda *= over * 1.002;
    }
    return std::nullopt;
}

// The averaged profile: TOPP-RA with JointJerkSpeedConstraint, s(t) averaged over a moving
// window w (each jump of sddot becomes a ramp of duration w), sdot^2 capped on the grid
// where the sampled peaks exceed a limit and the profile recomputed (a few rounds), then
// time dilated; a few windows, the shortest result within every limit.
std::optional<TimeScaling> averaged_scaling(const Mechanism& m, const SmoothCurve& c, const TrajectoryOptions& o,
                                            const std::vector<PathGridPoint>& grid,
                                            std::vector<std::shared_ptr<const PathConstraint>> constraints,
                                            const JointRateLimits& limits, const std::optional<TorqueLimit>& torque,
                                            double h) {
    // The smoothing window: the shortest joint ramp a / j at these limits (each joint's own).
    const JointRateLimits fraction = joint_rate_limits(o, o.limit_fraction);
    const double a_over_j = (fraction.acceleration.array() / fraction.jerk.array()).minCoeff();
    constraints.push_back(std::make_shared<JointJerkSpeedConstraint>(joint_rate_limits(o, 1.0).jerk, 0.5));
    const TimeScaling optimal = time_optimal_scaling(grid, constraints);
    std::optional<TimeScaling> best;
    auto keep = [&](const std::optional<TimeScaling>& t) {
        if (t && (!best || t->duration() < best->duration())) best = t;
    };
    for (const double factor : {0.5, 1.0, 2.0, 4.0}) {
        const double window = factor * a_over_j;
        std::vector<double> caps(grid.size(), std::numeric_limits<double>::infinity());
        TimeScaling base = optimal;
        for (int it = 0; it < 6; ++it) {
            const SampledPeaks p = sampled_peaks(m, c, base.with_smoothing(window, 1.0), h, &limits);
            if (p.over.empty()) break;
            const auto& gs = base.grid_s();
            const auto& gx = base.grid_x();
            for (const auto& [s_over, ratio] : p.over) {
                const std::size_t k = static_cast<std::size_t>(std::lower_bound(gs.begin(), gs.end(), s_over) - gs.begin());
                const double reach = 2.0 * window * std::sqrt(gx[std::min(k, gx.size() - 1)]) + 1e-6;
                for (std::size_t i = 0; i < gs.size(); ++i)
                    if (std::abs(gs[i] - s_over) <= reach) caps[i] = std::min(caps[i], 0.9 * gx[i] / (ratio * ratio));
            }
            std::vector<std::shared_ptr<const PathConstraint>> capped = constraints;
            capped.push_back(std::make_shared<SpeedCapConstraint>(gs, caps));
            base = time_optimal_scaling(grid, capped);
        }
        keep(within_limits(m, c, optimal, window, limits, torque, h));
        keep(within_limits(m, c, base, window, limits, torque, h));
    }
    return best;
}

}  // namespace

TimeScaling time_curve(const Mechanism& m, const SmoothCurve& c, const TrajectoryOptions& o,
                       const Eigen::Vector3d& wrench) {
    // Each joint within its own limits (TrajectoryOptions: the limits in force).
    const JointRateLimits fraction = joint_rate_limits(o, o.limit_fraction);
    std::vector<std::shared_ptr<const PathConstraint>> constraints{
        std::make_shared<JointVelocityConstraint>(fraction.velocity),
        std::make_shared<JointAccelerationConstraint>(fraction.acceleration)};
    // The torque limit (docs/dynamics.md): a constraint beside the joint limits, with the
    // same safety factor.
    const std::optional<TorqueLimit> torque = torque_limit_of(m, wrench);
    if (torque)
        constraints.push_back(std::make_shared<JointTorqueConstraint>(torque->model, c, torque->limit, o.limit_fraction,
                                                                      torque->wrench));
    std::vector<PathGridPoint> grid = joint_path_grid(m, c, o);
    if (!o.has_jerk_limit()) return time_optimal_scaling(grid, constraints);

    // q''' by differences of q'' along the grid (the jerk's path term).
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(grid.size() - 1, i + 1);
        grid[i].qppp = (grid[hi].qpp - grid[lo].qpp) / (grid[hi].s - grid[lo].s);
    }
    // Jerk: candidates, each checked by its sampled peaks and dilated in time where they
    // (or the torques) exceed 99.5 % of the limits; the shortest wins. The third-order
    // profile of jerk_profile.hpp under limit_fraction of the limits, each piece within
    // conservative bounds of its own: the curve's pieces whole, and cut where the local
    // speed bound varies by more than 2 and 1.25 (tighter bounds, more junctions at zero
    // acceleration); and the averaged TOPP-RA profile, which follows the path's varying
    // bounds (and the torque limit) where a long piece's conservative bound is slow.
    const JointRateLimits limits = joint_rate_limits(o, 0.995);
    const double h = std::min(o.dt, 0.002);  // finer than the output, so any output rate passes
    std::optional<TimeScaling> best;
    auto keep = [&](const std::optional<TimeScaling>& t) {
        if (t && (!best || t->duration() < best->duration())) best = t;
    };
    for (const double variation : {0.0, 2.0, 1.25}) {
        try {
            keep(within_limits(m, c, jerk_limited_scaling(grid, c.junctions(), fraction.velocity, fraction.acceleration,
                                                              fraction.jerk, variation), 0.0, limits, torque, h));
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::Internal) throw;  // no such profile: the other candidates remain
        }
    }
    keep(averaged_scaling(m, c, o, grid, constraints, limits, torque, h));
    if (!best) throw Error(Error::Kind::Internal, "trajectory", "the jerk limit could not be met on a piece");
    return *best;
}

}  // namespace vam::detail

