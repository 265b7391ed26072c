#include "jerk_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <nlopt.hpp>

#include "vam/kinematics/inverse_kinematics.hpp"

namespace bench {
namespace {

constexpr double kTwoPi = 6.283185307179586;
// The start motion's grid along s, and the share of the local bounds it keeps to.
constexpr int kStartSamples = 4000;
constexpr double kStartShare = 0.8;
// Samples per segment of the measured excess between the imposed points.
constexpr int kCheckSamples = 16;
// SLSQP's stopping rules per level.
constexpr double kRelativeTolerance = 1e-9;
constexpr int kMaxEvaluations = 400;
// The forward-difference step of the gradients (the variables are scaled to order one).
constexpr double kGradientStep = 1e-7;
// The path jerk's bound, in units of L / T0^3 (never reached: it keeps the box finite).
constexpr double kJerkBox = 1e5;

std::array<double, 3> joints_at(const vam::Mechanism& m, const vam::SmoothCurve& c, double s) {
    vam::Posture q;
    if (!vam::inverse_kinematics(m, c.pose(s), q)) throw std::runtime_error("jerk reference: an unreachable pose");
    return vam::actuated_joints(m, q, c.mode());
}

// The largest ratio to the limits of a joint state: max(|qdot|/v, sqrt(|qddot|/a), cbrt(|qdddot|/j)).
double ratio_to(const JerkReferenceLimits& l, const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                const Eigen::Vector3d& qddd) {
    double r = 0.0;
    for (int i = 0; i < 3; ++i)
        r = std::max({r, std::abs(qd[i]) / l.velocity[i], std::sqrt(std::abs(qdd[i]) / l.acceleration[i]),
                      std::cbrt(std::abs(qddd[i]) / l.jerk[i])});
    return r;
}

// The transcription at one level: x = (T / T0, w_0, ..., w_(N-1)), the path jerk of
// segment k being (L / T^3) w_k: s / L, sdot T / L and sddot T^2 / L at the end are then
// linear in w, so the end conditions are linear constraints.
struct Transcription {
    const JointDerivatives* path;
    JerkReferenceLimits limits;
    int segments;
    double t0;

    static constexpr int kPerSegment = 44;  // 6 jerk rows at the start, 19 rows at the middle and at the end

    double length() const { return path->length(); }
    double h(const double* x) const { return t0 * x[0] / segments; }
    double jerk_scale() const { return length() / (t0 * t0 * t0); }

    // Walks the segments, handing each sample (s, sdot, sddot, sdddot, position in the
    // segment) to `visit`; returns the final state.
    // The end state (s, sdot, sddot at unit duration) of a unit w on segment k.
    Eigen::Vector3d end_of(int k) const {
        const double d = 1.0 / segments, rest = 1.0 - (k + 1) * d;
        return {d * d * d / 6.0 + d * d / 2.0 * rest + d * rest * rest / 2.0, d * d / 2.0 + d * rest, d};
    }
    // All N jerks: the free ones (x[1 ..]) and the last three, which put the end at (1, 0, 0).
    std::vector<double> jerks(const double* x) const {
        std::vector<double> w(x + 1, x + 1 + segments - 3);
        Eigen::Vector3d target(1.0, 0.0, 0.0);
        for (int k = 0; k + 3 < segments; ++k) target -= end_of(k) * w[k];
        Eigen::Matrix3d m;
        for (int c = 0; c < 3; ++c) m.col(c) = end_of(segments - 3 + c);
        const Eigen::Vector3d last = m.partialPivLu().solve(target);
        for (int c = 0; c < 3; ++c) w.push_back(last[c]);
        return w;
    }
    int variables() const { return segments - 2; }

    template <class Visit>
    void walk(const double* x, const std::vector<double>& shares, Visit&& visit, double& s, double& v, double& a) const {
        // The jerks are those of the shape at unit duration: u = (L / T^3) w.
        const double dt = h(x), js = jerk_scale() / (x[0] * x[0] * x[0]);
        const std::vector<double> w = jerks(x);
        s = v = a = 0.0;
        for (int k = 0; k < segments; ++k) {
            const double u = js * w[k];
            for (const double share : shares) {
                const double t = share * dt;
                visit(k, share, s + t * (v + t * (a / 2.0 + t * u / 6.0)), v + t * (a + t * u / 2.0), a + t * u, u);
            }
            s += dt * (v + dt * (a / 2.0 + dt * u / 6.0));
            v += dt * (a + dt * u / 2.0);
            a += dt * u;
        }
    }

    void joint_state(double s, double v, double a, double u, Eigen::Vector3d& qd, Eigen::Vector3d& qdd,
                     Eigen::Vector3d& qddd) const {
        Eigen::Vector3d d1, d2, d3;
        path->at(std::clamp(s, 0.0, length()), d1, d2, d3);
        qd = d1 * v;
        qdd = d1 * a + d2 * (v * v);
        qddd = d1 * u + 3.0 * d2 * (v * a) + d3 * (v * v * v);
    }

