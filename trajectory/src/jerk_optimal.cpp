#include "vam/trajectory/jerk_optimal.hpp"

#include <nlopt.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "vam/base/error.hpp"

namespace vam {
namespace {

// The smallest x of a knot as a share of the start profile's largest (x > 0 keeps sqrt(x)
// and the times finite).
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
// Knots closer than this share of the extent are merged.
constexpr double kMinSpacingShare = 1e-9;
// The speed may dip this share of the largest below zero in the rounding of the profile.
constexpr double kSpeedDip = 1e-9;
// A junction is the grid point within this share of the extent of it.
constexpr double kJunctionMatch = 1e-12;
// A start profile's extent may differ from the grid's by this share.
constexpr double kExtentTolerance = 1e-9;
// The start profile is read at this many equal times (its sdot^2 at a knot: interpolated
// in s between them).
constexpr int kStartSamples = 2000;
// Pieces shorter than this share of the extent are not subdivided (two blends that share
// a whole segment leave a rounding-sized line between them).
constexpr double kMinPieceShare = 1e-6;
constexpr int kMaxIntervals = 10000;
constexpr int kMaxPerPiece = 1000;
// Knots are added inside an interval where the path varies by more than this share of a
// limit from its interpolation between the knots (refine_knots), for at most this many
// rounds.
constexpr double kSplitShare = 0.05;
constexpr int kRefineRounds = 8;
constexpr int kMaxEvaluations = 100000;
// A problem of more than kWindowFrom variables is optimised on windows of kWindow
// variables (jerk_optimised_scaling): SLSQP's subproblem grows as the square of the
// constraints, and a long curve with many blends has 150-200 knots.
constexpr int kWindowFrom = 96;
constexpr int kWindow = 48;

struct SpeedLimits {
    Eigen::Vector3d v, a, j;
};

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
            const auto lo = std::upper_bound(grid.begin(), grid.end(), s[k],
                                             [](double v, const PathGridPoint& g) { return v < g.s; });
            const auto hi = std::lower_bound(grid.begin(), grid.end(), s[k + 1],
                                             [](const PathGridPoint& g, double v) { return g.s < v; });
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

// The path's q', q'', q''' at one s.
struct PathState {
    Eigen::Vector3d qp, qpp, qppp;
};

// The discretised problem: the knots, the path's derivatives there, the limits.
struct SpeedProblem {
    int n = 0;  // intervals
    std::vector<double> s, ds;
    const std::vector<PathGridPoint>* grid = nullptr;
    std::vector<char> junction;  // per grid point: a junction of two pieces
    // The path at each knot, from the left and from the right (q''' jumps at a junction).
    std::vector<PathState> left, right;
    SpeedLimits limits;
    std::vector<double> scale;  // x_k = scale_k y_k for k = 1 .. n - 1 (variable k - 1)

