#include "vam/trajectory/jerk_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vam/base/error.hpp"

#include "infinity.hpp"

namespace vam {
namespace {

using trajectory_detail::kInf;
constexpr int kJerkBisections = 50;
// At most this many pieces in a chain (the choice of bounds costs the square of the count).
constexpr std::size_t kMaxPieces = 40;
// A cut by variation leaves at least this many grid points in a piece.
constexpr int kMinPoints = 4;
// The variation of the cuts grows by this factor while the chain has too many pieces.
constexpr double kVariationGrowth = 1.5;
// Rounds of the coordinate descent on the pieces' bounds: the second settles what the
// first's later picks change in the earlier pieces' junction speeds.
constexpr int kDescentRounds = 2;
// A joint whose q' stays below this on a piece does not move there (its P2, P3 are then
// as small: q' = K du/ds with |du/ds| = 1 and K invertible away from singularities).
constexpr double kStill = 1e-12;
// The speed bound of a piece as a share of its largest (fV) and its acceleration bound as
// a share of what that speed leaves (gA): the set the coordinate descent chooses from.
constexpr double kSpeedShares[] = {1.0, 0.995, 0.98, 0.95, 0.9, 0.8, 0.65, 0.5, 0.35, 0.2};
constexpr double kAccelerationShares[] = {1.0, 0.85, 0.7, 0.5, 0.3};

// The largest |q'_i|, |q''_i|, |q'''_i| of the joints on a piece.
struct PieceBounds {
    double s0 = 0.0, len = 0.0;
    Eigen::Vector3d p1 = Eigen::Vector3d::Zero(), p2 = Eigen::Vector3d::Zero(), p3 = Eigen::Vector3d::Zero();
};

// (V, A, J) of a piece: any s(t) within them keeps every joint within its limits there.
struct Bounds {
    double v = 0.0, a = 0.0, j = 0.0;
};

// Per joint.
struct Limits {
    Eigen::Vector3d v, a, j;
};

// The candidate bounds of a piece: every (fV, gA) share that leaves positive A and J.
std::vector<Bounds> candidates(const PieceBounds& p, const Limits& l) {
    double vmax = kInf;
    for (int i = 0; i < 3; ++i) {
        if (p.p1[i] < kStill) continue;
        vmax = std::min(vmax, l.v[i] / p.p1[i]);
        if (p.p2[i] > 0.0) vmax = std::min(vmax, std::sqrt(l.a[i] / p.p2[i]));
        if (p.p3[i] > 0.0) vmax = std::min(vmax, std::cbrt(l.j[i] / p.p3[i]));
    }
    std::vector<Bounds> out;
    if (!(vmax < kInf)) return out;  // no joint moves: handled by the caller
    for (const double f : kSpeedShares) {
        const double v = f * vmax;
        // What the acceleration limit leaves, and what the jerk limit leaves for the
        // term 3 q'' sdot sddot.
        double amax = kInf;
        for (int i = 0; i < 3; ++i) {
            if (p.p1[i] < kStill) continue;
            amax = std::min(amax, (l.a[i] - p.p2[i] * v * v) / p.p1[i]);
            if (p.p2[i] > 0.0) amax = std::min(amax, (l.j[i] - p.p3[i] * v * v * v) / (3.0 * p.p2[i] * v));
        }
        if (!(amax > 0.0)) continue;
        for (const double g : kAccelerationShares) {
            const double a = g * amax;
            double jmax = kInf;
            for (int i = 0; i < 3; ++i)
                if (p.p1[i] >= kStill)
                    jmax = std::min(jmax, (l.j[i] - 3.0 * p.p2[i] * v * a - p.p3[i] * v * v * v) / p.p1[i]);
            if (jmax > 0.0) out.push_back({v, a, jmax});
        }
    }
    return out;
}

// The largest speed in [v0, cap] reachable from v0 (or, backwards, from which v0 is
// reachable) within `len` under (A, J).
double reach(double v0, double cap, double len, const Bounds& b) {
    if (cap <= v0) return cap;
    if (jerk_limited_change(v0, cap, b.a, b.j).distance <= len) return cap;
    double lo = v0, hi = cap;
    for (int it = 0; it < kJerkBisections; ++it) {
        const double mid = 0.5 * (lo + hi);
        (jerk_limited_change(v0, mid, b.a, b.j).distance <= len ? lo : hi) = mid;
    }
    return lo;
}

// The peak speed of a piece from w0 to w1 over `len`: the largest in [max(w0, w1), V]
// whose two changes fit (their distances never exceed len).
double peak(double w0, double w1, double len, const Bounds& b) {
    auto fits = [&](double vp) {
        return jerk_limited_change(w0, vp, b.a, b.j).distance + jerk_limited_change(vp, w1, b.a, b.j).distance <= len;
    };
    if (fits(b.v)) return b.v;
    double lo = std::max(w0, w1), hi = b.v;
    for (int it = 0; it < kJerkBisections; ++it) {
        const double mid = 0.5 * (lo + hi);
        (fits(mid) ? lo : hi) = mid;
    }
    return lo;
}

// The junction speeds of a chain: forward from rest, then backward to rest.
std::vector<double> junction_speeds(const std::vector<PieceBounds>& pieces, const std::vector<Bounds>& b) {
    const std::size_t n = pieces.size();
    std::vector<double> w(n + 1, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double cap = std::min(b[k].v, b[k + 1].v);
        w[k + 1] = reach(w[k], cap, pieces[k].len, b[k]);
    }
    for (std::size_t k = n; k-- > 1;) w[k] = std::min(w[k], reach(w[k + 1], w[k], pieces[k].len, b[k]));
    return w;
}

double piece_time(double w0, double w1, const PieceBounds& p, const Bounds& b) {
    const double vp = peak(w0, w1, p.len, b);
    if (!(vp > 0.0)) return kInf;
    const SpeedChange up = jerk_limited_change(w0, vp, b.a, b.j), down = jerk_limited_change(vp, w1, b.a, b.j);
    return up.time + down.time + std::max(0.0, p.len - up.distance - down.distance) / vp;
}

double chain_time(const std::vector<PieceBounds>& pieces, const std::vector<Bounds>& b) {
    const std::vector<double> w = junction_speeds(pieces, b);
    double t = 0.0;
    for (std::size_t k = 0; k < pieces.size(); ++k) t += piece_time(w[k], w[k + 1], pieces[k], b[k]);
    return t;
}

// Appends the constant-jerk segments of a change from v0 to v1 (zero acceleration at both
// ends) to `out`, advancing the state (t, s, v).
struct Builder {
    std::vector<JerkSegment> out;
    double t = 0.0, s = 0.0, v = 0.0, a = 0.0;

