#include "vam/trajectory/time_optimal.hpp"

#include <algorithm>
#include <cmath>

#include "vam/base/error.hpp"

#include "infinity.hpp"

namespace vam {
namespace {

using trajectory_detail::kInf;
// Rows whose sddot coefficient is this small bound sdot^2 alone (a joint at rest on the
// path has q'_i = 0 there).
constexpr double kTinyA = 1e-12;
// No path here is traversed faster than this sdot^2 (a cap for points with q' = 0).
constexpr double kMaxX = 1e12;

// The feasible sddot for sdot^2 = x under the rows (empty when lo > hi).
struct Interval {
    double lo = -kInf, hi = kInf;
};

// A run of rows in one of time_optimal_scaling's flat buffers.
struct Rows {
    const ConstraintRow* first = nullptr;
    std::size_t count = 0;
    const ConstraintRow* begin() const { return first; }
    const ConstraintRow* end() const { return first + count; }
};

Interval controls(Rows rows, double x) {
    Interval u;
    for (const ConstraintRow& r : rows) {
        const double rest = r.b * x;
        if (std::abs(r.a) <= kTinyA) {
            if (rest < r.lo || rest > r.hi) return Interval{kInf, -kInf};
            continue;
        }
        double a = (r.lo - rest) / r.a, b = (r.hi - rest) / r.a;
        if (a > b) std::swap(a, b);
        u.lo = std::max(u.lo, a);
        u.hi = std::min(u.hi, b);
    }
    return u;
}

// The largest sdot^2 in [0, cap] for which some sddot satisfies every row. x = 0 is
// feasible for every row set built here (sddot = 0 at rest breaks no limit), and the
// feasible set is an interval (a projection of a convex polygon). In closed form: a row
// with an sddot coefficient bounds sddot between two lines in x of one slope, and some
// sddot exists while every row's lower line stays below every other row's upper line: a
// linear condition in x per pair of rows, each an upper bound of x when the lines
// converge; a row without one bounds b x itself. The least of those bounds is checked
// against the rows (rounding may put it a few ulps outside), and bisection below it
// finds the top in the rare case it is still not feasible.
double largest_feasible_x(Rows rows, double cap) {
    auto ok = [&](double x) {
        const Interval u = controls(rows, x);
        return u.lo <= u.hi;
    };
    // Each row with an sddot coefficient: sddot in [lo_r + slope_r x, hi_r + slope_r x].
    struct Lines {
        double lo, hi, slope;
    };
    thread_local std::vector<Lines> lines;
    lines.clear();
    double top = cap;
    for (const ConstraintRow& r : rows) {
        if (std::abs(r.a) <= kTinyA) {
            // lo <= b x <= hi.
            if (r.b > 0.0 && r.hi < kInf) top = std::min(top, r.hi / r.b);
            else if (r.b < 0.0 && r.lo > -kInf) top = std::min(top, r.lo / r.b);
            continue;
        }
        double lo = r.lo / r.a, hi = r.hi / r.a;
        if (lo > hi) std::swap(lo, hi);
        lines.push_back({lo, hi, -r.b / r.a});
    }
    // Row j's lower line below row k's upper line: (lo_j - hi_k) + (slope_j - slope_k) x <= 0.
    for (const Lines& j : lines) {
        if (!(j.lo > -kInf)) continue;
        for (const Lines& k : lines) {
            if (!(k.hi < kInf)) continue;
            const double slope = j.slope - k.slope;
            if (slope > 0.0) top = std::min(top, (k.hi - j.lo) / slope);
        }
    }
    top = std::clamp(top, 0.0, cap);
    // At the top two lines meet, and rounding may part them by an ulp: a step down of
    // at most the bisection's own tolerance.
    for (const double share : {0.0, 1e-15, 1e-14})
        if (ok(top * (1.0 - share))) return top * (1.0 - share);
    double lo = 0.0, hi = top;
    for (int it = 0; it < 100 && hi - lo > 1e-14 * hi; ++it) (ok(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    return lo;
}

// The rows of interval [s_i, s_(i+1)], on which sddot = u is constant: those of s_i, and
// those of s_(i+1) with x_(i+1) = x_i + 2 ds u substituted (a row a u + b x_(i+1) becomes
// (a + 2 ds b) u + b x_i), appended to `out`. Imposing the limits at both ends of every
// interval, not only at its start (TOPP-RA's collocation), keeps them where the path's
// curvature changes fast, as on a small corner blend.
void append_interval_rows(Rows here, Rows next, double ds, std::vector<ConstraintRow>& out) {
    out.insert(out.end(), here.begin(), here.end());
    for (ConstraintRow row : next) {
        row.a += 2.0 * ds * row.b;
        out.push_back(row);
    }
}

}  // namespace

void JointVelocityConstraint::rows(const PathGridPoint& p, std::vector<ConstraintRow>& out) const {
    for (int i = 0; i < 3; ++i) out.push_back({0.0, p.qp[i] * p.qp[i], -kInf, limit_[i] * limit_[i]});
}

void JointAccelerationConstraint::rows(const PathGridPoint& p, std::vector<ConstraintRow>& out) const {
    for (int i = 0; i < 3; ++i) out.push_back({p.qp[i], p.qpp[i], -limit_[i], limit_[i]});
}

void JointJerkSpeedConstraint::rows(const PathGridPoint& p, std::vector<ConstraintRow>& out) const {
    for (int i = 0; i < 3; ++i) {
        const double d3 = std::abs(p.qppp[i]);
        if (d3 > 0.0) out.push_back({0.0, 1.0, -kInf, std::pow(share_ * limit_[i] / d3, 2.0 / 3.0)});
    }
}

void SpeedCapConstraint::rows(const PathGridPoint& p, std::vector<ConstraintRow>& out) const {
    const auto it = std::lower_bound(s_.begin(), s_.end(), p.s);
    if (it == s_.end() || *it != p.s) return;
    const double cap = cap_[static_cast<std::size_t>(it - s_.begin())];
    if (cap < kInf) out.push_back({0.0, 1.0, -kInf, cap});
}

TimeScaling::TimeScaling(std::vector<double> s, std::vector<double> x) : s_(std::move(s)), x_(std::move(x)) {
    const std::size_t n = s_.size();
    t_.assign(n, 0.0);
    integral_.assign(n, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double ds = s_[k + 1] - s_[k];
        const double speed = std::sqrt(x_[k]) + std::sqrt(x_[k + 1]);
        if (!(speed > 0.0)) throw Error(Error::Kind::Internal, "trajectory", "the time scaling stalls on the path");
        const double dt = 2.0 * ds / speed;  // constant sddot on the interval
        t_[k + 1] = t_[k] + dt;
        const double u = (x_[k + 1] - x_[k]) / (2.0 * ds);
        integral_[k + 1] = integral_[k] + s_[k] * dt + std::sqrt(x_[k]) * dt * dt / 2.0 + u * dt * dt * dt / 6.0;
    }
}

TimeScaling TimeScaling::from_jerk_segments(std::vector<JerkSegment> segments, double extent, double duration) {
    if (segments.empty() || !(duration > 0.0) || !(extent > 0.0))
        throw Error(Error::Kind::Internal, "trajectory", "an empty jerk-limited profile");
    TimeScaling out;
    out.s_ = {0.0, extent};
    out.x_ = {0.0, 0.0};
    out.jerk_ = std::move(segments);
    out.jerk_duration_ = duration;
    return out;
}

void TimeScaling::cubic_state(double t, double& s, double& sdot, double& sddot) const {
    const auto it = std::upper_bound(jerk_.begin(), jerk_.end(), t, [](double v, const JerkSegment& g) { return v < g.t0; });
    const JerkSegment& g = it == jerk_.begin() ? jerk_.front() : *(it - 1);
    const double tau = std::max(0.0, t - g.t0);
    s = std::clamp(g.s0 + tau * (g.v0 + tau * (g.a0 / 2.0 + tau * g.jerk / 6.0)), s_.front(), s_.back());
    sdot = std::max(0.0, g.v0 + tau * (g.a0 + tau * g.jerk / 2.0));
    sddot = g.a0 + tau * g.jerk;
}

double TimeScaling::base_s(double t) const {
    if (t <= 0.0) return s_.front();
    if (t >= t_.back()) return s_.back();
    const std::size_t k = std::min<std::size_t>(
        t_.size() - 2, static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1);
    const double ds = s_[k + 1] - s_[k], tau = t - t_[k];
    const double u = (x_[k + 1] - x_[k]) / (2.0 * ds);
    return std::clamp(s_[k] + std::sqrt(x_[k]) * tau + 0.5 * u * tau * tau, s_[k], s_[k + 1]);
}

double TimeScaling::base_integral(double t) const {
    if (t <= 0.0) return 0.0;
    if (t >= t_.back()) return integral_.back() + s_.back() * (t - t_.back());
    const std::size_t k = std::min<std::size_t>(
        t_.size() - 2, static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1);
    const double ds = s_[k + 1] - s_[k], tau = t - t_[k];
    const double u = (x_[k + 1] - x_[k]) / (2.0 * ds);
    return integral_[k] + s_[k] * tau + std::sqrt(x_[k]) * tau * tau / 2.0 + u * tau * tau * tau / 6.0;
}

double TimeScaling::s_at(double t) const {
    if (s_.empty()) return 0.0;
    if (t >= duration()) return s_.back();
    if (t <= 0.0) return s_.front();
    const double tb = t / dilation_;
    if (!jerk_.empty()) {
        double s = 0.0, v = 0.0, a = 0.0;
        cubic_state(tb, s, v, a);
        return s;
    }
    if (window_ <= 0.0) return base_s(tb);
    // Moving average (1/w) * integral over [tb - w, tb] of s, s = 0 before the start.
    const double v = (base_integral(tb) - base_integral(tb - window_)) / window_;
    return std::clamp(v, s_.front(), s_.back());
}

void TimeScaling::base_rates(double t, double& sdot, double& sddot) const {
    sdot = sddot = 0.0;
    if (t <= 0.0 || t >= t_.back()) return;
    const std::size_t k = std::min<std::size_t>(
        t_.size() - 2, static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1);
    const double ds = s_[k + 1] - s_[k], tau = t - t_[k];
    sddot = (x_[k + 1] - x_[k]) / (2.0 * ds);  // x = sdot^2 linear in s: sddot = dx/ds / 2
    sdot = std::max(0.0, std::sqrt(x_[k]) + sddot * tau);
}

// d/dt of s_at: the moving average's derivative is the difference of the ends over the
// window; time dilation by D divides sdot by D and sddot by D^2.
void TimeScaling::rates_at(double t, double& sdot, double& sddot) const {
    sdot = sddot = 0.0;
    if (s_.size() < 2 || t <= 0.0 || t >= duration()) return;
    const double tb = t / dilation_;
    double v1 = 0.0, a1 = 0.0;
    if (!jerk_.empty()) {
        double s = 0.0;
        cubic_state(tb, s, v1, a1);
    } else {
        base_rates(tb, v1, a1);
    }
    if (window_ > 0.0) {
        double v0 = 0.0, a0 = 0.0;
        base_rates(tb - window_, v0, a0);
        sdot = (base_s(tb) - base_s(tb - window_)) / window_;
        sddot = (v1 - v0) / window_;
    } else {
        sdot = v1;
        sddot = a1;
    }
    sdot /= dilation_;
    sddot /= dilation_ * dilation_;
}

TimeScaling TimeScaling::with_smoothing(double window, double dilation) const {
    TimeScaling out = *this;
    out.window_ = jerk_.empty() ? window : 0.0;
    out.dilation_ = dilation;
    return out;
}

TimeScaling time_optimal_scaling(const std::vector<PathGridPoint>& grid,
                                 const std::vector<std::shared_ptr<const PathConstraint>>& constraints) {
    const std::size_t n = grid.size();
    if (n < 2) throw Error(Error::Kind::Internal, "trajectory", "a time-scaling grid needs two points");
    // Every grid point's rows in one buffer (point i's from at[i] to at[i + 1]), every
    // interval's in another (interval i's from interval_at[i]), reused by the calls of a
    // thread: a timing calls this thousands of times, and a vector per point and per
    // interval made allocation a fifth of its time. (Not re-entrant: no constraint's rows
    // call it.)
    thread_local std::vector<ConstraintRow> point_rows, interval_rows;
    thread_local std::vector<std::size_t> at, interval_at;
    point_rows.clear();
    at.assign(1, 0);
    std::vector<double> cap(n, kMaxX);
    for (std::size_t i = 0; i < n; ++i) {
        for (const auto& c : constraints) c->rows(grid[i], point_rows);
        at.push_back(point_rows.size());
        // Rows without sddot bound sdot^2 directly: they set the search interval.
        for (std::size_t k = at[i]; k < at[i + 1]; ++k) {
            const ConstraintRow& r = point_rows[k];
            if (std::abs(r.a) > kTinyA || r.b <= 0.0) continue;
            cap[i] = std::min(cap[i], r.hi / r.b);
        }
        cap[i] = std::max(0.0, cap[i]);
    }
    const auto point = [&](std::size_t i) { return Rows{point_rows.data() + at[i], at[i + 1] - at[i]}; };
    // Backward: the controllable set [0, reach[i]] (rest at the end). Each interval's rows
    // are followed by one more, that x_(i+1) is in the next controllable set, which only
    // the backward pass uses.
    std::vector<double> reach(n, 0.0);
    interval_rows.clear();
    interval_at.assign(1, 0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        append_interval_rows(point(i), point(i + 1), grid[i + 1].s - grid[i].s, interval_rows);
        interval_rows.push_back({});  // the controllable set's row, set below
        interval_at.push_back(interval_rows.size());
    }
    // Interval i's rows, with or without the controllable set's row (its last).
    const auto interval = [&](std::size_t i, bool with_reach) {
        return Rows{interval_rows.data() + interval_at[i], interval_at[i + 1] - interval_at[i] - (with_reach ? 0 : 1)};
    };
    for (std::size_t i = n - 1; i-- > 0;) {
        const double ds = grid[i + 1].s - grid[i].s;
        interval_rows[interval_at[i + 1] - 1] = {2.0 * ds, 1.0, 0.0, reach[i + 1]};  // x_(i+1) in the next controllable set
        reach[i] = largest_feasible_x(interval(i, true), cap[i]);
    }
    // Forward from rest: the largest control that stays controllable.
    std::vector<double> x(n, 0.0), s(n);
    for (std::size_t i = 0; i < n; ++i) s[i] = grid[i].s;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double ds = s[i + 1] - s[i];
        const Interval u = controls(interval(i, false), x[i]);
        const double u_max = std::min(u.hi, (reach[i + 1] - x[i]) / (2.0 * ds));
        x[i + 1] = std::clamp(x[i] + 2.0 * ds * std::max(u_max, u.lo), 0.0, reach[i + 1]);
    }
    x.back() = 0.0;
    return TimeScaling(std::move(s), std::move(x));
}

}  // namespace vam
