// The optimised jerk-limited profile (jerk_optimal.hpp): on a linear joint path against the
// closed-form 7-segment S-curve written here; on curved joint paths, dilated by what its
// own samples need (divided differences of the joints against the limits), never slower
// than the S-curve chain it starts from; within the limits on a straight segment of the
// mechanism; bad input named.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "vam/base/error.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/jerk_optimal.hpp"
#include "vam/trajectory/jerk_profile.hpp"
#include "vam/trajectory/trajectory.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace test_jerk_optimal {

using namespace vam;

namespace {

// The time-optimal rest-to-rest motion over distance L under |v| <= V, |a| <= A, |j| <= J
// (Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines and Robots", 2008,
// section 3.4 with zero boundary speeds).
double seven_segment_time(double L, double V, double A, double J) {
    const double ta = V * J >= A * A ? V / A + A / J : 2.0 * std::sqrt(V / J);
    if (L / V - ta >= 0.0) return ta + L / V;
    if (L >= 2.0 * A * A * A / (J * J)) {
        const double tj = A / J;
        return 2.0 * (tj / 2.0 + std::sqrt(tj * tj / 4.0 + L / A));
    }
    return 4.0 * std::cbrt(L / (2.0 * J));
}

// The joints q(s) of a path: q' and q'' by differences of q are not needed, the grid
// carries them in closed form; `joints` gives q(s) for the samples.
struct SinePath {
    Eigen::Vector3d c, w;
    Eigen::Vector3d q(double s) const { return c.cwiseProduct((w * s).array().sin().matrix()); }
    std::vector<PathGridPoint> grid(double length, int n) const {
        std::vector<PathGridPoint> g(static_cast<std::size_t>(n) + 1);
        for (int k = 0; k <= n; ++k) {
            PathGridPoint& p = g[static_cast<std::size_t>(k)];
            p.s = length * k / n;
            for (int i = 0; i < 3; ++i) {
                p.qp[i] = c[i] * w[i] * std::cos(w[i] * p.s);
                p.qpp[i] = -c[i] * w[i] * w[i] * std::sin(w[i] * p.s);
                p.qppp[i] = -c[i] * w[i] * w[i] * w[i] * std::cos(w[i] * p.s);
            }
        }
        g.back().s = length;
        return g;
    }
};

// A joint path of two lines joined at a corner by the quintic blend of smooth_path.hpp,
// written in the joints themselves: the control points C - d e_in, C - d/2 e_in, C, C,
// C + d/2 e_out, C + d e_out, over 2.5 d of s; q', q'', q''' of the blend in closed form
// (Bernstein differences), of the lines q' = e and nothing else.
struct BlendedPath {
    Eigen::Vector3d c, e_in, e_out;
    double before = 1.0, d = 0.01, after = 1.0;
    double blend_start() const { return before - d; }
    double blend_end() const { return blend_start() + 2.5 * d; }
    double length() const { return blend_end() + after - d; }
    std::array<Eigen::Vector3d, 6> points() const {
        return {c - d * e_in, c - 0.5 * d * e_in, c, c, c + 0.5 * d * e_out, c + d * e_out};
    }
    // B and its first three derivatives in sigma at sigma = t.
    void bezier(double t, Eigen::Vector3d out[4]) const {
        const auto b = points();
        const double r = 1.0 - t;
        const double w5[6] = {r * r * r * r * r, 5 * t * r * r * r * r, 10 * t * t * r * r * r, 10 * t * t * t * r * r,
                              5 * t * t * t * t * r, t * t * t * t * t};
        const double w4[5] = {r * r * r * r, 4 * t * r * r * r, 6 * t * t * r * r, 4 * t * t * t * r, t * t * t * t};
        const double w3[4] = {r * r * r, 3 * t * r * r, 3 * t * t * r, t * t * t};
        const double w2[3] = {r * r, 2 * t * r, t * t};
        for (int k = 0; k < 4; ++k) out[k].setZero();
        for (int i = 0; i < 6; ++i) out[0] += w5[i] * b[i];
        for (int i = 0; i < 5; ++i) out[1] += 5.0 * w4[i] * (b[i + 1] - b[i]);
        for (int i = 0; i < 4; ++i) out[2] += 20.0 * w3[i] * (b[i + 2] - 2.0 * b[i + 1] + b[i]);
        for (int i = 0; i < 3; ++i) out[3] += 60.0 * w2[i] * (b[i + 3] - 3.0 * b[i + 2] + 3.0 * b[i + 1] - b[i]);
    }
    Eigen::Vector3d q(double s) const {
        if (s <= blend_start()) return c - d * e_in - (blend_start() - s) * e_in;
        if (s >= blend_end()) return c + d * e_out + (s - blend_end()) * e_out;
        Eigen::Vector3d b[4];
        bezier((s - blend_start()) / (2.5 * d), b);
        return b[0];
    }
    std::vector<double> junctions() const { return {0.0, blend_start(), blend_end(), length()}; }
    // 32 points on each piece, as the library's grid gives every piece at least; q''' by
    // differences of q'' along it, as the library takes it (the jump of q''' at a
    // junction spread over the grid steps around it).
    std::vector<PathGridPoint> grid() const {
        std::vector<PathGridPoint> g;
        const auto ends = junctions();
        for (std::size_t piece = 0; piece + 1 < ends.size(); ++piece)
            for (int k = piece == 0 ? 0 : 1; k <= 32; ++k) {
                PathGridPoint p;
                p.s = ends[piece] + (ends[piece + 1] - ends[piece]) * k / 32.0;
                if (piece == 1) {
                    Eigen::Vector3d b[4];
                    const double len = 2.5 * d;
                    bezier(k / 32.0, b);
                    p.qp = b[1] / len;
                    p.qpp = b[2] / (len * len);
                    p.qppp = b[3] / (len * len * len);
                } else {
                    p.qp = piece == 0 ? e_in : e_out;
                }
                g.push_back(p);
            }
        g.back().s = length();
        for (std::size_t i = 0; i < g.size(); ++i) {
            const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(g.size() - 1, i + 1);
            g[i].qppp = (g[hi].qpp - g[lo].qpp) / (g[hi].s - g[lo].s);
        }
        return g;
    }
};

// The dilation a timed joint path needs to be within the limits at its samples every h
// seconds (rest before and after included): the largest max(v_i / V_i, sqrt(a_i / A_i),
// cbrt(j_i / J_i)) of the divided differences of the joints.
template <class Joints>
double needed_dilation(const TimeScaling& t, const Joints& q_of, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& j, double h) {
    std::vector<Eigen::Vector3d> q;
    for (long k = -3; k * h <= t.duration() + 4 * h; ++k) q.push_back(q_of(t.s_at(std::clamp(k * h, 0.0, t.duration()))));
    double r = 0.0;
    for (std::size_t k = 3; k < q.size(); ++k)
        for (int i = 0; i < 3; ++i) {
            const double d1 = std::abs(q[k][i] - q[k - 1][i]) / h;
            const double d2 = std::abs(q[k][i] - 2 * q[k - 1][i] + q[k - 2][i]) / (h * h);
            const double d3 = std::abs(q[k][i] - 3 * q[k - 1][i] + 3 * q[k - 2][i] - q[k - 3][i]) / (h * h * h);
            r = std::max({r, d1 / v[i], std::sqrt(d2 / a[i]), std::cbrt(d3 / j[i])});
        }
    return r;
}

}  // namespace

