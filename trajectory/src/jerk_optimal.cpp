#include "vam/trajectory/jerk_optimal.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "vam/base/error.hpp"

namespace vam {
namespace {

// The smallest x of a grid point as a share of the start profile's largest (x > 0 keeps
// sqrt(x) and the times finite).
constexpr double kMinSpeedSquaredShare = 1e-10;
// The scale of each variable: its start value, at least this share of the largest.
constexpr double kMinScaleShare = 1e-6;
// The step of the central differences of the constraints, in the scaled variables (about
// 1 at the start).
constexpr double kDifferenceStep = 1e-6;
// SLSQP's relative tolerances on the time and on the variables, and the tolerance of the
// (normalised, squared) constraints.
constexpr double kTimeTolerance = 1e-6;
constexpr double kVariableTolerance = 1e-6;
constexpr double kConstraintTolerance = 1e-6;
// Grid points of the start profile closer than this share of the extent are merged.
constexpr double kMinSpacingShare = 1e-12;
// The speed may dip this share of the largest below zero in the rounding of the profile.
constexpr double kSpeedDip = 1e-9;
// A start profile's extent may differ from the grid's by this share.
constexpr double kExtentTolerance = 1e-9;
constexpr int kMaxIntervals = 10000;
// Knots are added inside an interval where the path varies by more than this share of a
// limit from its interpolation between the knots (refine_knots), for at most this many rounds.
constexpr double kSplitShare = 0.05;
constexpr int kRefineRounds = 8;
constexpr int kMaxEvaluations = 100000;

struct SpeedLimits {
    Eigen::Vector3d v, a, j;
};

// The discretised problem: the grid of s, the path's derivatives there, the limits.
struct SpeedProblem {
    int n = 0;  // intervals
    std::vector<double> s, ds;
    std::vector<Eigen::Vector3d> qp, qpp, qppp;
    SpeedLimits limits;
    std::vector<double> scale;  // x_k = scale_k y_k for k = 1 .. n - 1 (variable k - 1)

    int constraints() const { return 3 * (n - 1) + 6 * n; }
};

// The motion of a speed profile x on the grid.
struct SpeedMotion {
    std::vector<double> x, v, dt, a, jerk;
};

void derive_motion(const SpeedProblem& p, const double* y, SpeedMotion& m) {
    const int n = p.n;
    m.x.assign(n + 1, 0.0);
    for (int k = 1; k < n; ++k) m.x[k] = p.scale[k] * y[k - 1];
    m.v.resize(n + 1);
    for (int k = 0; k <= n; ++k) m.v[k] = std::sqrt(std::max(0.0, m.x[k]));
    m.dt.resize(n);
    m.dt[0] = 3.0 * p.ds[0] / m.v[1];
    m.dt[n - 1] = 3.0 * p.ds[n - 1] / m.v[n - 1];
    for (int k = 1; k < n - 1; ++k) m.dt[k] = 2.0 * p.ds[k] / (m.v[k] + m.v[k + 1]);
    m.a.assign(n + 1, 0.0);
    m.a[1] = 2.0 * m.v[1] / m.dt[0];
    m.a[n - 1] = -2.0 * m.v[n - 1] / m.dt[n - 1];
    for (int k = 2; k < n - 1; ++k) {
        const double h0 = p.ds[k - 1], h1 = p.ds[k];
        m.a[k] = 0.5 * (h0 * h0 * (m.x[k + 1] - m.x[k]) + h1 * h1 * (m.x[k] - m.x[k - 1])) / (h0 * h1 * (h0 + h1));
    }
    m.jerk.resize(n);
    for (int k = 0; k < n; ++k) m.jerk[k] = (m.a[k + 1] - m.a[k]) / m.dt[k];
}

// The joint acceleration and jerk over their limits (signed ratios): acceleration at the
// inner points, jerk at both ends of every interval. Also the largest magnitude of each.
void limit_ratios(const SpeedProblem& p, const SpeedMotion& m, double* out, double& acceleration, double& jerk) {
    const int n = p.n;
    acceleration = jerk = 0.0;
    int c = 0;
    for (int k = 1; k < n; ++k)
        for (int i = 0; i < 3; ++i) {
            const double r = (p.qp[k][i] * m.a[k] + p.qpp[k][i] * m.x[k]) / p.limits.a[i];
            out[c++] = r;
            acceleration = std::max(acceleration, std::abs(r));
        }
    for (int k = 0; k < n; ++k)
        for (int e = k; e <= k + 1; ++e)
            for (int i = 0; i < 3; ++i) {
                const double v = m.v[e];
                const double r =
                    (p.qppp[e][i] * v * v * v + 3.0 * p.qpp[e][i] * v * m.a[e] + p.qp[e][i] * m.jerk[k]) / p.limits.j[i];
                out[c++] = r;
                jerk = std::max(jerk, std::abs(r));
            }
}

double motion_time(const SpeedMotion& m) {
    double t = 0.0;
    for (const double d : m.dt) t += d;
    return t;
}

// The optimisation's state: the problem, scratch space, and the best point seen (the
// smallest time times the dilation its excess calls for).
struct SpeedSearch {
    const SpeedProblem* p = nullptr;
    SpeedMotion motion;
    std::vector<double> r, r_plus, r_minus, y_step;
    std::vector<double> best_y;
    double best_merit = std::numeric_limits<double>::infinity();