    void inequalities(const double* x, double* out) const {
        const double vs = length() / t0;
        static const std::vector<double> shares{0.0, 0.5, 1.0};
        double s, v, a;
        int row = 0;
        walk(x, shares, [&](int, double share, double ss, double vv, double aa, double u) {
            Eigen::Vector3d qd, qdd, qddd;
            joint_state(ss, vv, aa, u, qd, qdd, qddd);
            for (int i = 0; i < 3; ++i) {
                out[row++] = qddd[i] / limits.jerk[i] - 1.0;
                out[row++] = -qddd[i] / limits.jerk[i] - 1.0;
            }
            if (share == 0.0) return;  // speed and acceleration: those of the segment before
            for (int i = 0; i < 3; ++i) {
                out[row++] = qd[i] / limits.velocity[i] - 1.0;
                out[row++] = -qd[i] / limits.velocity[i] - 1.0;
                out[row++] = qdd[i] / limits.acceleration[i] - 1.0;
                out[row++] = -qdd[i] / limits.acceleration[i] - 1.0;
            }
            out[row++] = -vv / vs;
        }, s, v, a);
    }

    void equalities(const double* x, double* out) const {
        double s, v, a;
        walk(x, {}, [](int, double, double, double, double, double) {}, s, v, a);
        out[0] = s / length() - 1.0;
        out[1] = v * t0 / length();
        out[2] = a * t0 * t0 / length();
    }