    static constexpr int kReads = 5;                 // the states read on each interval
    static constexpr int kPerInterval = kReads + 2;  // the jerk at each, acceleration, speed
    int constraints() const { return kPerInterval * n; }
};

// An inner interval is read at these shares of its extent (the constraints), and timed
// by three-point Gauss quadrature on each of its quarters (the same quarters are the
// profile's pieces).
constexpr double kReadShares[] = {0.0, 0.25, 0.5, 0.75, 1.0};
constexpr int kQuarters = 4;
// Between two knots x may not fall below this share of the smaller of its two ends (a
// deeper dip is no motion the knots resolve); the quadrature reads x at least at
// kQuadratureFloor of it, so that a point beyond that bound still has a finite time.
constexpr double kDipShare = 0.1;
constexpr double kQuadratureFloor = 0.01;

double speed_of(double x) { return std::sqrt(std::max(0.0, x)); }

// dx/ds at inner knot k: the three-point difference on the uneven knots; at knots 1 and
// n - 1 the slope that the constant-jerk motion from (to) rest has there.
double knot_slope(const SpeedProblem& p, const double* x, int k) {
    if (k == 1) return 4.0 * x[1] / (3.0 * p.ds[0]);
    if (k == p.n - 1) return -4.0 * x[k] / (3.0 * p.ds[k]);
    const double h0 = p.ds[k - 1], h1 = p.ds[k];
    return (h0 * h0 * (x[k + 1] - x[k]) + h1 * h1 * (x[k] - x[k - 1])) / (h0 * h1 * (h0 + h1));
}

// The cubic Hermite x(s) of an inner interval: x, dx/ds and d2x/ds2 at share u.
struct Hermite {
    double x0, x1, m0, m1, h;
    void at(double u, double& x, double& d1, double& d2) const {
        const double u2 = u * u, u3 = u2 * u;
        x = (2 * u3 - 3 * u2 + 1) * x0 + (u3 - 2 * u2 + u) * h * m0 + (-2 * u3 + 3 * u2) * x1 + (u3 - u2) * h * m1;
        d1 = ((6 * u2 - 6 * u) * x0 + (3 * u2 - 4 * u + 1) * h * m0 + (-6 * u2 + 6 * u) * x1 +
              (3 * u2 - 2 * u) * h * m1) /
             h;
        d2 = ((12 * u - 6) * x0 + (6 * u - 4) * h * m0 + (-12 * u + 6) * x1 + (6 * u - 2) * h * m1) / (h * h);
    }
    // The time from share u0 to u1 (three-point Gauss).
    double time(double u0, double u1) const {
        static const double nodes[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
        static const double weights[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
        const double floor = kQuadratureFloor * std::min(x0, x1);
        double t = 0.0;
        for (int q = 0; q < 3; ++q) {
            double x, d1, d2;
            at(u0 + (u1 - u0) * nodes[q], x, d1, d2);
            t += weights[q] / std::sqrt(std::max(x, floor));
        }
        return t * (u1 - u0) * h;
    }
};

Hermite hermite_of(const SpeedProblem& p, const double* x, int k) {
    return {x[k], x[k + 1], knot_slope(p, x, k), knot_slope(p, x, k + 1), p.ds[k]};
}

// The time of interval k.
double interval_time(const SpeedProblem& p, const double* x, int k) {
    if (k == 0) return 3.0 * p.ds[0] / speed_of(x[1]);
    if (k == p.n - 1) return 3.0 * p.ds[k] / speed_of(x[k]);
    const Hermite hm = hermite_of(p, x, k);
    double t = 0.0;
    for (int q = 0; q < kQuarters; ++q)
        t += hm.time(static_cast<double>(q) / kQuarters, static_cast<double>(q + 1) / kQuarters);
    return t;
}

// The largest ratios of interval k to the limits: jerk, acceleration, speed (within the
// velocity limit), and how far x dips below kDipShare of its ends (> 0: too far).
struct IntervalRatios {
    double jerk[SpeedProblem::kReads] = {}, acceleration[SpeedProblem::kReads] = {},
           velocity[SpeedProblem::kReads] = {}, dip[SpeedProblem::kReads] = {-1.0, -1.0, -1.0, -1.0, -1.0};
    double max_jerk() const { return *std::max_element(jerk, jerk + SpeedProblem::kReads); }
    double max_acceleration() const { return *std::max_element(acceleration, acceleration + SpeedProblem::kReads); }
    double max_velocity() const { return *std::max_element(velocity, velocity + SpeedProblem::kReads); }
    double max_dip() const { return *std::max_element(dip, dip + SpeedProblem::kReads); }
};

// The path at s, from the right (side > 0) or the left of s: linear between the grid
// points, except q''' on a grid step next to a junction, which is the value at the step's
// other end (the grid's q''' at a junction, by differences across it, is neither side's).
PathState read_path(const std::vector<PathGridPoint>& grid, const std::vector<char>& junction, double s, int side) {
    const auto it = std::lower_bound(grid.begin(), grid.end(), s, [](const PathGridPoint& g, double v) { return g.s < v; });
    std::size_t hi = std::clamp<std::size_t>(static_cast<std::size_t>(it - grid.begin()), 1, grid.size() - 1);
    if (side > 0 && hi + 1 < grid.size() && grid[hi].s == s) ++hi;
    const PathGridPoint& a = grid[hi - 1];
    const PathGridPoint& b = grid[hi];
    const double w = std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0);
    PathState out{(1.0 - w) * a.qp + w * b.qp, (1.0 - w) * a.qpp + w * b.qpp, (1.0 - w) * a.qppp + w * b.qppp};
    const bool ja = !junction.empty() && junction[hi - 1], jb = !junction.empty() && junction[hi];
    if (ja && !jb) out.qppp = b.qppp;
    if (jb && !ja) out.qppp = a.qppp;
    return out;
}

// One state of the motion (sdot v, sddot a, sdddot jerk) at s against the limits: at a
// knot (`knot`) the path from `side` of it, elsewhere read from the grid.
void add_state(const SpeedProblem& p, double s, int knot, int side, double v, double a, double jerk, int read,
               IntervalRatios& r) {
    const bool inner = read > 0 && read + 1 < SpeedProblem::kReads;
    const PathState path =
        knot >= 0 ? (side > 0 ? p.right[knot] : p.left[knot]) : read_path(*p.grid, p.junction, s, 1);
    const Eigen::Vector3d &qp = path.qp, &qpp = path.qpp, &qppp = path.qppp;
    const SpeedLimits& l = p.limits;
    for (int i = 0; i < 3; ++i) {
        r.acceleration[read] = std::max(r.acceleration[read], std::abs(qp[i] * a + qpp[i] * v * v) / l.a[i]);
        r.jerk[read] = std::max(r.jerk[read], std::abs(qppp[i] * v * v * v + 3.0 * qpp[i] * v * a + qp[i] * jerk) / l.j[i]);
        if (inner) r.velocity[read] = std::max(r.velocity[read], std::abs(qp[i] * v) / l.v[i]);
    }
}

void interval_ratios(const SpeedProblem& p, const double* x, int k, IntervalRatios& r) {
    r = IntervalRatios{};
    const int n = p.n;
    if (k == 0 || k == n - 1) {
        // Constant path jerk from (to) rest: s = J t^3 / 6 from the rest end.
        const double dt = interval_time(p, x, k), v_end = speed_of(x[k == 0 ? 1 : k]);
        const double jerk = 2.0 * v_end / (dt * dt);
        for (int read = 0; read < SpeedProblem::kReads; ++read) {
            const double f = kReadShares[read];
            const double t = f * dt;  // from the rest end
            const double s = k == 0 ? p.s[0] + jerk * t * t * t / 6.0 : p.s[n] - jerk * t * t * t / 6.0;
            const int knot = f == 0.0 ? (k == 0 ? 0 : n) : f == 1.0 ? (k == 0 ? 1 : n - 1) : -1;
            const int side = (k == 0) == (f == 0.0) ? 1 : -1;  // the interval's own side of its knots
            add_state(p, s, knot, side, jerk * t * t / 2.0, k == 0 ? jerk * t : -jerk * t, jerk, read, r);
        }
        return;
    }
    const Hermite hm = hermite_of(p, x, k);
    const double low = std::min(hm.x0, hm.x1), mean = 0.5 * (hm.x0 + hm.x1);
    for (int read = 0; read < SpeedProblem::kReads; ++read) {
        const double u = kReadShares[read];
        double xs, d1, d2;
        hm.at(u, xs, d1, d2);
        const double v = speed_of(xs);
        const bool inner = u > 0.0 && u < 1.0;
        const int knot = u == 0.0 ? k : u == 1.0 ? k + 1 : -1;
        add_state(p, p.s[k] + u * hm.h, knot, u == 0.0 ? 1 : -1, v, d1 / 2.0, d2 * v / 2.0, read, r);
        if (inner) r.dip[read] = (kDipShare * low - xs) / mean;
    }
}

// The constraints of interval k, each <= 0 within the limits.
void interval_constraints(const IntervalRatios& r, double* out) {
    for (int e = 0; e < SpeedProblem::kReads; ++e) out[e] = r.jerk[e] * r.jerk[e] - 1.0;
    const double a = r.max_acceleration(), v = r.max_velocity();
    out[SpeedProblem::kReads] = a * a - 1.0;
    out[SpeedProblem::kReads + 1] = std::max(v * v - 1.0, r.max_dip());
}

// The optimisation's state: the problem, every variable, the window being optimised
// (variables first .. first + count - 1, the intervals lo .. hi they move), the time of
// the intervals outside it (fixed while it is optimised), scratch space, and the
// window's best point seen (the smallest time of the whole profile times the dilation
// that the window's own excess calls for).
struct SpeedSearch {
    const SpeedProblem* p = nullptr;
    std::vector<double> x, lower, y_all;
    int first = 0, count = 0, lo = 0, hi = 0;
    double out_time = 0.0;
    std::vector<double> best_y;
    double best_merit = std::numeric_limits<double>::infinity();