TEST_CASE("on a linear joint path the optimised profile is within 7 % of the closed-form S-curve",
          "[trajectory][jerk]") {
    const Eigen::Vector3d qp(0.8, -0.3, 0.5);
    const auto joints = [&](double s) -> Eigen::Vector3d { return qp * s; };
    const Eigen::Vector3d v = Eigen::Vector3d::Constant(1.0), a = Eigen::Vector3d::Constant(2.0);
    for (const double length : {0.05, 0.5, 3.0}) {
        for (const double jerk : {3.0, 30.0}) {
            INFO("length " << length << ", jerk " << jerk);
            const Eigen::Vector3d j = Eigen::Vector3d::Constant(jerk);
            std::vector<PathGridPoint> grid(201);
            for (std::size_t k = 0; k < grid.size(); ++k) {
                grid[k].s = length * static_cast<double>(k) / 200.0;
                grid[k].qp = qp;
            }
            grid.back().s = length;
            // Started from the S-curve chain under half the limits: far from the optimum.
            const TimeScaling start = jerk_limited_scaling(grid, {0.0, length}, 0.5 * v, 0.5 * a, 0.5 * j);
            const TimeScaling t = jerk_optimised_scaling(grid, start, v, a, j);
            CHECK(t.s_at(t.duration()) == Approx(length).epsilon(1e-12));
            const double m = qp.cwiseAbs().maxCoeff();  // the joint that binds
            const double best = seven_segment_time(length, 1.0 / m, 2.0 / m, jerk / m);
            const double h = std::min(2e-3, t.duration() / 400.0);
            const double lambda = std::max(1.0, needed_dilation(t, joints, v, a, j, h));
            const double feasible = lambda * t.duration();
            // The knots' speeds are joined by cubics in s whose slopes are differences of
            // those speeds, so the jerk's switches are spread over the knots around them:
            // 0-6 % slower than the optimum on these paths (most on the short ones).
            CHECK(feasible <= 1.07 * best);
            CHECK(feasible >= 0.999 * best);  // nothing within the limits beats the optimum
            CHECK(feasible < start.duration());
        }
    }
}

