#include "vam/planner/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "vam/kinematics/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace vam::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void require_positive(const char* field, double v) {
    require_finite(field, v);
    if (!(v > 0.0)) throw_invalid(field, "must be positive");
}

Eigen::Vector3d pose_delta(const Pose& a, const Pose& b) {
    return {b.x - a.x, b.y - a.y, shortest_angle(a.phi, b.phi)};
}

Posture posture_at(const Mechanism& m, const Pose& p) {
    Posture q;
    if (!inverse_kinematics(m, p, q)) {
        throw Error(Error::Kind::InvalidInput, "path", reachability(m, p).describe());
    }
    return q;
}

// One rest-to-rest motion timed on a phase-plane grid in s in [0, 1].
struct TimedMotion {
    Pose a, b;
    ActuatingMode mode;
    double t0 = 0.0;
    std::vector<double> x;  // sdot^2 at s_k = k / (size - 1)
    std::vector<double> t;  // time at s_k, from t0
    double duration() const { return t.empty() ? 0.0 : t.back(); }

    double s_at(double tau) const {
        const std::size_t n = t.size() - 1;
        if (tau <= 0.0) return 0.0;
        if (tau >= t.back()) return 1.0;
        const std::size_t k = std::min<std::size_t>(
            n - 1, static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), tau) - t.begin()) - 1);
        const double ds = 1.0 / n, dt = tau - t[k];
        const double u = (x[k + 1] - x[k]) / (2.0 * ds);  // constant sddot on the interval
        const double s = k * ds + std::sqrt(x[k]) * dt + 0.5 * u * dt * dt;
        return std::clamp(s, k * ds, (k + 1) * ds);
    }
};

// Feasible sddot for sdot^2 = x: the intersection of -a <= q'_i u + q''_i x <= a.
std::pair<double, double> accel_range(const Eigen::Vector3d& qp, const Eigen::Vector3d& qpp, double x, double a) {
    double lo = -kInf, hi = kInf;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(qp[i]) > 1e-12) {
            const double b1 = (-a - qpp[i] * x) / qp[i], b2 = (a - qpp[i] * x) / qp[i];
            lo = std::max(lo, std::min(b1, b2));
            hi = std::min(hi, std::max(b1, b2));
        } else if (std::abs(qpp[i] * x) > a) {
            return {kInf, -kInf};
        }
    }
    return {lo, hi};
}