    void add(double duration, double jerk) {
        if (!(duration > 0.0)) return;
        out.push_back({t, s, v, a, jerk});
        s += duration * (v + duration * (a / 2.0 + duration * jerk / 6.0));
        v += duration * (a + duration * jerk / 2.0);
        a += duration * jerk;
        t += duration;
    }
    void change(double v1, const Bounds& b) {
        const double dv = std::abs(v1 - v), sign = v1 > v ? 1.0 : -1.0;
        if (dv == 0.0) return;
        const double target = v1;
        if (dv * b.j >= b.a * b.a) {
            add(b.a / b.j, sign * b.j);
            add(dv / b.a - b.a / b.j, 0.0);
            add(b.a / b.j, -sign * b.j);
        } else {
            const double tj = std::sqrt(dv / b.j);
            add(tj, sign * b.j);
            add(tj, -sign * b.j);
        }
        v = target;  // the exact junction speed (rounding aside, the state is the same)
        a = 0.0;
    }
};

}  // namespace

SpeedChange jerk_limited_change(double v0, double v1, double a, double j) {
    const double dv = std::abs(v1 - v0);
    if (dv == 0.0) return {};
    // Reaching A takes A / J; a change of at least A^2 / J holds A in between.
    const double time = dv * j >= a * a ? dv / a + a / j : 2.0 * std::sqrt(dv / j);
    return {time, 0.5 * (v0 + v1) * time};
}

TimeScaling jerk_limited_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                 double v, double a, double j, double variation) {
    for (const auto& [field, value] : {std::pair<const char*, double>{"max_velocity", v}, {"max_acceleration", a},
                                       {"max_jerk", j}}) {
        require_finite(field, value);
        if (!(value > 0.0)) throw_invalid(field, "must be positive");
    }
    return jerk_limited_scaling(grid, junctions, Eigen::Vector3d::Constant(v), Eigen::Vector3d::Constant(a),
                                Eigen::Vector3d::Constant(j), variation);
}