    void consider(const double* y) {
        double ra = 0.0, rj = 0.0;
        derive_motion(*p, y, motion);
        limit_ratios(*p, motion, r.data(), ra, rj);
        const double merit = motion_time(motion) * std::max({1.0, std::sqrt(ra), std::cbrt(rj)});
        if (std::isfinite(merit) && merit < best_merit) {
            best_merit = merit;
            best_y.assign(y, y + p->n - 1);
        }
    }
};

double speed_objective(unsigned n_var, const double* y, double* grad, void* data) {
    SpeedSearch& search = *static_cast<SpeedSearch*>(data);
    const SpeedProblem& p = *search.p;
    search.consider(y);
    const SpeedMotion& m = search.motion;
    if (grad) {
        // dT/dy_j = sum over the intervals of d dt / d v_j * d v_j / d x_j * scale_j.
        std::fill(grad, grad + n_var, 0.0);
        const int n = p.n;
        std::vector<double> dv(n + 1, 0.0);
        dv[1] += -3.0 * p.ds[0] / (m.v[1] * m.v[1]);
        dv[n - 1] += -3.0 * p.ds[n - 1] / (m.v[n - 1] * m.v[n - 1]);
        for (int k = 1; k < n - 1; ++k) {
            const double sum = m.v[k] + m.v[k + 1];
            const double d = -2.0 * p.ds[k] / (sum * sum);
            dv[k] += d;
            dv[k + 1] += d;
        }
        for (int k = 1; k < n; ++k) grad[k - 1] = dv[k] / (2.0 * m.v[k]) * p.scale[k];
    }
    return motion_time(m);
}

// The constraints r^2 - 1 <= 0, their gradients by central differences (each variable
// moves only the constraints near its grid point, but all are recomputed: O(n) each).
void speed_constraints(unsigned n_con, double* result, unsigned n_var, const double* y, double* grad, void* data) {
    SpeedSearch& search = *static_cast<SpeedSearch*>(data);
    const SpeedProblem& p = *search.p;
    double ra = 0.0, rj = 0.0;
    derive_motion(p, y, search.motion);
    limit_ratios(p, search.motion, search.r.data(), ra, rj);
    for (unsigned c = 0; c < n_con; ++c) result[c] = search.r[c] * search.r[c] - 1.0;
    if (!grad) return;
    std::fill(grad, grad + static_cast<std::size_t>(n_con) * n_var, 0.0);
    search.y_step.assign(y, y + n_var);
    for (unsigned j = 0; j < n_var; ++j) {
        const double h = kDifferenceStep * std::max(1.0, std::abs(y[j]));
        search.y_step[j] = y[j] + h;
        derive_motion(p, search.y_step.data(), search.motion);
        limit_ratios(p, search.motion, search.r_plus.data(), ra, rj);
        search.y_step[j] = std::max(0.0, y[j] - h);
        const double lo = search.y_step[j];
        derive_motion(p, search.y_step.data(), search.motion);
        limit_ratios(p, search.motion, search.r_minus.data(), ra, rj);
        search.y_step[j] = y[j];
        const double width = y[j] + h - lo;
        // Only the constraints within reach of grid point j + 1 change.
        const int k = static_cast<int>(j) + 1;
        auto fill = [&](int c) {
            const double d = (search.r_plus[c] * search.r_plus[c] - search.r_minus[c] * search.r_minus[c]) / width;
            grad[static_cast<std::size_t>(c) * n_var + j] = d;
        };
        for (int q = std::max(1, k - 1); q <= std::min(p.n - 1, k + 1); ++q)
            for (int i = 0; i < 3; ++i) fill(3 * (q - 1) + i);
        for (int q = std::max(0, k - 2); q <= std::min(p.n - 1, k + 1); ++q)
            for (int e = 0; e < 6; ++e) fill(3 * (p.n - 1) + 6 * q + e);
    }
}

void check_joint_limit(const Eigen::Vector3d& l, const char* name) {
    for (int i = 0; i < 3; ++i)
        if (!(l[i] > 0.0) || !std::isfinite(l[i]))
            throw Error(Error::Kind::InvalidInput, std::string(name) + "[" + std::to_string(i) + "]",
                        "must be positive and finite");
}

// The path's derivatives at s by linear interpolation of the grid.
void interpolate_path(const std::vector<PathGridPoint>& grid, double s, Eigen::Vector3d& qp, Eigen::Vector3d& qpp,
                 Eigen::Vector3d& qppp) {
    const auto it = std::lower_bound(grid.begin(), grid.end(), s, [](const PathGridPoint& g, double v) { return g.s < v; });
    const std::size_t hi = std::clamp<std::size_t>(static_cast<std::size_t>(it - grid.begin()), 1, grid.size() - 1);
    const PathGridPoint& a = grid[hi - 1];
    const PathGridPoint& b = grid[hi];
    const double w = std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0);
    qp = (1.0 - w) * a.qp + w * b.qp;
    qpp = (1.0 - w) * a.qpp + w * b.qpp;
    qppp = (1.0 - w) * a.qppp + w * b.qppp;
}

// Knots added where the path varies between two knots more than their linear
// interpolation follows: an interval is split at the grid point inside where the joint
// acceleration and jerk terms of q'' and q''' at the start profile's speed, x q'' and
// x^(3/2) q''' + 3 sqrt(x) sddot q'', differ most from those interpolated, when that
// difference exceeds kSplitShare of a limit; at most `budget` knots in all; x at a new
// knot by linear interpolation in s.
void refine_knots(const std::vector<PathGridPoint>& grid, const SpeedLimits& l, int budget, std::vector<double>& s,
                  std::vector<double>& x) {
    for (int round = 0; round < kRefineRounds && budget > 0; ++round) {
        std::vector<double> s2{s.front()}, x2{x.front()};
        bool split = false;
        for (std::size_t k = 0; k + 1 < s.size(); ++k) {
            const auto lo = std::upper_bound(grid.begin(), grid.end(), s[k], [](double v, const PathGridPoint& g) { return v < g.s; });
            const auto hi = std::lower_bound(grid.begin(), grid.end(), s[k + 1], [](const PathGridPoint& g, double v) { return g.s < v; });
            Eigen::Vector3d p0, pp0, ppp0, p1, pp1, ppp1;
            interpolate_path(grid, s[k], p0, pp0, ppp0);
            interpolate_path(grid, s[k + 1], p1, pp1, ppp1);
            const double ds = s[k + 1] - s[k], sddot = (x[k + 1] - x[k]) / (2.0 * ds);
            double worst = 0.0, at = 0.0;
            for (auto it = lo; it < hi; ++it) {
                const double w = (it->s - s[k]) / ds, xs = x[k] + w * (x[k + 1] - x[k]), v = std::sqrt(std::max(0.0, xs));
                const Eigen::Vector3d dpp = it->qpp - ((1.0 - w) * pp0 + w * pp1);
                const Eigen::Vector3d dppp = it->qppp - ((1.0 - w) * ppp0 + w * ppp1);
                for (int i = 0; i < 3; ++i) {
                    const double e = std::max(std::abs(dpp[i]) * xs / l.a[i],
                                              (std::abs(dppp[i]) * xs * v + 3.0 * std::abs(dpp[i] * v * sddot)) / l.j[i]);
                    if (e > worst) {
                        worst = e;
                        at = it->s;
                    }
                }
            }
            if (budget > 0 && worst > kSplitShare && at > s[k] && at < s[k + 1]) {
                s2.push_back(at);
                x2.push_back(x[k] + (x[k + 1] - x[k]) * (at - s[k]) / ds);
                --budget;
                split = true;
            }
            s2.push_back(s[k + 1]);
            x2.push_back(x[k + 1]);
        }
        s.swap(s2);
        x.swap(x2);
        if (!split) break;
    }
}

// The piecewise-cubic profile of the speeds x on the grid (jerk_optimal.hpp).
TimeScaling cubic_profile_of(const SpeedProblem& p, const SpeedMotion& m) {
    const int n = p.n;
    std::vector<double> a = m.a;
    // The least squares change of the inner accelerations that brings the trapezoidal
    // integral of sddot (the speed at the end) to zero.
    double end_speed = 0.0, weights = 0.0;
    std::vector<double> c(n + 1, 0.0);
    for (int k = 1; k < n; ++k) {
        c[k] = 0.5 * (m.dt[k - 1] + m.dt[k]);
        end_speed += c[k] * a[k];
        weights += c[k] * c[k];
    }
    for (int k = 1; k < n; ++k) a[k] -= end_speed / weights * c[k];
    double vmax = 0.0;
    for (const double v : m.v) vmax = std::max(vmax, v);
    std::vector<JerkSegment> segments;
    segments.reserve(n);
    double t = 0.0, s = 0.0, v = 0.0;
    for (int k = 0; k < n; ++k) {
        const double dt = m.dt[k], jerk = (a[k + 1] - a[k]) / dt;
        segments.push_back({t, s, v, a[k], jerk});
        // The lowest speed on the segment: at its ends or where sddot = 0 inside.
        double low = std::min(v, v + dt * (a[k] + a[k + 1]) / 2.0);
        if (jerk != 0.0) {
            const double tau = -a[k] / jerk;
            if (tau > 0.0 && tau < dt) low = std::min(low, v + a[k] * tau + jerk * tau * tau / 2.0);
        }
        if (low < -kSpeedDip * vmax)
            throw Error(Error::Kind::Internal, "trajectory", "the optimised path speed does not stay positive");
        s += dt * (v + dt * (a[k] / 2.0 + dt * jerk / 6.0));
        v += dt * (a[k] + a[k + 1]) / 2.0;
        t += dt;
    }
    if (!(s > 0.0) || !std::isfinite(s) || !std::isfinite(t))
        throw Error(Error::Kind::Internal, "trajectory", "the optimised profile does not advance");
    // Scaled to the extent: s, sdot, sddot and the jerk all by the same factor.
    const double f = p.s.back() / s;
    for (JerkSegment& g : segments) {
        g.s0 *= f;
        g.v0 *= f;
        g.a0 *= f;
        g.jerk *= f;
    }
    return TimeScaling::from_jerk_segments(std::move(segments), p.s.back(), t);
}

struct NloptDeleter {
    void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

}  // namespace

TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const TimeScaling& start,
                                   const Eigen::Vector3d& max_velocity, const Eigen::Vector3d& max_acceleration,
                                   const Eigen::Vector3d& max_jerk, const JerkOptimisation& options) {
    check_joint_limit(max_velocity, "max_velocity");
    check_joint_limit(max_acceleration, "max_acceleration");
    check_joint_limit(max_jerk, "max_jerk");
    if (grid.size() < 2) throw Error(Error::Kind::InvalidInput, "grid", "needs at least two points");
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const PathGridPoint& g = grid[i];
        if (!std::isfinite(g.s) || !g.qp.allFinite() || !g.qpp.allFinite() || !g.qppp.allFinite())
            throw Error(Error::Kind::InvalidInput, "grid", "is not finite at point " + std::to_string(i));
        if (i > 0 && !(g.s > grid[i - 1].s))
            throw Error(Error::Kind::InvalidInput, "grid", "s does not increase at point " + std::to_string(i));
    }
    if (options.intervals < 4 || options.intervals > kMaxIntervals)
        throw Error(Error::Kind::InvalidInput, "intervals", "must be within 4 .. " + std::to_string(kMaxIntervals));
    if (options.max_evaluations < 0 || options.max_evaluations > kMaxEvaluations)
        throw Error(Error::Kind::InvalidInput, "max_evaluations",
                    "must be within 0 .. " + std::to_string(kMaxEvaluations));
    const double s0 = grid.front().s, extent = grid.back().s - s0;
    const double duration = start.duration();
    if (!(duration > 0.0) || !std::isfinite(duration) ||
        std::abs(start.s_at(duration) - grid.back().s) > kExtentTolerance * std::max(1.0, extent))
        throw Error(Error::Kind::InvalidInput, "start", "must be a rest-to-rest profile of the grid's extent");

    // The grid: equal times of the start profile.
    SpeedProblem p;
    p.limits = {max_velocity, max_acceleration, max_jerk};
    std::vector<double> x0;
    p.s.push_back(s0);
    x0.push_back(0.0);
    for (int k = 1; k < options.intervals; ++k) {
        const double t = duration * k / options.intervals;
        const double s = start.s_at(t);
        if (!(s > p.s.back() + kMinSpacingShare * extent) || !(s < grid.back().s - kMinSpacingShare * extent)) continue;
        double sdot = 0.0, sddot = 0.0;
        start.rates_at(t, sdot, sddot);
        p.s.push_back(s);
        x0.push_back(sdot * sdot);
    }
    p.s.push_back(grid.back().s);
    x0.push_back(0.0);
    refine_knots(grid, p.limits, options.intervals, p.s, x0);
    p.n = static_cast<int>(p.s.size()) - 1;
    if (p.n < 4) throw Error(Error::Kind::Internal, "trajectory", "the start profile leaves too few grid points");
    const int n = p.n;
    for (int k = 0; k < n; ++k) p.ds.push_back(p.s[k + 1] - p.s[k]);
    p.qp.resize(n + 1);
    p.qpp.resize(n + 1);
    p.qppp.resize(n + 1);
    for (int k = 0; k <= n; ++k) interpolate_path(grid, p.s[k], p.qp[k], p.qpp[k], p.qppp[k]);

    // The variables x_1 .. x_(n-1), scaled by their start values, within the speed limit.
    const double x_largest = *std::max_element(x0.begin(), x0.end());
    if (!(x_largest > 0.0)) throw Error(Error::Kind::InvalidInput, "start", "does not move");
    p.scale.assign(n + 1, 1.0);
    std::vector<double> y(n - 1), lower(n - 1), upper(n - 1);
    for (int k = 1; k < n; ++k) {
        double bound = HUGE_VAL;
        for (int i = 0; i < 3; ++i) {
            const double q = std::abs(p.qp[k][i]);
            if (q > 0.0) bound = std::min(bound, (max_velocity[i] / q) * (max_velocity[i] / q));
        }
        const double lo = kMinSpeedSquaredShare * x_largest;
        p.scale[k] = std::max(x0[k], kMinScaleShare * x_largest);
        lower[k - 1] = lo / p.scale[k];
        upper[k - 1] = std::max(lower[k - 1], bound / p.scale[k]);
        y[k - 1] = std::clamp(x0[k] / p.scale[k], lower[k - 1], upper[k - 1]);
    }

    SpeedSearch search;
    search.p = &p;
    const int m = p.constraints();
    search.r.resize(m);
    search.r_plus.resize(m);
    search.r_minus.resize(m);
    search.consider(y.data());
    if (options.max_evaluations > 0) {
        const std::unique_ptr<nlopt_opt_s, NloptDeleter> opt(nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n - 1)));
        if (!opt) throw Error(Error::Kind::Internal, "trajectory", "the optimiser could not be created");
        const std::vector<double> tolerances(m, kConstraintTolerance);
        nlopt_set_lower_bounds(opt.get(), lower.data());
        nlopt_set_upper_bounds(opt.get(), upper.data());
        nlopt_set_min_objective(opt.get(), speed_objective, &search);
        nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(m), speed_constraints, &search, tolerances.data());
        nlopt_set_maxeval(opt.get(), options.max_evaluations);
        nlopt_set_ftol_rel(opt.get(), kTimeTolerance);
        nlopt_set_xtol_rel(opt.get(), kVariableTolerance);
        double time = 0.0;
        std::vector<double> y_opt = y;
        nlopt_optimize(opt.get(), y_opt.data(), &time);  // any outcome: the best point seen is kept
        search.consider(y_opt.data());
    }
    derive_motion(p, search.best_y.data(), search.motion);
    return cubic_profile_of(p, search.motion);
}

}  // namespace vam
