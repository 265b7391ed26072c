// The optimised jerk-limited profile (jerk_optimal.hpp): on a linear joint path against the
// closed-form 7-segment S-curve written here; on curved joint paths, dilated by what its
// own samples need (divided differences of the joints against the limits), never slower
// than the S-curve chain it starts from; within the limits on a straight segment of the
// mechanism; bad input named.

#include <catch2/catch.hpp>

#include <algorithm>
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

TEST_CASE("on a linear joint path the optimised profile is within 1 % of the closed-form S-curve",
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
            CHECK(feasible <= 1.01 * best);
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
    o.max_evaluations = -1;
    CHECK_THROWS_WITH(jerk_optimised_scaling(grid, start, one, one, one, o), Catch::Contains("max_evaluations"));
    CHECK_THROWS_AS(jerk_optimised_scaling({grid[0]}, start, one, one, one), Error);
}

}  // namespace test_jerk_optimal