namespace {

// The arguments of jerk_limited_scaling(), each named where it is bad.
void require_jerk_inputs(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                         const Eigen::Vector3d& v, const Eigen::Vector3d& a, const Eigen::Vector3d& j,
                         double variation) {
    for (const auto& [field, value] : {std::pair<const char*, const Eigen::Vector3d*>{"max_velocity", &v},
                                       {"max_acceleration", &a}, {"max_jerk", &j}}) {
        for (int i = 0; i < 3; ++i) {
            const std::string f = std::string(field) + "[" + std::to_string(i) + "]";
            require_finite(f, (*value)[i]);
            if (!((*value)[i] > 0.0)) throw_invalid(f, "must be positive");
        }
    }
    require_finite("variation", variation);
    if (grid.size() < 2) throw_invalid("grid", "needs at least two points");
    if (junctions.size() < 2) throw_invalid("junctions", "needs at least two values (0 and the extent)");
    for (std::size_t k = 0; k < grid.size(); ++k) {
        const std::string at = "grid[" + std::to_string(k) + "]";
        require_finite(at + ".s", grid[k].s);
        if (k > 0 && !(grid[k].s > grid[k - 1].s)) throw_invalid(at + ".s", "must exceed the point before");
        if (!grid[k].qp.allFinite() || !grid[k].qpp.allFinite() || !grid[k].qppp.allFinite())
            throw_invalid(at, "has a q', q'' or q''' that is not finite");
    }
    for (std::size_t k = 0; k < junctions.size(); ++k) {
        const std::string at = "junctions[" + std::to_string(k) + "]";
        require_finite(at, junctions[k]);
        if (k > 0 && !(junctions[k] > junctions[k - 1])) throw_invalid(at, "must exceed the junction before");
    }
    if (junctions.front() != grid.front().s || junctions.back() != grid.back().s)
        throw_invalid("junctions", "must start and end where the grid does");
}

// The speed bound of the joints at one grid point, alone (what varies along a piece).
double local_speed_bound(const PathGridPoint& p, const Limits& l) {
    double out = kInf;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(p.qp[i]) >= kStill) out = std::min(out, l.v[i] / std::abs(p.qp[i]));
        if (p.qpp[i] != 0.0) out = std::min(out, std::sqrt(l.a[i] / std::abs(p.qpp[i])));
        if (p.qppp[i] != 0.0) out = std::min(out, std::cbrt(l.j[i] / std::abs(p.qppp[i])));
    }
    return out;
}

// The cuts of the chain: the junctions, and with variation r > 1 also wherever the local
// speed bound has changed by more than r since the last cut (after at least kMinPoints
// grid points), r growing by kVariationGrowth until the chain has at most kMaxPieces.
std::vector<double> chain_cuts(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                               const Limits& limits, double variation) {
    std::vector<double> cuts;
    for (double r = variation; cuts.empty() || cuts.size() > kMaxPieces + 1; r *= kVariationGrowth) {
        cuts.assign(1, junctions.front());
        std::size_t g = 0;
        for (std::size_t k = 0; k + 1 < junctions.size(); ++k) {
            const double s1 = junctions[k + 1];
            if (r > 1.0) {
                double lo = kInf, hi = 0.0;
                int count = 0;
                for (; g < grid.size() && grid[g].s < s1; ++g) {
                    if (grid[g].s <= cuts.back()) continue;
                    const double ls = local_speed_bound(grid[g], limits);
                    const double nlo = std::min(lo, ls), nhi = std::max(hi, ls);
                    if (count >= kMinPoints && nhi > r * nlo) {
                        cuts.push_back(grid[g - 1].s);
                        lo = hi = ls;
                        count = 1;
                    } else {
                        lo = nlo;
                        hi = nhi;
                        ++count;
                    }
                }
            }
            cuts.push_back(s1);
        }
        if (!(r > 1.0)) break;
    }
    return cuts;
}

