#include "torque_margin.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "sample_torques.hpp"
#include "trajectory_timing.hpp"
#include "vam/kinematics/error.hpp"

namespace vam::detail {
namespace {

// Each dilation aims this much beyond what the sampled torques need, so that the torques
// between the samples (and at the output's own instants) stay within the limit too.
constexpr double kMargin = 2e-3;
constexpr int kRounds = 8;

// `clock` places the output's samples: they fall at t = k * clock.period - clock.start of
// the piece's own time, and are evaluated too.
struct OutputClock {
    double start = 0.0, period = 0.0;
};

// The largest mu = 1 / lambda^2 (at most 1) that brings the torques sampled every h and at
// the output's samples within the limit. Time dilated uniformly by lambda, t' = lambda t,
// gives s'(t') = s(t' / lambda), so sdot' = sdot / lambda and sddot' = sddot / lambda^2;
// with x' and x'' the curve's own derivatives, xdot = x' sdot' and xddot = x' sddot' + x'' sdot'^2 (the chain rule of
// docs/dynamics.md; likewise qdot = q' sdot', qddot = q' sddot' + q'' sdot'^2) scale as
// 1 / lambda and 1 / lambda^2. The inertial and velocity-product terms of
// tau = J^T (M xddot + c(x, xdot) + grad V + w) are linear in xddot and quadratic in xdot,
// gravity and the payload do not change, so with tau = c + d (c the static torques,
// d = a sddot + b sdot^2 of torque_coefficients) the dilated torque is exactly c + mu d.
// With |c_i| < limit_i, c_i + mu d_i stays within [-limit_i, limit_i] for every mu in
// [0, (sign(d_i) limit_i - c_i) / d_i]. A sample with |c_i| >= limit_i (a curve that
// touches the static limit between the checks of its validity) is no matter of timing:
// the output's own validity check judges it.
double largest_mu(const DynamicsModel& model, const SmoothCurve& curve, const TimeScaling& scaling,
                  const Eigen::Vector3d& limit, const Eigen::Vector3d& wrench, double h, const OutputClock& clock) {
    double mu = 1.0;
    DynamicsData data;
    const double duration = scaling.duration();
    auto probe = [&](double t) {
        double sdot = 0.0, sddot = 0.0;
        scaling.rates_at(t, sdot, sddot);
        // The sample's torques (as the output computes them) and the static ones at its pose.
        const double s = scaling.s_at(t);
        const Pose pose = curve.pose(s);
        Eigen::Vector3d d1, d2;
        curve.derivatives(s, d1, d2);
        const std::array<double, 3> tau =
            sample_torques(model, pose, curve.mode(), d1 * sdot, d2 * (sdot * sdot) + d1 * sddot, wrench);
        const ModeTorques stat = static_torques(model, data, pose, curve.mode(), wrench);
        if (!stat.valid()) return;  // not where sample_torques found torques
        for (int i = 0; i < 3; ++i) {
            const double c = stat.torque[i], d = tau[i] - c, l = limit[i];
            if (!(std::abs(c) < l) || std::abs(tau[i]) <= l) continue;
            mu = std::min(mu, ((d > 0.0 ? l : -l) - c) / d);
        }
    };
    const long n = static_cast<long>(std::ceil(duration / h));
    for (long j = 0; j <= n; ++j) probe(std::min(static_cast<double>(j) * h, duration));
    if (clock.period > 0.0)
        for (auto k = static_cast<long long>(std::ceil(clock.start / clock.period));; ++k) {
            const double t = static_cast<double>(k) * clock.period - clock.start;
            if (t > duration) break;
            probe(t);
        }
    return mu;
}

}  // namespace

TimeScaling within_torque_limit(const DynamicsModel& model, const SmoothCurve& curve, const TimeScaling& scaling,
                                const Eigen::Vector3d& limit, const Eigen::Vector3d& wrench, double h,
                                double start, double period) {
    double lambda = 1.0;
    TimeScaling out = scaling;
    for (int round = 0; round < kRounds; ++round) {
        const double mu = largest_mu(model, curve, out, limit, wrench, h, OutputClock{start, period});
        if (mu >= 1.0) return out;
        // mu is measured on the profile dilated so far: the dilations multiply.
        lambda *= (1.0 + kMargin) / std::sqrt(mu);
        out = scaling.with_smoothing(0.0, lambda);
    }
    throw Error(Error::Kind::Internal, "trajectory",
                "the torque limit could not be met between the timing's grid points on a piece");
}

TimeScaling within_torque_limit(const Mechanism& m, const SmoothCurve& curve, const TimeScaling& scaling,
                                const TrajectoryOptions& o, const Eigen::Vector3d& wrench, double start) {
    const auto& d = m.geometry().dynamics;
    if (!d || !d->max_torque || o.has_jerk_limit()) return scaling;
    const DynamicsModel model(m);
    const Eigen::Vector3d limit((*d->max_torque)[0], (*d->max_torque)[1], (*d->max_torque)[2]);
    const double h = std::min(o.dt / 3.0, 1e-3);
    TimeScaling best = within_torque_limit(model, curve, scaling, limit, wrench, h, start, o.dt);
    // Where the static torques come close to the limit, the dynamic share they leave
    // changes fast along the curve and the grid points miss its narrowest place: a uniform
    // dilation of the whole piece is then far longer than needed. Timing the piece again
    // on a grid 4 and 16 times finer keeps the limit where it binds; the shortest result
    // within the limit is kept.
    for (const double refine : {4.0, 16.0}) {
        if (best.duration() <= 1.01 * scaling.duration()) break;
        TrajectoryOptions finer = o;
        finer.grid_step = o.grid_step / refine;
        finer.grid_per_motion = static_cast<int>(std::min(1e6, o.grid_per_motion * refine));
        const TimeScaling candidate =
            within_torque_limit(model, curve, time_curve(m, curve, finer, wrench), limit, wrench, h, start, o.dt);
        if (candidate.duration() < best.duration()) best = candidate;
    }
    return best;
}

}  // namespace vam::detail