    double worst_ratio(const double* x) const {
        std::vector<double> shares;
        for (int k = 0; k <= kCheckSamples; ++k) shares.push_back(static_cast<double>(k) / kCheckSamples);
        double worst = 0.0, s, v, a;
        walk(x, shares, [&](int, double, double ss, double vv, double aa, double u) {
            Eigen::Vector3d qd, qdd, qddd;
            joint_state(ss, vv, aa, u, qd, qdd, qddd);
            worst = std::max(worst, ratio_to(limits, qd, qdd, qddd));
        }, s, v, a);
        return worst;
    }
};

// A vector constraint of the transcription with forward-difference gradients.
template <void (Transcription::*F)(const double*, double*) const>
void constraint(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    const auto* t = static_cast<const Transcription*>(data);
    (t->*F)(x, result);
    if (!grad) return;
    std::vector<double> xp(x, x + n), rp(m);
    for (unsigned j = 0; j < n; ++j) {
        const double step = kGradientStep * std::max(1.0, std::abs(x[j]));
        xp[j] = x[j] + step;
        (t->*F)(xp.data(), rp.data());
        xp[j] = x[j];
        for (unsigned i = 0; i < m; ++i) grad[i * n + j] = (rp[i] - result[i]) / step;
    }
}

double objective(unsigned n, const double* x, double* grad, void*) {
    if (grad) {
        std::fill(grad, grad + n, 0.0);
        grad[0] = 1.0;
    }
    return x[0];
}

}  // namespace

JointDerivatives::JointDerivatives(const vam::Mechanism& m, const vam::SmoothCurve& c, int intervals)
    : length_(c.length()), step_(c.length() / intervals) {
    // Two points beyond each end (the curve's pose is its end pose there), for the differences.
    std::vector<std::array<double, 3>> q;
    for (int k = -2; k <= intervals + 2; ++k) {
        std::array<double, 3> v = joints_at(m, c, std::clamp(k * step_, 0.0, length_));
        if (!q.empty())
            for (int i = 0; i < 3; ++i) v[i] = q.back()[i] + std::remainder(v[i] - q.back()[i], kTwoPi);
        q.push_back(v);
    }
    const double h = step_;
    for (int k = 0; k <= intervals; ++k) {
        const auto& m2 = q[k];
        const auto& m1 = q[k + 1];
        const auto& c0 = q[k + 2];
        const auto& p1 = q[k + 3];
        const auto& p2 = q[k + 4];
        Eigen::Vector3d d1, d2, d3;
        for (int i = 0; i < 3; ++i) {
            d1[i] = (p1[i] - m1[i]) / (2.0 * h);
            d2[i] = (p1[i] - 2.0 * c0[i] + m1[i]) / (h * h);
            d3[i] = (p2[i] - 2.0 * p1[i] + 2.0 * m1[i] - m2[i]) / (2.0 * h * h * h);
        }
        // At the ends the curve is extended by rest; take the one-sided values of the
        // neighbour instead (the path's derivatives, not the extension's).
        d1_.push_back(d1);
        d2_.push_back(d2);
        d3_.push_back(d3);
    }
    for (int e = 0; e < 2; ++e) {
        d1_[e] = d1_[2];
        d2_[e] = d2_[2];
        d3_[e] = d3_[2];
        d1_[intervals - e] = d1_[intervals - 2];
        d2_[intervals - e] = d2_[intervals - 2];
        d3_[intervals - e] = d3_[intervals - 2];
    }
}

void JointDerivatives::at(double s, Eigen::Vector3d& d1, Eigen::Vector3d& d2, Eigen::Vector3d& d3) const {
    const double x = std::clamp(s / step_, 0.0, static_cast<double>(d1_.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(x), d1_.size() - 2);
    const double w = x - static_cast<double>(k);
    d1 = (1.0 - w) * d1_[k] + w * d1_[k + 1];
    d2 = (1.0 - w) * d2_[k] + w * d2_[k + 1];
    d3 = (1.0 - w) * d3_[k] + w * d3_[k + 1];
}

Eigen::Vector3d JointDerivatives::max_d1() const {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (const auto& d : d1_) out = out.cwiseMax(d.cwiseAbs());
    return out;
}
Eigen::Vector3d JointDerivatives::max_d2() const {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (const auto& d : d2_) out = out.cwiseMax(d.cwiseAbs());
    return out;
}
Eigen::Vector3d JointDerivatives::max_d3() const {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (const auto& d : d3_) out = out.cwiseMax(d.cwiseAbs());
    return out;
}

double JerkReference::feasible_duration() const {
    if (levels.empty()) return start_duration;
    return levels.back().duration * std::max(1.0, levels.back().worst_ratio);
}

namespace {

// The first level's variables from a start motion sampled at the segments' ends (s / L
// at unit duration): its sddot by second differences, each jerk by the differences of
// sddot (the first variable: T / T0 = 1; then the jerks at unit duration).
std::vector<double> start_variables(const std::vector<double>& at) {
    const int n0 = static_cast<int>(at.size()) - 1;
    std::vector<double> sdd(n0 + 1, 0.0);
    for (int k = 1; k < n0; ++k) sdd[k] = (at[k + 1] - 2.0 * at[k] + at[k - 1]) * n0 * n0;
    std::vector<double> full(1 + n0);
    full[0] = 1.0;
    for (int k = 0; k < n0; ++k) full[1 + k] = n0 * (sdd[k + 1] - sdd[k]);
    return full;
}

// The speed-profile start with n0 segments; returns its duration.
double profile_start(const JointDerivatives& path, const JerkReferenceLimits& limits, int n0, std::vector<double>& full) {
    const double length = path.length();
    // The start motion: sdot^2 along s from a forward and a backward pass under a share of
    // each point's own speed bound min_i(v_i / |q'_i|, sqrt(a_i / |q''_i|), cbrt(j_i / |q'''_i|))
    // and of the path acceleration min_i a_i / |q'_i|; its time t(s) by the trapezoidal
    // rule in 1 / sdot.
    const int m = kStartSamples;
    const double ds = length / m;
    std::vector<double> cap(m + 1), acc(m + 1), x2(m + 1), ts(m + 1, 0.0);
    for (int k = 0; k <= m; ++k) {
        Eigen::Vector3d d1, d2, d3;
        path.at(k * ds, d1, d2, d3);
        double v = 1e300, a = 1e300;
        for (int i = 0; i < 3; ++i) {
            if (std::abs(d1[i]) > 0.0) {
                v = std::min(v, limits.velocity[i] / std::abs(d1[i]));
                a = std::min(a, limits.acceleration[i] / std::abs(d1[i]));
            }
            if (std::abs(d2[i]) > 0.0) v = std::min(v, std::sqrt(limits.acceleration[i] / std::abs(d2[i])));
            if (std::abs(d3[i]) > 0.0) v = std::min(v, std::cbrt(limits.jerk[i] / std::abs(d3[i])));
        }
        cap[k] = kStartShare * kStartShare * v * v;
        acc[k] = kStartShare * a;
    }
    x2[0] = 0.0;
    for (int k = 0; k < m; ++k) x2[k + 1] = std::min(cap[k + 1], x2[k] + 2.0 * acc[k] * ds);
    x2[m] = 0.0;
    for (int k = m; k-- > 0;) x2[k] = std::min(x2[k], x2[k + 1] + 2.0 * acc[k] * ds);
    for (int k = 0; k < m; ++k) ts[k + 1] = ts[k] + 2.0 * ds / (std::sqrt(x2[k]) + std::sqrt(x2[k + 1]));
    const double t0 = ts[m];
    std::vector<double> at(n0 + 1);
    for (int k = 0; k <= n0; ++k) {
        const double t = t0 * k / n0;
        const auto it = std::upper_bound(ts.begin(), ts.end(), t);
        const auto hi = static_cast<std::size_t>(std::clamp<long>(it - ts.begin(), 1, m));
        const double w = (t - ts[hi - 1]) / (ts[hi] - ts[hi - 1]);
        at[k] = std::clamp((static_cast<double>(hi - 1) + w) * ds, 0.0, length) / length;  // s / L
    }
    full = start_variables(at);
    return t0;
}

// The septic start, s = L sigma(t / T) with sigma(x) = 35 x^4 - 84 x^5 + 70 x^6 - 20 x^7
// (zero speed, acceleration and jerk at both ends), T the shortest within the limits:
// each ratio to the limits scales as 1 / T, so T is the largest ratio at T = 1.
double septic_start(const JointDerivatives& path, const JerkReferenceLimits& limits, int n0, std::vector<double>& full) {
    const double length = path.length();
    double t0 = 0.0;
    for (int k = 0; k <= kStartSamples; ++k) {
        const double x = static_cast<double>(k) / kStartSamples, y = 1.0 - x;
        const double g1 = 140.0 * x * x * x * y * y * y, g2 = 420.0 * x * x * y * y * (1.0 - 2.0 * x),
                     g3 = 840.0 * x * y * (1.0 - 5.0 * x + 5.0 * x * x);
        Eigen::Vector3d d1, d2, d3;
        path.at(length * x, d1, d2, d3);
        const double v = length * g1, a = length * g2, u = length * g3;
        t0 = std::max(t0, ratio_to(limits, d1 * v, d1 * a + d2 * (v * v), d1 * u + 3.0 * d2 * (v * a) + d3 * (v * v * v)));
    }
    std::vector<double> at(n0 + 1);
    for (int k = 0; k <= n0; ++k) {
        const double x = static_cast<double>(k) / n0;
        at[k] = x * x * x * x * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)));
    }
    full = start_variables(at);
    return t0;
}