TimedMotion time_motion(const Mechanism& m, const Pose& a, const Pose& b, ActuatingMode mode,
                        const TrajectoryOptions& o) {
    TimedMotion tm;
    tm.a = a;
    tm.b = b;
    tm.mode = mode;
    const Eigen::Vector3d d = pose_delta(a, b);
    const double length = pose_distance(a, b, m.characteristic_length());
    // The cap keeps the count an int for any length: a motion that long leaves the
    // workspace, and the IK below rejects it at its first unreachable grid point.
    const int n = std::max(o.grid_per_motion, static_cast<int>(std::min(1e6, std::ceil(length / 0.002))));
    const double ds = 1.0 / n;
    const double v = o.limit_fraction * deg_to_rad(o.max_velocity_deg_s);
    const double acc = o.limit_fraction * deg_to_rad(o.max_acceleration_deg_s2);

    std::vector<Eigen::Vector3d> qp(n + 1), qpp(n + 1);
    for (int k = 0; k <= n; ++k) {
        const Posture q = posture_at(m, interpolate(a, b, k * ds));
        const auto kj = actuated_rates_jacobian(m, q, mode);
        if (!kj) throw Error(Error::Kind::InvalidInput, "path", "passes through a serial singularity");
        qp[k] = *kj * d;  // dq/ds, Eq. (8)
    }
    for (int k = 0; k <= n; ++k) {
        const int lo = std::max(0, k - 1), hi = std::min(n, k + 1);
        qpp[k] = (qp[hi] - qp[lo]) / ((hi - lo) * ds);
    }
    // Maximum-velocity curve from the velocity and the acceleration limits.
    std::vector<double> xmax(n + 1);
    for (int k = 0; k <= n; ++k) {
        const double qmax = qp[k].cwiseAbs().maxCoeff();
        double xv = qmax > 0.0 ? (v / qmax) * (v / qmax) : kInf;
        if (!std::isfinite(xv)) xv = 1e12;
        auto feasible = [&](double x) {
            const auto r = accel_range(qp[k], qpp[k], x, acc);
            return r.first <= r.second;
        };
        if (!feasible(xv)) {
            double lo = 0.0, hi = xv;
            for (int it = 0; it < 60; ++it) (feasible(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
            xv = lo;
        }
        xmax[k] = xv;
    }
    xmax[0] = xmax[n] = 0.0;  // rest to rest
    // Backward pass at maximum deceleration, forward pass at maximum acceleration.
    std::vector<double> beta(n + 1);
    beta[n] = 0.0;
    for (int k = n - 1; k >= 0; --k) {
        const double lo = accel_range(qp[k + 1], qpp[k + 1], beta[k + 1], acc).first;
        beta[k] = std::clamp(beta[k + 1] - 2.0 * ds * lo, 0.0, xmax[k]);
    }
    tm.x.assign(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
        const double hi = accel_range(qp[k], qpp[k], tm.x[k], acc).second;
        tm.x[k + 1] = std::clamp(tm.x[k] + 2.0 * ds * hi, 0.0, beta[k + 1]);
    }
    tm.t.assign(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
        const double speed = std::sqrt(tm.x[k]) + std::sqrt(tm.x[k + 1]);
        if (!(speed > 0.0)) throw Error(Error::Kind::Internal, "trajectory", "the time scaling stalls on a motion");
        tm.t[k + 1] = tm.t[k] + 2.0 * ds / speed;
    }
    return tm;
}

double unwrap(double value, double previous) {
    return value + 2.0 * kPi * std::round((previous - value) / (2.0 * kPi));
}

}  // namespace

void TrajectoryOptions::validate() const {
    require_positive("max_velocity_deg_s", max_velocity_deg_s);
    require_positive("max_acceleration_deg_s2", max_acceleration_deg_s2);
    require_finite("switch_duration_s", switch_duration_s);
    if (switch_duration_s < 0.0) throw_invalid("switch_duration_s", "must not be negative");
    require_positive("dt", dt);
    require_positive("limit_fraction", limit_fraction);
    if (limit_fraction > 1.0) throw_invalid("limit_fraction", "must not exceed 1");
    if (grid_per_motion < 10 || grid_per_motion > 1000000) throw_invalid("grid_per_motion", "must lie in [10, 1e6]");
    if (payload && !payload->allFinite()) throw_invalid("payload", "must be three finite numbers");
}

Trajectory time_parameterize(const Mechanism& m, const ModePath& path, const TrajectoryOptions& o) {
    o.validate();
    if (path.waypoints.empty()) throw_invalid("path", "has no waypoints");

    // The timeline: motions and holds (switches), back to back.
    std::vector<TimedMotion> motions;
    Trajectory out;
    double t = 0.0;
    const auto& w = path.waypoints;
    for (std::size_t i = 1; i < w.size(); ++i) {
        if (w[i].mode == w[i - 1].mode) {
            if (pose_distance(w[i - 1].pose, w[i].pose, m.characteristic_length()) == 0.0) continue;
            TimedMotion tm = time_motion(m, w[i - 1].pose, w[i].pose, w[i].mode, o);
            tm.t0 = t;
            t += tm.duration();
            motions.push_back(std::move(tm));
        } else {
            out.switches.push_back(SwitchEvent{t, t + o.switch_duration_s, w[i - 1].mode, w[i].mode, w[i].pose});
            t += o.switch_duration_s;
        }
    }
    out.duration = t;

    // Sample times: the uniform grid plus every rest instant.
    std::vector<double> times;
    const auto steps = static_cast<long long>(std::floor(t / o.dt));
    if (steps > 50'000'000) throw_invalid("dt", "gives more than 5e7 samples for this trajectory");
    for (long long j = 0; j <= steps; ++j) times.push_back(j * o.dt);
    for (const auto& tm : motions) times.push_back(tm.t0 + tm.duration());
    for (const auto& s : out.switches) {
        times.push_back(s.t_start);
        times.push_back(s.t_end);
    }
    times.push_back(t);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double x, double y) { return y - x < 1e-9; }),
                times.end());

    // Pieces in time order: motions and holds. At a shared boundary the later piece
    // speaks, so a hold's end shows the new mode and a motion's start its own mode.
    struct Piece {
        double t0;
        const TimedMotion* motion;
        const SwitchEvent* hold;
    };
    std::vector<Piece> pieces;
    {
        std::size_t mi = 0, si = 0;
        while (mi < motions.size() || si < out.switches.size()) {
            const bool take_motion =
                si >= out.switches.size() || (mi < motions.size() && motions[mi].t0 <= out.switches[si].t_start);
            if (take_motion) {
                pieces.push_back({motions[mi].t0, &motions[mi], nullptr});
                ++mi;
            } else {
                pieces.push_back({out.switches[si].t_start, nullptr, &out.switches[si]});
                ++si;
            }
        }
    }
    for (double ti : times) {
        Pose pose = w.back().pose;
        ActuatingMode mode = w.back().mode;
        const auto it = std::upper_bound(pieces.begin(), pieces.end(), ti + 1e-12,
                                         [](double x, const Piece& p) { return x < p.t0; });
        if (it != pieces.begin()) {
            const Piece& p = *(it - 1);
            if (p.motion && ti <= p.motion->t0 + p.motion->duration() + 1e-12) {
                pose = interpolate(p.motion->a, p.motion->b, p.motion->s_at(ti - p.motion->t0));
                mode = p.motion->mode;
            } else if (p.hold && ti < p.hold->t_end - 1e-12) {
                pose = p.hold->pose;
                mode = p.hold->from;
            } else if (p.hold) {
                pose = p.hold->pose;
                mode = p.hold->to;
            } else {
                pose = p.motion->b;
                mode = p.motion->mode;
            }
        } else {
            pose = w.front().pose;
            mode = w.front().mode;
        }
        TrajectorySample s;
        s.t = ti;
        s.pose = pose;
        s.mode = mode;
        const Posture q = posture_at(m, pose);
        const JointAngles ja = joint_angles(m, q);
        for (int leg = 0; leg < 3; ++leg) {
            s.alpha[leg] = ja.alpha[leg];
            s.delta[leg] = ja.delta[leg];
            s.theta[leg] = ja.absolute_distal[leg];
            if (!out.samples.empty()) {
                const TrajectorySample& prev = out.samples.back();
                s.alpha[leg] = unwrap(s.alpha[leg], prev.alpha[leg]);
                s.delta[leg] = unwrap(s.delta[leg], prev.delta[leg]);
                s.theta[leg] = unwrap(s.theta[leg], prev.theta[leg]);
            }
            s.q[leg] = mode.drives_delta(leg) ? s.delta[leg] : s.alpha[leg];
        }
        if (o.payload) {
            // Static balance by virtual work: tau^T qdot = w^T t with t = J qdot, so tau = J^T w.
            const auto j = kinematic_jacobian(m, q, mode);
            if (!j) throw Error(Error::Kind::InvalidInput, "path", "passes through a parallel singularity");
            const Eigen::Vector3d tau = j->transpose() * *o.payload;
            for (int leg = 0; leg < 3; ++leg) {
                s.torque[leg] = tau[leg];
                out.peak_torque[leg] = std::max(out.peak_torque[leg], std::abs(tau[leg]));
            }
        }
        out.samples.push_back(s);
    }
    return out;
}

}  // namespace vam::planner