// The pieces between the cuts, each with the largest |q'|, |q''|, |q'''| of its joints.
std::vector<PieceBounds> chain_pieces(const std::vector<PathGridPoint>& grid, const std::vector<double>& cuts) {
    std::vector<PieceBounds> pieces;
    std::size_t g = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        PieceBounds p;
        p.s0 = cuts[k];
        p.len = cuts[k + 1] - cuts[k];
        if (!(p.len > 0.0)) continue;
        // The grid points of the closed piece, and one beyond each end (the differences
        // that give q''' straddle the junctions).
        while (g + 1 < grid.size() && grid[g + 1].s <= p.s0) ++g;
        const std::size_t first = g == 0 ? 0 : g - 1;
        for (std::size_t i = first; i < grid.size(); ++i) {
            p.p1 = p.p1.cwiseMax(grid[i].qp.cwiseAbs());
            p.p2 = p.p2.cwiseMax(grid[i].qpp.cwiseAbs());
            p.p3 = p.p3.cwiseMax(grid[i].qppp.cwiseAbs());
            if (grid[i].s > cuts[k + 1]) break;
        }
        pieces.push_back(p);
    }
    return pieces;
}

// Each piece's (V, A, J) among its candidates: coordinate descent from the fastest speeds,
// each piece in turn taking the candidate that minimises the whole chain's time, for at
// most kDescentRounds rounds.
std::vector<Bounds> chain_bounds(const std::vector<PieceBounds>& pieces, const Limits& limits) {
    std::vector<std::vector<Bounds>> options(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        options[k] = candidates(pieces[k], limits);
        if (options[k].empty())
            throw Error(Error::Kind::Internal, "trajectory", "no jerk-limited motion fits a piece of the curve");
    }
    std::vector<std::size_t> pick(pieces.size(), 0);
    std::vector<Bounds> b(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) b[k] = options[k][0];
    double best = chain_time(pieces, b);
    for (int round = 0; round < kDescentRounds; ++round) {
        bool changed = false;
        for (std::size_t k = 0; k < pieces.size(); ++k) {
            for (std::size_t c = 0; c < options[k].size(); ++c) {
                if (c == pick[k]) continue;
                const Bounds keep = b[k];
                b[k] = options[k][c];
                const double t = chain_time(pieces, b);
                if (t < best) {
                    best = t;
                    pick[k] = c;
                    changed = true;
                } else {
                    b[k] = keep;
                }
            }
        }
        if (!changed) break;
    }
    if (!(best < kInf)) throw Error(Error::Kind::Internal, "trajectory", "no jerk-limited motion fits the curve");
    return b;
}

// The profile: on each piece, a change up to its peak, a cruise, a change down.
TimeScaling chain_profile(const std::vector<PieceBounds>& pieces, const std::vector<Bounds>& b, double extent) {
    const std::vector<double> w = junction_speeds(pieces, b);
    Builder out;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        const double vp = peak(w[k], w[k + 1], pieces[k].len, b[k]);
        const SpeedChange up = jerk_limited_change(w[k], vp, b[k].a, b[k].j);
        const SpeedChange down = jerk_limited_change(vp, w[k + 1], b[k].a, b[k].j);
        out.change(vp, b[k]);
        out.add(std::max(0.0, pieces[k].len - up.distance - down.distance) / vp, 0.0);
        out.change(w[k + 1], b[k]);
        out.s = pieces[k].s0 + pieces[k].len;  // the junction, bit for bit (the drift is rounding)
    }
    return TimeScaling::from_jerk_segments(std::move(out.out), extent, out.t);
}

}  // namespace

TimeScaling jerk_limited_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                 const Eigen::Vector3d& v, const Eigen::Vector3d& a, const Eigen::Vector3d& j,
                                 double variation) {
    // The phases: the inputs, the chain's pieces, their bounds, the profile.
    require_jerk_inputs(grid, junctions, v, a, j, variation);
    const Limits limits{v, a, j};
    const std::vector<double> cuts = chain_cuts(grid, junctions, limits, variation);
    const std::vector<PieceBounds> pieces = chain_pieces(grid, cuts);
    return chain_profile(pieces, chain_bounds(pieces, limits), cuts.back());
}

}  // namespace vam