// The levels from one start (t0 its duration, `full` its first level's variables).
JerkReference solve_levels(const JointDerivatives& path, const JerkReferenceLimits& limits,
                           const std::vector<int>& segments, double t0, std::vector<double> full) {
    JerkReference out;
    out.start_duration = t0;
    const int n0 = segments.front();
    int current = n0;
    for (const int n : segments) {
        if (n != current) {  // every segment cut into n / current equal ones, the same jerk
            const int f = n / current;
            std::vector<double> finer(1 + n);
            finer[0] = full[0];
            for (int k = 0; k < n; ++k) finer[1 + k] = full[1 + k / f];
            full = std::move(finer);
            current = n;
        }
        Transcription t{&path, limits, n, t0};
        std::vector<double> x(full.begin(), full.begin() + t.variables());
        const auto dims = static_cast<unsigned>(x.size());
        nlopt::opt opt(nlopt::LD_SLSQP, dims);
        std::vector<double> lo(dims, -kJerkBox), hi(dims, kJerkBox);
        lo[0] = 1e-3;
        hi[0] = 2.0;
        opt.set_lower_bounds(lo);
        opt.set_upper_bounds(hi);
        opt.set_min_objective(objective, nullptr);
        const std::vector<double> ineq_tol(static_cast<std::size_t>(Transcription::kPerSegment) * n, 1e-9);
        opt.add_inequality_mconstraint(constraint<&Transcription::inequalities>, &t, ineq_tol);
        opt.set_xtol_rel(kRelativeTolerance);
        opt.set_maxeval(kMaxEvaluations);
        double f = 0.0;
        JerkReferenceLevel level;
        level.segments = n;
        try {
            level.result = static_cast<int>(opt.optimize(x, f));
        } catch (const std::exception&) {
            level.result = static_cast<int>(opt.last_optimize_result());
        }
        level.evaluations = opt.get_numevals();
        level.duration = t0 * x[0];
        level.worst_ratio = t.worst_ratio(x.data());
        out.levels.push_back(level);
        const std::vector<double> w = t.jerks(x.data());
        full.assign(1, x[0]);
        full.insert(full.end(), w.begin(), w.end());
    }
    return out;
}

}  // namespace

JerkReference jerk_reference(const JointDerivatives& path, const JerkReferenceLimits& limits,
                             const std::vector<int>& segments) {
    // Both starts; the answer within the limits at the smaller duration wins.
    std::vector<double> full;
    if (segments.empty()) {
        JerkReference out;
        out.start_duration = profile_start(path, limits, 4, full);
        return out;
    }
    const double tp = profile_start(path, limits, segments.front(), full);
    JerkReference best = solve_levels(path, limits, segments, tp, full);
    const double ts = septic_start(path, limits, segments.front(), full);
    JerkReference other = solve_levels(path, limits, segments, ts, full);
    other.septic_start = true;
    return other.feasible_duration() < best.feasible_duration() ? other : best;
}

}  // namespace bench