TEST_CASE("on curved joint paths the optimised profile dilated within the limits is never slower than its start",
          "[trajectory][jerk]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> amp(0.2, 1.5), freq(0.5, 4.0);
    for (int trial = 0; trial < 6; ++trial) {
        SinePath path;
        for (int i = 0; i < 3; ++i) {
            path.c[i] = amp(rng);
            path.w[i] = freq(rng);
        }
        const double length = 2.0;
        const Eigen::Vector3d v = Eigen::Vector3d::Constant(1.0), a = Eigen::Vector3d::Constant(2.0),
                              j = Eigen::Vector3d::Constant(6.0);
        const auto grid = path.grid(length, 800);
        const auto joints = [&](double s) { return path.q(s); };
        const double h = 2e-3;
        for (const double variation : {0.0, 1.25}) {
            INFO("trial " << trial << ", variation " << variation);
            const TimeScaling start = jerk_limited_scaling(grid, {0.0, 0.7, length}, v, a, j, variation);
            const double start_time = std::max(1.0, needed_dilation(start, joints, v, a, j, h)) * start.duration();
            const TimeScaling t = jerk_optimised_scaling(grid, start, v, a, j);
            const double lambda = std::max(1.0, needed_dilation(t, joints, v, a, j, h));
            // Dilated by lambda and a margin for what lies between the samples (they fall
            // elsewhere on the dilated profile), every sample is within the limits.
            const TimeScaling dilated = t.with_smoothing(0.0, lambda * 1.001);
            CHECK(needed_dilation(dilated, joints, v, a, j, h) <= 1.0);
            CHECK(dilated.duration() <= start_time);
            CHECK(dilated.s_at(dilated.duration()) == Approx(length).epsilon(1e-12));
        }
    }
}

