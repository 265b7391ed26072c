#include "trajectory_timing.hpp"

#include <algorithm>
#include <cmath>

#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace vam::detail {
namespace {

// Every piece of the curve gets at least this many grid points (a short corner blend is
// where the joint path bends most).
constexpr int kMinPerPiece = 32;
// The most grid points of one piece, so that the count stays an int for any length (a
// path that long is rejected by its re-check before it is timed).
constexpr double kMaxPerPiece = 1e6;
// The step of the central differences of q' (relative to the curve's length, at least 1):
// their error O(step^2) is far below the grid's own.
constexpr double kTangentStep = 1e-6;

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

}  // namespace

std::array<double, 3> actuated_at(const Mechanism& m, const Pose& pose, ActuatingMode mode) {
    return actuated_joints(m, posture_at(m, pose), mode);
}

std::vector<PathGridPoint> joint_path_grid(const Mechanism& m, const SmoothCurve& c, const TrajectoryOptions& o) {
    std::vector<double> s{0.0};
    const double scale = std::max(1.0, o.grid_per_motion / (c.length() / o.grid_step));
    for (const SmoothCurve::Piece& p : c.pieces()) {
        const int n = std::max(kMinPerPiece, static_cast<int>(std::min(kMaxPerPiece, std::ceil(scale * p.len / o.grid_step))));
        for (int j = 1; j <= n; ++j) s.push_back(j == n ? p.s0 + p.len : p.s0 + p.len * j / n);
    }
    s.back() = c.length();
    std::vector<PathGridPoint> grid(s.size());
    const double eps = kTangentStep * std::max(1.0, c.length());
    for (std::size_t i = 0; i < s.size(); ++i) {
        PathGridPoint& g = grid[i];
        g.s = s[i];
        g.qp = joint_tangent(m, c, s[i]);
        // q'' = d/ds (K du/ds): central differences of q' (one-sided at the ends).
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

}  // namespace vam::detail