    void window(int f, int c) {
        const int n = p->n;
        first = f;
        count = c;
        lo = std::max(0, f - 1);
        hi = std::min(n - 1, f + c + 1);
        x.assign(n + 1, 0.0);
        for (int k = 1; k < n; ++k) x[k] = p->scale[k] * y_all[k - 1];
        out_time = 0.0;
        for (int k = 0; k < n; ++k)
            if (k < lo || k > hi) out_time += interval_time(*p, x.data(), k);
        best_y.clear();
        best_merit = std::numeric_limits<double>::infinity();
    }
    int constraints() const { return SpeedProblem::kPerInterval * (hi - lo + 1); }
    void set(const double* y) {
        for (int j = 0; j < count; ++j) x[first + j + 1] = p->scale[first + j + 1] * y[j];
    }
    // The total time, the window's constraints into `out` (when given), and the merit of
    // y kept.
    double evaluate(const double* y, double* out) {
        set(y);
        double time = out_time, rj = 0.0, ra = 0.0, rv = 0.0, dip = -1.0;
        IntervalRatios r;
        for (int k = lo; k <= hi; ++k) {
            interval_ratios(*p, x.data(), k, r);
            time += interval_time(*p, x.data(), k);
            rj = std::max(rj, r.max_jerk());
            ra = std::max(ra, r.max_acceleration());
            rv = std::max(rv, r.max_velocity());
            dip = std::max(dip, r.max_dip());
            if (out) interval_constraints(r, out + SpeedProblem::kPerInterval * (k - lo));
        }
        const double merit = dip > 0.0 ? HUGE_VAL : time * std::max({1.0, rv, std::sqrt(ra), std::cbrt(rj)});
        if (std::isfinite(merit) && merit < best_merit) {
            best_merit = merit;
            best_y.assign(y, y + count);
        }
        return time;
    }
};

// The intervals that x_k moves: k - 2 .. k + 1 (through the slopes at k - 1, k, k + 1).
void reach_of(const SpeedProblem& p, int k, int& lo, int& hi) {
    lo = std::max(0, k - 2);
    hi = std::min(p.n - 1, k + 1);
}

// The step of variable j's central differences, and its ends within the bounds.
void difference_step(const SpeedSearch& search, const double* y, unsigned j, double& y_lo, double& y_hi) {
    const double h = kDifferenceStep * std::max(1.0, std::abs(y[j]));
    y_hi = y[j] + h;
    y_lo = std::max(search.lower[search.first + j], y[j] - h);
}

double speed_objective(unsigned n_var, const double* y, double* grad, void* data) {
    SpeedSearch& search = *static_cast<SpeedSearch*>(data);
    const SpeedProblem& p = *search.p;
    const double time = search.evaluate(y, nullptr);
    if (grad) {
        std::vector<double>& x = search.x;
        for (unsigned j = 0; j < n_var; ++j) {
            const int k = search.first + static_cast<int>(j) + 1;
            int lo, hi;
            reach_of(p, k, lo, hi);
            double y_lo, y_hi;
            difference_step(search, y, j, y_lo, y_hi);
            double t_plus = 0.0, t_minus = 0.0;
            x[k] = p.scale[k] * y_hi;
            for (int q = lo; q <= hi; ++q) t_plus += interval_time(p, x.data(), q);
            x[k] = p.scale[k] * y_lo;
            for (int q = lo; q <= hi; ++q) t_minus += interval_time(p, x.data(), q);
            x[k] = p.scale[k] * y[j];
            grad[j] = (t_plus - t_minus) / (y_hi - y_lo);
        }
    }
    return time;
}

// The constraints, their gradients by central differences over the intervals each
// variable moves.
void speed_constraints(unsigned n_con, double* result, unsigned n_var, const double* y, double* grad, void* data) {
    SpeedSearch& search = *static_cast<SpeedSearch*>(data);
    const SpeedProblem& p = *search.p;
    search.evaluate(y, result);
    if (!grad) return;
    std::fill(grad, grad + static_cast<std::size_t>(n_con) * n_var, 0.0);
    constexpr int per = SpeedProblem::kPerInterval;
    std::vector<double>& x = search.x;
    IntervalRatios r;
    double plus[4 * per], minus[4 * per];
    for (unsigned j = 0; j < n_var; ++j) {
        const int k = search.first + static_cast<int>(j) + 1;
        int lo, hi;
        reach_of(p, k, lo, hi);
        double y_lo, y_hi;
        difference_step(search, y, j, y_lo, y_hi);
        x[k] = p.scale[k] * y_hi;
        for (int q = lo; q <= hi; ++q) {
            interval_ratios(p, x.data(), q, r);
            interval_constraints(r, plus + per * (q - lo));
        }
        x[k] = p.scale[k] * y_lo;
        for (int q = lo; q <= hi; ++q) {
            interval_ratios(p, x.data(), q, r);
            interval_constraints(r, minus + per * (q - lo));
        }
        x[k] = p.scale[k] * y[j];
        const double width = y_hi - y_lo;
        for (int q = lo; q <= hi; ++q)
            for (int c = 0; c < per; ++c)
                grad[static_cast<std::size_t>(per * (q - search.lo) + c) * n_var + j] =
                    (plus[per * (q - lo) + c] - minus[per * (q - lo) + c]) / width;
    }
}

void check_joint_limit(const Eigen::Vector3d& l, const char* name) {
    for (int i = 0; i < 3; ++i)
        if (!(l[i] > 0.0) || !std::isfinite(l[i]))
            throw Error(Error::Kind::InvalidInput, std::string(name) + "[" + std::to_string(i) + "]",
                        "must be positive and finite");
}

// The map from the three jerks of a piece (segments of tau each) to its end state, less
// what the start state alone gives, over tau, tau^2, tau^3 (sddot, sdot, s): inverted.
const Eigen::Matrix3d& segment_inverse() {
    static const Eigen::Matrix3d inverse = [] {
        Eigen::Matrix3d m;
        m << 1.0, 1.0, 1.0, 2.5, 1.5, 0.5, 19.0 / 6.0, 7.0 / 6.0, 1.0 / 6.0;
        return Eigen::Matrix3d(m.inverse());
    }();
    return inverse;
}

// Three constant-jerk segments over dt from (s0, v0, a0) exactly to (s1, v1, a1).
void add_piece(double t, double dt, double s0, double v0, double a0, double s1, double v1, double a1,
               std::vector<JerkSegment>& out) {
    const double tau = dt / 3.0;
    const Eigen::Vector3d rhs((a1 - a0) / tau, (v1 - v0 - 3.0 * tau * a0) / (tau * tau),
                              (s1 - s0 - 3.0 * tau * v0 - 4.5 * tau * tau * a0) / (tau * tau * tau));
    const Eigen::Vector3d j = segment_inverse() * rhs;
    double s = s0, v = v0, a = a0;
    for (int i = 0; i < 3; ++i) {
        out.push_back({t + i * tau, s, v, a, j[i]});
        s += tau * (v + tau * (a / 2.0 + tau * j[i] / 6.0));
        v += tau * (a + tau * j[i] / 2.0);
        a += tau * j[i];
    }
}

// The profile of the speeds x on the knots: the constant path jerk of the first and the
// last interval; on every inner interval, each quarter three constant-jerk segments that
// reach the Hermite x(s)'s state (s, sqrt(x), x' / 2) at the quarter's end at its
// quadrature time.
TimeScaling cubic_profile_of(const SpeedProblem& p, const std::vector<double>& x) {
    const int n = p.n;
    std::vector<JerkSegment> segments;
    segments.reserve(static_cast<std::size_t>(3 * kQuarters * n));
    double t = 0.0;
    {
        const double dt = interval_time(p, x.data(), 0), v1 = speed_of(x[1]);
        segments.push_back({0.0, p.s[0], 0.0, 0.0, 2.0 * v1 / (dt * dt)});
        t = dt;
    }
    for (int k = 1; k < n - 1; ++k) {
        const Hermite hm = hermite_of(p, x.data(), k);
        double u0 = 0.0, xs0, d10, d20;
        hm.at(0.0, xs0, d10, d20);
        for (int q = 1; q <= kQuarters; ++q) {
            const double u1 = static_cast<double>(q) / kQuarters;
            double xs1, d11, d21;
            hm.at(u1, xs1, d11, d21);
            if (!(xs1 > 0.0))
                throw Error(Error::Kind::Internal, "trajectory", "the optimised path speed does not stay positive");
            const double dt = hm.time(u0, u1);
            add_piece(t, dt, p.s[k] + u0 * hm.h, speed_of(xs0), d10 / 2.0, q == kQuarters ? p.s[k + 1] : p.s[k] + u1 * hm.h,
                      speed_of(xs1), d11 / 2.0, segments);
            t += dt;
            u0 = u1;
            xs0 = xs1;
            d10 = d11;
        }
    }
    {
        const double dt = interval_time(p, x.data(), n - 1), v = speed_of(x[n - 1]);
        segments.push_back({t, p.s[n - 1], v, -2.0 * v / dt, 2.0 * v / (dt * dt)});
        t += dt;
    }
    if (!(t > 0.0) || !std::isfinite(t))
        throw Error(Error::Kind::Internal, "trajectory", "the optimised profile does not advance");
    return TimeScaling::from_jerk_segments(std::move(segments), p.s.back(), t);
}

struct NloptDeleter {
    void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

// sdot^2 of the start profile at s, from its samples at equal times (s increasing).
class StartSpeeds {
public:
    explicit StartSpeeds(const TimeScaling& start) {
        const double duration = start.duration();
        for (int k = 0; k <= kStartSamples; ++k) {
            const double t = duration * k / kStartSamples;
            double sdot = 0.0, sddot = 0.0;
            start.rates_at(t, sdot, sddot);
            const double s = start.s_at(t);
            if (!s_.empty() && !(s > s_.back())) continue;
            s_.push_back(s);
            x_.push_back(sdot * sdot);
        }
    }
    double at(double s) const {
        if (s_.size() < 2) return 0.0;
        const auto it = std::lower_bound(s_.begin(), s_.end(), s);
        const std::size_t hi = std::clamp<std::size_t>(static_cast<std::size_t>(it - s_.begin()), 1, s_.size() - 1);
        const double w = std::clamp((s - s_[hi - 1]) / (s_[hi] - s_[hi - 1]), 0.0, 1.0);
        return (1.0 - w) * x_[hi - 1] + w * x_[hi];
    }

private:
    std::vector<double> s_, x_;
};

// The knots (jerk_optimal.hpp) without the refinement: equal times of the start, the
// junctions, every piece's gaps at most 1 / per_piece of the piece.
std::vector<double> base_knots(const TimeScaling& start, const std::vector<double>& junctions, double s0, double s1,
                               const JerkOptimisation& o) {
    const double extent = s1 - s0, duration = start.duration();
    std::vector<double> s{s0, s1};
    for (int k = 1; k < o.intervals; ++k) s.push_back(start.s_at(duration * k / o.intervals));
    std::vector<double> ends{s0, s1};
    for (const double j : junctions)
        if (j > s0 && j < s1) ends.push_back(j);
    std::sort(ends.begin(), ends.end());
    s.insert(s.end(), ends.begin(), ends.end());
    std::sort(s.begin(), s.end());
    const double min_gap = kMinSpacingShare * std::max(1.0, extent);
    std::vector<double> merged;
    for (const double v : s) {
        if (!(v >= s0 && v <= s1)) continue;
        if (!merged.empty() && v - merged.back() <= min_gap) {
            if (v == s1) merged.back() = s1;
            continue;
        }
        merged.push_back(v);
    }
    // Every gap within a piece at most its length / per_piece.
    std::vector<double> out{merged.front()};
    std::size_t piece = 0;
    for (std::size_t k = 1; k < merged.size(); ++k) {
        const double a = merged[k - 1], b = merged[k];
        while (piece + 2 < ends.size() && ends[piece + 1] <= a + min_gap) ++piece;
        const double len = ends[piece + 1] - ends[piece];
        const double most = len / o.per_piece;
        const int parts = len < kMinPieceShare * extent
                              ? 1
                              : std::min(o.per_piece, static_cast<int>(std::ceil((b - a) / most - 1e-9)));
        for (int q = 1; q < parts; ++q) out.push_back(a + (b - a) * q / parts);
        out.push_back(b);
    }
    out.back() = s1;
    return out;
}

}  // namespace

TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const TimeScaling& start,
                                   const Eigen::Vector3d& max_velocity, const Eigen::Vector3d& max_acceleration,
                                   const Eigen::Vector3d& max_jerk, const JerkOptimisation& options) {
    return jerk_optimised_scaling(grid, {}, start, max_velocity, max_acceleration, max_jerk, options);
}

TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                   const TimeScaling& start, const Eigen::Vector3d& max_velocity,
                                   const Eigen::Vector3d& max_acceleration, const Eigen::Vector3d& max_jerk,
                                   const JerkOptimisation& options) {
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
    for (std::size_t i = 0; i < junctions.size(); ++i)
        if (!std::isfinite(junctions[i]))
            throw Error(Error::Kind::InvalidInput, "junctions", "is not finite at " + std::to_string(i));
    if (options.intervals < 4 || options.intervals > kMaxIntervals)
        throw Error(Error::Kind::InvalidInput, "intervals", "must be within 4 .. " + std::to_string(kMaxIntervals));
    if (options.per_piece < 1 || options.per_piece > kMaxPerPiece)
        throw Error(Error::Kind::InvalidInput, "per_piece", "must be within 1 .. " + std::to_string(kMaxPerPiece));
    if (options.max_evaluations < 0 || options.max_evaluations > kMaxEvaluations)
        throw Error(Error::Kind::InvalidInput, "max_evaluations",
                    "must be within 0 .. " + std::to_string(kMaxEvaluations));
    const double s0 = grid.front().s, extent = grid.back().s - s0;
    const double duration = start.duration();
    if (!(duration > 0.0) || !std::isfinite(duration) ||
        std::abs(start.s_at(duration) - grid.back().s) > kExtentTolerance * std::max(1.0, extent))
        throw Error(Error::Kind::InvalidInput, "start", "must be a rest-to-rest profile of the grid's extent");

    SpeedProblem p;
    p.grid = &grid;
    p.limits = {max_velocity, max_acceleration, max_jerk};
    p.s = base_knots(start, junctions, s0, grid.back().s, options);
    const StartSpeeds speeds(start);
    std::vector<double> x0;
    for (std::size_t k = 0; k < p.s.size(); ++k) x0.push_back(k == 0 || k + 1 == p.s.size() ? 0.0 : speeds.at(p.s[k]));
    refine_knots(grid, p.limits, options.intervals / 2, p.s, x0);
    p.n = static_cast<int>(p.s.size()) - 1;
    if (p.n < 4) throw Error(Error::Kind::Internal, "trajectory", "the start profile leaves too few knots");
    const int n = p.n;
    for (int k = 0; k < n; ++k) p.ds.push_back(p.s[k + 1] - p.s[k]);
    p.junction.assign(grid.size(), 0);
    const double match = kJunctionMatch * std::max(1.0, extent);
    for (const double j : junctions) {
        const auto it = std::lower_bound(grid.begin(), grid.end(), j - match,
                                         [](const PathGridPoint& g, double v) { return g.s < v; });
        if (it != grid.end() && std::abs(it->s - j) <= match) p.junction[static_cast<std::size_t>(it - grid.begin())] = 1;
    }
    for (int k = 0; k <= n; ++k) {
        p.left.push_back(read_path(grid, p.junction, p.s[k], -1));
        p.right.push_back(read_path(grid, p.junction, p.s[k], 1));
    }

    // The variables x_1 .. x_(n-1), scaled by their start values, within the speed limit.
    const double x_largest = *std::max_element(x0.begin(), x0.end());
    if (!(x_largest > 0.0)) throw Error(Error::Kind::InvalidInput, "start", "does not move");
    p.scale.assign(n + 1, 1.0);
    std::vector<double> y(n - 1), lower(n - 1), upper(n - 1);
    for (int k = 1; k < n; ++k) {
        double bound = HUGE_VAL;
        for (int i = 0; i < 3; ++i) {
            const double q = std::abs(p.right[k].qp[i]);
            if (q > 0.0) bound = std::min(bound, (max_velocity[i] / q) * (max_velocity[i] / q));
        }
        const double lo = kMinSpeedSquaredShare * x_largest;
        p.scale[k] = std::max(x0[k], kMinScaleShare * x_largest);
        lower[k - 1] = lo / p.scale[k];
        upper[k - 1] = std::max(lower[k - 1], bound / p.scale[k]);
        y[k - 1] = std::clamp(x0[k] / p.scale[k], lower[k - 1], upper[k - 1]);
    }

    // SLSQP on all the variables, or on windows of kWindow of them (the others fixed) and
    // then on windows shifted by half of one.
    SpeedSearch search;
    search.p = &p;
    search.lower = lower;
    search.y_all = y;
    const int variables = n - 1;
    std::vector<std::pair<int, int>> windows;
    if (variables <= kWindowFrom) {
        windows.emplace_back(0, variables);
    } else {
        for (const int offset : {0, kWindow / 2})
            for (int f = 0; f < variables;) {
                const int c = std::min(variables - f, f == 0 && offset > 0 ? offset : kWindow);
                windows.emplace_back(f, c);
                f += c;
            }
    }
    for (const auto& [f, c] : windows) {
        search.window(f, c);
        std::vector<double> yw(search.y_all.begin() + f, search.y_all.begin() + f + c);
        search.evaluate(yw.data(), nullptr);
        if (options.max_evaluations > 0 && std::isfinite(search.best_merit)) {
            const std::unique_ptr<nlopt_opt_s, NloptDeleter> opt(nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(c)));
            if (!opt) throw Error(Error::Kind::Internal, "trajectory", "the optimiser could not be created");
            const int m = search.constraints();
            const std::vector<double> tolerances(m, kConstraintTolerance);
            nlopt_set_lower_bounds(opt.get(), lower.data() + f);
            nlopt_set_upper_bounds(opt.get(), upper.data() + f);
            nlopt_set_min_objective(opt.get(), speed_objective, &search);
            nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(m), speed_constraints, &search,
                                             tolerances.data());
            nlopt_set_maxeval(opt.get(), options.max_evaluations);
            nlopt_set_ftol_rel(opt.get(), kTimeTolerance);
            nlopt_set_xtol_rel(opt.get(), kVariableTolerance);
            double time = 0.0;
            std::vector<double> y_opt = yw;
            nlopt_optimize(opt.get(), y_opt.data(), &time);  // any outcome: the best point seen is kept
            search.evaluate(y_opt.data(), nullptr);
        }
        if (!search.best_y.empty()) std::copy(search.best_y.begin(), search.best_y.end(), search.y_all.begin() + f);
    }
    search.window(0, variables);
    search.evaluate(search.y_all.data(), nullptr);
    if (search.best_y.empty()) throw Error(Error::Kind::Internal, "trajectory", "no optimised profile keeps moving");
    search.set(search.best_y.data());
    return cubic_profile_of(p, search.x);
}

}  // namespace vam