TEST_CASE("a straight segment under a jerk limit with the optimised candidate: every sample within the limits",
          "[trajectory][jerk]") {
    PlanningSettings settings;
    const ActuatingMode mode = ActuatingMode::from_number(1);
    const Pose a{4.6, 2.7, deg_to_rad(12.0)}, b{5.1, 2.9, deg_to_rad(15.0)};
    const ModeEvaluator ev(settings.mechanism);
    REQUIRE(ev.is_valid(a, mode));
    REQUIRE(ev.is_valid(b, mode));
    for (const double jerk : {300.0, 5000.0}) {
        INFO("jerk " << jerk);
        TrajectoryOptions o;
        o.max_jerk_deg_s3 = jerk;
        o.dt = 0.002;
        const Trajectory tr = time_parameterize(settings, ModePath{{{a, mode}, {b, mode}}}, o);
        const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2),
                     jmax = deg_to_rad(o.max_jerk_deg_s3);
        double pv = 0.0, pa = 0.0, pj = 0.0;
        const auto& s = tr.samples;
        for (std::size_t k = 3; k < s.size(); ++k) {
            const double h = s[k].t - s[k - 1].t;
            if (std::abs(s[k - 1].t - s[k - 2].t - h) > 1e-9 || std::abs(s[k - 2].t - s[k - 3].t - h) > 1e-9) continue;
            for (int i = 0; i < 3; ++i) {
                pv = std::max(pv, std::abs(s[k].q[i] - s[k - 1].q[i]) / h);
                pa = std::max(pa, std::abs(s[k].q[i] - 2 * s[k - 1].q[i] + s[k - 2].q[i]) / (h * h));
                pj = std::max(pj, std::abs(s[k].q[i] - 3 * s[k - 1].q[i] + 3 * s[k - 2].q[i] - s[k - 3].q[i]) / (h * h * h));
            }
        }
        CHECK(pv <= vmax);
        CHECK(pa <= amax);
        CHECK(pj <= jmax);
    }
}

TEST_CASE("with a short corner blend the optimised profile dilated within the limits beats the S-curve chain",
          "[trajectory][jerk]") {
    // A blend 0.025 rad long (d = 0.01) at corners of 60 and 120 degrees: q''' of the order
    // of 1 / d^2, where the speed must drop; the lines on either side are 1 rad long.
    for (const double corner_deg : {60.0, 120.0}) {
        for (const double jerk : {6.0, 60.0}) {
            INFO("corner " << corner_deg << " deg, jerk " << jerk);
            BlendedPath path;
            const double turn = deg_to_rad(180.0 - corner_deg);
            path.c = Eigen::Vector3d(0.3, -0.2, 0.1);
            path.e_in = Eigen::Vector3d(0.8, 0.6, 0.0);
            path.e_out = Eigen::Vector3d(0.8 * std::cos(turn) - 0.6 * std::sin(turn),
                                         0.8 * std::sin(turn) + 0.6 * std::cos(turn), 0.0);
            const Eigen::Vector3d v = Eigen::Vector3d::Constant(1.0), a = Eigen::Vector3d::Constant(2.0),
                                  j = Eigen::Vector3d::Constant(jerk);
            const auto grid = path.grid();
            const auto joints = [&](double s) { return path.q(s); };
            const double h = 1e-3;
            const TimeScaling start = jerk_limited_scaling(grid, path.junctions(), v, a, j);
            const double start_time = std::max(1.0, needed_dilation(start, joints, v, a, j, h)) * start.duration();
            const TimeScaling t = jerk_optimised_scaling(grid, path.junctions(), start, 0.98 * v, 0.98 * a, 0.98 * j);
            CHECK(t.s_at(t.duration()) == Approx(path.length()).epsilon(1e-12));
            const double lambda = std::max(1.0, needed_dilation(t, joints, v, a, j, h));
            // Dilated by lambda and a margin for where the samples fall on the dilated
            // profile (q''' jumps at the blend's ends), every sample is within the limits.
            const TimeScaling dilated = t.with_smoothing(0.0, lambda * 1.01);
            CHECK(needed_dilation(dilated, joints, v, a, j, h) <= 1.0);
            // Resolved (no sample far beyond the limits it was solved under) and shorter.
            CHECK(lambda < 1.1);
            CHECK(dilated.duration() < start_time);
        }
    }
}

