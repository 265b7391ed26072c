#include "vam/trajectory/smooth_path.hpp"

#include <algorithm>
#include <cmath>

#include "vam/base/error.hpp"

namespace vam {
namespace {

using Vec3 = Eigen::Vector3d;

// Turns sharper than this make the path reverse on itself: the mechanism stops there
// (docs/conventions.md section 8 allows it) rather than swinging through a hairpin blend.
const double kReversalCos = std::cos(deg_to_rad(170.0));
// Interior points closer to a straight line than this (1 - cos of the turn) are dropped:
// the mode scheduler splits motions into collinear pieces, which are not corners.
constexpr double kCollinear = 1e-10;
// Interior points this close (in the metric) to their neighbour are dropped: planners leave
// such micro-motions at the ends of their connections, and a blend confined to one would
// have a curvature of 1 / kMerge, for nothing. The straight piece that replaces them leaves
// the given polyline by less than this; the caller's re-check of the curve covers it.
constexpr double kMerge = 1e-4;
constexpr double kTinyLine = 1e-9;
constexpr double kMaxBlendSteps = 1e5;
constexpr int kHalvings = 20;
constexpr int kCornerBisections = 4;

SmoothCurve::Piece line_piece(const Vec3& a, const Vec3& b, double s0) {
    SmoothCurve::Piece p;
    p.b[0] = a;
    p.b[1] = b;
    p.s0 = s0;
    p.len = (b - a).norm();
    return p;
}

SmoothCurve::Piece blend_piece(const Vec3& c, const Vec3& e_in, const Vec3& e_out, double d, double s0) {
    SmoothCurve::Piece p;
    p.blend = true;
    p.b = {c - d * e_in, c - 0.5 * d * e_in, c, c, c + 0.5 * d * e_out, c + d * e_out};
    p.s0 = s0;
    p.len = 2.5 * d;  // |B'(0)| = 5 |b1 - b0| = 2.5 d: unit speed in s at both ends
    return p;
}

Pose to_pose(const Vec3& u, double rho) { return Pose{u[0], u[1], u[2] / rho}; }

// The samples of one piece at spacing <= step (|du/ds| <= 1 on lines and blends alike:
// a blend's control polygon has legs of d/2 and 0, so |B'| <= 5 d / 2 = len).
int piece_samples(const SmoothCurve::Piece& p, double step) {
    return std::max(1, static_cast<int>(std::ceil(p.len / step)));
}

}  // namespace

const char* to_string(StopReason reason) {
    switch (reason) {
        case StopReason::Requested: return "requested";
        case StopReason::Reversal: return "reversal";
        case StopReason::Fallback: return "fallback";
        case StopReason::Faster: return "faster";
    }
    return "unknown";
}

SmoothCurve::SmoothCurve(ActuatingMode mode, const Pose& start, const Pose& end, std::vector<Piece> pieces,
                         double rho)
    : mode_(mode), start_(start), end_(end), pieces_(std::move(pieces)), rho_(rho) {
    if (pieces_.empty()) throw Error(Error::Kind::Internal, "trajectory", "a smoothed curve without pieces");
    length_ = pieces_.back().s0 + pieces_.back().len;
}

std::size_t SmoothCurve::piece_at(double s) const {
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                     [](double v, const Piece& p) { return v < p.s0; });
    return it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

Vec3 SmoothCurve::point(std::size_t k, double s) const {
    const Piece& p = pieces_[k];
    const double t = std::clamp((s - p.s0) / p.len, 0.0, 1.0);
    if (!p.blend) return p.b[0] + t * (p.b[1] - p.b[0]);
    const double r = 1.0 - t;
    const double w[6] = {r * r * r * r * r, 5 * t * r * r * r * r, 10 * t * t * r * r * r,
                         10 * t * t * t * r * r, 5 * t * t * t * t * r, t * t * t * t * t};
    Vec3 u = Vec3::Zero();
    for (int i = 0; i < 6; ++i) u += w[i] * p.b[i];
    return u;
}

Pose SmoothCurve::pose(double s) const {
    if (s <= 0.0) return start_;
    if (s >= length_) return end_;
    return to_pose(point(piece_at(s), s), rho_);
}

void SmoothCurve::derivatives(double s, Vec3& d1, Vec3& d2) const {
    const Piece& p = pieces_[piece_at(std::clamp(s, 0.0, length_))];
    const double t = std::clamp((s - p.s0) / p.len, 0.0, 1.0);
    if (!p.blend) {
        d1 = (p.b[1] - p.b[0]) / p.len;
        d2.setZero();
    } else {
        const double r = 1.0 - t;
        const double w4[5] = {r * r * r * r, 4 * t * r * r * r, 6 * t * t * r * r, 4 * t * t * t * r, t * t * t * t};
        const double w3[4] = {r * r * r, 3 * t * r * r, 3 * t * t * r, t * t * t};
        d1.setZero();
        d2.setZero();
        for (int i = 0; i < 5; ++i) d1 += 5.0 * w4[i] * (p.b[i + 1] - p.b[i]);
        for (int i = 0; i < 4; ++i) d2 += 20.0 * w3[i] * (p.b[i + 2] - 2.0 * p.b[i + 1] + p.b[i]);
        d1 /= p.len;
        d2 /= p.len * p.len;
    }
    d1[2] /= rho_;  // u_3 = rho phi
    d2[2] /= rho_;
}

std::vector<double> SmoothCurve::check_points(double step) const {
    std::vector<double> s{0.0};
    for (const Piece& p : pieces_) {
        const int n = piece_samples(p, step);
        for (int j = 1; j <= n; ++j) s.push_back(j == n ? p.s0 + p.len : p.s0 + p.len * j / n);
    }
    s.back() = length_;
    return s;
}

std::vector<double> SmoothCurve::junctions() const {
    std::vector<double> s;
    for (const Piece& p : pieces_) s.push_back(p.s0);
    s.push_back(length_);
    return s;
}

std::optional<Pose> first_invalid_sample(const CurveValidator& v, const SmoothCurve& c,
                                         const std::function<void(const Pose&)>& visit) {
    Pose prev = c.pose(0.0);
    bool first = true;
    for (double s : c.check_points(v.step())) {
        const Pose p = c.pose(s);
        if (!(first ? v.pose_valid(p, c.mode()) : v.step_valid(prev, p, c.mode()))) return p;
        if (visit) visit(p);
        prev = p;
        first = false;
    }
    return std::nullopt;
}

namespace {

// Every check point of a lone blend valid.
bool blend_valid(const CurveValidator& v, const Vec3& c, const Vec3& e_in, const Vec3& e_out, double d,
                 ActuatingMode mode) {
    const SmoothCurve::Piece p = blend_piece(c, e_in, e_out, d, 0.0);
    const SmoothCurve curve(mode, to_pose(p.b[0], v.rho()), to_pose(p.b[5], v.rho()), {p}, v.rho());
    return !first_invalid_sample(v, curve);
}

// The largest valid blend size up to `cap`: halving until one is valid, then a few
// bisection steps between it and the invalid double. 0 when none is valid.
double largest_valid_blend(const CurveValidator& v, const Vec3& c, const Vec3& e_in, const Vec3& e_out,
                           double cap, ActuatingMode mode) {
    double d = cap;
    for (int i = 0; i <= kHalvings; ++i, d *= 0.5) {
        if (!blend_valid(v, c, e_in, e_out, d, mode)) continue;
        if (i == 0) return d;
        double lo = d, hi = 2.0 * d;
        for (int k = 0; k < kCornerBisections; ++k) {
            const double mid = 0.5 * (lo + hi);
            (blend_valid(v, c, e_in, e_out, mid, mode) ? lo : hi) = mid;
        }
        return lo;
    }
    return 0.0;
}

}  // namespace

SmoothRun smooth_run(const CurveValidator& validator, const std::vector<Pose>& poses, ActuatingMode mode,
                     const std::optional<double>& max_deviation) {
    const double rho = validator.rho();
    // Metric-space points, phi unwrapped along the shortest arcs (as the motions run).
    std::vector<Vec3> u;
    std::vector<Pose> given;
    for (const Pose& p : poses) {
        const double phi = u.empty() ? p.phi : u.back()[2] / rho + shortest_angle(given.back().phi, p.phi);
        const Vec3 q(p.x, p.y, rho * phi);
        // A pose within kTinyLine of the previous one is the same pose: no line that short
        // is kept (add_line), so a run of such poses alone would be a curve without pieces.
        if (!u.empty() && (q - u.back()).norm() <= kTinyLine) continue;
        u.push_back(q);
        given.push_back(p);
    }
    if (!given.empty() && poses.size() > 0) given.back() = poses.back();  // the run's end, bit for bit
    for (std::size_t k = 1; k + 1 < u.size();) {
        const Vec3 a = (u[k] - u[k - 1]).normalized(), b = (u[k + 1] - u[k]).normalized();
        const bool close = (u[k] - u[k - 1]).norm() < kMerge || (u.back() - u[k]).norm() < kMerge;
        if (close || 1.0 - a.dot(b) < kCollinear) {
            u.erase(u.begin() + static_cast<long>(k));
            given.erase(given.begin() + static_cast<long>(k));
        } else {
            ++k;
        }
    }
    SmoothRun run;
    if (u.size() < 2) return run;

    // Corner k (1 .. n-2): blend size d[k], or a stop.
    const std::size_t n = u.size();
    std::vector<Vec3> e(n - 1);
    std::vector<double> len(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        len[k] = (u[k + 1] - u[k]).norm();
        e[k] = (u[k + 1] - u[k]) / len[k];
    }
    std::vector<double> d(n, 0.0);
    std::vector<bool> shrunk(n, false);
    std::vector<std::optional<StopReason>> stop(n);
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (e[k - 1].dot(e[k]) < kReversalCos) stop[k] = StopReason::Reversal;
        else if (max_deviation && *max_deviation == 0.0) stop[k] = StopReason::Requested;
    }
    auto share = [&](std::size_t corner) { return corner >= 1 && corner + 1 < n && !stop[corner]; };
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (stop[k]) continue;
        double cap = std::min(len[k - 1] * (share(k - 1) ? 0.5 : 1.0), len[k] * (share(k + 1) ? 0.5 : 1.0));
        if (max_deviation) cap = std::min(cap, *max_deviation * 32.0 / (7.0 * (e[k] - e[k - 1]).norm()));
        // Bounds the samples of one check (a blend that long would leave any workspace; this
        // only keeps a bad path from being sampled for minutes before it is rejected).
        cap = std::min(cap, kMaxBlendSteps * validator.step());
        d[k] = largest_valid_blend(validator, u[k], e[k - 1], e[k], cap, mode);
        if (d[k] == 0.0) {
            stop[k] = StopReason::Fallback;
        } else {
            ++run.blends;
            if (d[k] < cap) ++run.shrunk;
            shrunk[k] = d[k] < cap;
        }
    }

    // Curves between stops: line, blend, line, ..., line.
    std::vector<SmoothCurve::Piece> pieces;
    std::size_t first = 0;
    Vec3 at = u[0];
    auto add_line = [&](const Vec3& to) {
        const double s0 = pieces.empty() ? 0.0 : pieces.back().s0 + pieces.back().len;
        // Two blends that share a whole segment leave a rounding-sized line between them:
        // dropped, since its direction would be noise.
        if ((to - at).norm() > kTinyLine) pieces.push_back(line_piece(at, to, s0));
        at = to;
    };
    for (std::size_t k = 1; k < n; ++k) {
        if (k + 1 < n && !stop[k]) {
            add_line(u[k] - d[k] * e[k - 1]);
            const double s0 = pieces.empty() ? 0.0 : pieces.back().s0 + pieces.back().len;
            pieces.push_back(blend_piece(u[k], e[k - 1], e[k], d[k], s0));
            at = pieces.back().b[5];
            continue;
        }
        add_line(u[k]);
        run.curves.emplace_back(mode, given[first], given[k], std::move(pieces), rho);
        run.segments.push_back(k - first);
        run.shrunk_in.push_back(static_cast<int>(std::count(shrunk.begin() + static_cast<long>(first) + 1,
                                                            shrunk.begin() + static_cast<long>(k), true)));
        pieces.clear();
        if (k + 1 < n) run.stops.push_back(*stop[k]);
        first = k;
    }
    return run;
}

}  // namespace vam