TEST_CASE("a blended zig-zag under a jerk limit: every sample within the limits and never slower than stopping",
          "[trajectory][jerk]") {
    PlanningSettings settings;
    const ActuatingMode mode = ActuatingMode::from_number(1);
    ModePath path;
    for (int k = 0; k <= 3; ++k)
        path.waypoints.push_back({Pose{4.2 + 0.3 * k, k % 2 ? 3.0 : 2.7, deg_to_rad(10.0 + k)}, mode});
    const ModeEvaluator ev(settings.mechanism);
    for (const Waypoint& w : path.waypoints) REQUIRE(ev.is_valid(w.pose, mode));
    for (const double jerk : {500.0, 5000.0}) {
        INFO("jerk " << jerk);
        TrajectoryOptions o;
        o.max_jerk_deg_s3 = jerk;
        o.blend = 0.1;
        const Trajectory tr = time_parameterize(settings, path, o);
        TrajectoryOptions stop = o;
        stop.blend = 0.0;
        const Trajectory stopped = time_parameterize(settings, path, stop);
        CHECK(tr.duration <= stopped.duration);
        const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2),
                     jmax = deg_to_rad(o.max_jerk_deg_s3);
        double pv = 0.0, pa = 0.0, pj = 0.0;
        const auto& s = tr.samples;
        for (std::size_t k = 3; k < s.size(); ++k) {
            const double h = s[k].t - s[k - 1].t;
            if (h < 1e-6 || std::abs(s[k - 1].t - s[k - 2].t - h) > 1e-9 || std::abs(s[k - 2].t - s[k - 3].t - h) > 1e-9)
                continue;
            for (int i = 0; i < 3; ++i) {
                pv = std::max(pv, std::abs(s[k].q[i] - s[k - 1].q[i]) / h);
                pa = std::max(pa, std::abs(s[k].q[i] - 2 * s[k - 1].q[i] + s[k - 2].q[i]) / (h * h));
                pj = std::max(pj, std::abs(s[k].q[i] - 3 * s[k - 1].q[i] + 3 * s[k - 2].q[i] - s[k - 3].q[i]) / (h * h * h));
            }
        }
        CHECK(pv <= vmax);
        CHECK(pa <= amax);
        CHECK(pj <= jmax);
    }
}

TEST_CASE("optimised jerk-limited profile: bad input is named", "[trajectory][jerk]") {
    std::vector<PathGridPoint> grid(51);
    for (std::size_t k = 0; k < grid.size(); ++k) {
        grid[k].s = static_cast<double>(k) / 50.0;
        grid[k].qp = Eigen::Vector3d(0.5, 0.2, 0.1);
    }
    const Eigen::Vector3d one = Eigen::Vector3d::Ones();
    const TimeScaling start = jerk_limited_scaling(grid, {0.0, 1.0}, one, one, one);
    Eigen::Vector3d bad = one;
    bad[1] = 0.0;
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, bad, one, one), Catch::Contains("max_velocity[1]"));
    bad[1] = std::nan("");
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, bad, one), Catch::Contains("max_acceleration[1]"));
    bad[1] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, one, bad), Catch::Contains("max_jerk[1]"));
    auto g = grid;
    g[7].s = g[6].s;
    CHECK_THROWS_WITH(jerk_optimised_scaling(g, start, one, one, one), Catch::Contains("grid"));
    g = grid;
    g[3].qppp[2] = std::nan("");
    CHECK_THROWS_WITH(jerk_optimised_scaling(g, start, one, one, one), Catch::Contains("grid"));
    g = grid;
    for (PathGridPoint& p : g) p.s *= 2.0;
    CHECK_THROWS_WITH(jerk_optimised_scaling(g, start, one, one, one), Catch::Contains("start"));
    JerkOptimisation o;
    o.intervals = 3;
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, one, one, o), Catch::Contains("intervals"));
    o = {};
    o.per_piece = 0;
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, one, one, o), Catch::Contains("per_piece"));
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, {0.0, std::nan(""), 1.0}, start, one, one, one),
                      Catch::Contains("junctions"));
    o = {};
    o.max_evaluations = -1;
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, one, one, o), Catch::Contains("max_evaluations"));
    CHECK_THROWS_AS(jerk_optimised_scaling({grid[0]}, start, one, one, one), Error);
}

}  // namespace test_jerk_optimal
