// Jerk-limited timing (jerk_profile.hpp): the profile on a linear joint path against the
// closed-form S-curve written here, its sampled speed, acceleration and jerk within the
// bounds, and on a straight segment of the mechanism every output sample within the
// limits (by divided differences of the sampled joints) and no faster than the
// time-optimal motion of its most-moving joint alone.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/jerk_profile.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_jerk_timing {

using namespace vam;

namespace {

// The time-optimal rest-to-rest motion over distance L under |v| <= V, |a| <= A,
// |j| <= J (the 7-segment S-curve), in closed form (Biagiotti & Melchiorri, "Trajectory
// Planning for Automatic Machines and Robots", 2008, section 3.4 with zero boundary speeds).
double scurve_time(double L, double V, double A, double J) {
    // Accelerating to V: with A reached when V J >= A^2.
    const double ta = V * J >= A * A ? V / A + A / J : 2.0 * std::sqrt(V / J);
    const double cruise = L / V - ta;  // both ramps together cover V ta
    if (cruise >= 0.0) return ta + L / V;
    // V is not reached: the peak speed is what fits L.
    if (L >= 2.0 * A * A * A / (J * J)) {
        const double tj = A / J;
        const double t1 = tj / 2.0 + std::sqrt(tj * tj / 4.0 + L / A);  // one ramp
        return 2.0 * t1;
    }
    return 4.0 * std::cbrt(L / (2.0 * J));
}

std::vector<PathGridPoint> linear_grid(const Eigen::Vector3d& qp, double length, int n) {
    std::vector<PathGridPoint> g(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) {
        g[static_cast<std::size_t>(i)].s = length * i / n;
        g[static_cast<std::size_t>(i)].qp = qp;
    }
    g.back().s = length;
    return g;
}

// Peaks of the k-th finite differences of s(t) at step h.
struct Peaks {
    double v = 0.0, a = 0.0, j = 0.0;
};
Peaks sampled(const TimeScaling& t, double h) {
    std::vector<double> s;
    for (long k = -3; k * h <= t.duration() + 4 * h; ++k) s.push_back(t.s_at(std::clamp(k * h, 0.0, t.duration())));
    Peaks p;
    for (std::size_t k = 3; k < s.size(); ++k) {
        p.v = std::max(p.v, std::abs(s[k] - s[k - 1]) / h);
        p.a = std::max(p.a, std::abs(s[k] - 2 * s[k - 1] + s[k - 2]) / (h * h));
        p.j = std::max(p.j, std::abs(s[k] - 3 * s[k - 1] + 3 * s[k - 2] - s[k - 3]) / (h * h * h));
    }
    return p;
}

}  // namespace

TEST_CASE("a jerk-limited speed change: time and distance of the two cases", "[trajectory][jerk]") {
    // A reached (dv >= A^2 / J): ramp A / J, hold, ramp; otherwise two ramps of sqrt(dv / J).
    const SpeedChange big = jerk_limited_change(0.5, 3.5, 2.0, 4.0);
    CHECK(big.time == Approx(3.0 / 2.0 + 2.0 / 4.0));
    CHECK(big.distance == Approx(2.0 * big.time));
    const SpeedChange small = jerk_limited_change(1.0, 0.5, 2.0, 4.0);
    CHECK(small.time == Approx(2.0 * std::sqrt(0.5 / 4.0)));
    CHECK(small.distance == Approx(0.75 * small.time));
    CHECK(jerk_limited_change(1.0, 1.0, 2.0, 4.0).time == 0.0);
}

TEST_CASE("on a linear joint path the jerk-limited timing is the closed-form S-curve", "[trajectory][jerk]") {
    // q' constant, q'' = q''' = 0: the bounds in s are the joint limits over max |q'_i|,
    // and the time-optimal motion is the S-curve under them, in every regime (V reached
    // or not, A reached or not).
    const Eigen::Vector3d qp(0.5, -0.8, 0.1);
    const double v = 0.8, a = 1.5;
    for (const double j : {0.5, 3.0, 40.0}) {
        for (const double length : {0.01, 0.3, 2.0, 9.0}) {
            INFO("jerk " << j << ", length " << length);
            const TimeScaling t = jerk_limited_scaling(linear_grid(qp, length, 200), {0.0, length}, v, a, j);
            const double m = 0.8;  // max |q'_i|
            CHECK(t.duration() == Approx(scurve_time(length, v / m, a / m, j / m)).epsilon(1e-9));
            CHECK(t.s_at(t.duration()) == length);
            // Cut into pieces, the chain stops accelerating at each cut: never faster.
            const TimeScaling cut =
                jerk_limited_scaling(linear_grid(qp, length, 200), {0.0, 0.3 * length, 0.5 * length, length}, v, a, j);
            CHECK(cut.duration() >= t.duration() * (1.0 - 1e-12));
            const Peaks p = sampled(cut, 1e-3 * cut.duration());
            CHECK(p.v <= v / m * (1.0 + 1e-6));
            CHECK(p.a <= a / m * (1.0 + 1e-3));
            CHECK(p.j <= j / m * (1.0 + 1e-3));
        }
    }
}

TEST_CASE("jerk-limited timing of a curved joint path keeps every joint within its bounds", "[trajectory][jerk]") {
    // q(s) = c sin(w s) per joint: q', q'', q''' known in closed form; the joints' motion
    // along the timed s(t) is checked by finite differences of q(s(t)).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> amp(0.2, 1.5), freq(0.5, 4.0);
    for (int trial = 0; trial < 6; ++trial) {
        Eigen::Vector3d c, w;
        for (int i = 0; i < 3; ++i) {
            c[i] = amp(rng);
            w[i] = freq(rng);
        }
        const double length = 2.0, v = 1.0, a = 2.0, j = 6.0;
        std::vector<PathGridPoint> grid(801);
        for (std::size_t k = 0; k < grid.size(); ++k) {
            const double s = length * static_cast<double>(k) / 800.0;
            grid[k].s = s;
            for (int i = 0; i < 3; ++i) {
                grid[k].qp[i] = c[i] * w[i] * std::cos(w[i] * s);
                grid[k].qpp[i] = -c[i] * w[i] * w[i] * std::sin(w[i] * s);
                grid[k].qppp[i] = -c[i] * w[i] * w[i] * w[i] * std::cos(w[i] * s);
            }
        }
        for (const double variation : {0.0, 1.25}) {
            INFO("trial " << trial << ", variation " << variation);
            const TimeScaling t = jerk_limited_scaling(grid, {0.0, 0.7, length}, v, a, j, variation);
            const double h = 2e-3;
            std::vector<Eigen::Vector3d> q;
            for (long k = -3; k * h <= t.duration() + 4 * h; ++k) {
                const double s = t.s_at(std::clamp(k * h, 0.0, t.duration()));
                q.push_back(c.cwiseProduct((w * s).array().sin().matrix()));
            }
            double pv = 0.0, pa = 0.0, pj = 0.0;
            for (std::size_t k = 3; k < q.size(); ++k) {
                pv = std::max(pv, (q[k] - q[k - 1]).cwiseAbs().maxCoeff() / h);
                pa = std::max(pa, (q[k] - 2 * q[k - 1] + q[k - 2]).cwiseAbs().maxCoeff() / (h * h));
                pj = std::max(pj, (q[k] - 3 * q[k - 1] + 3 * q[k - 2] - q[k - 3]).cwiseAbs().maxCoeff() / (h * h * h));
            }
            CHECK(pv <= v * 1.001);
            CHECK(pa <= a * 1.001);
            CHECK(pj <= j * 1.001);
            CHECK(t.s_at(t.duration()) == length);
        }
    }
}

TEST_CASE("a straight segment under a jerk limit: within the limits and near the one-joint optimum",
          "[trajectory][jerk]") {
    PlanningSettings settings;
    const ActuatingMode mode = ActuatingMode::from_number(1);
    const Pose a{4.6, 2.7, deg_to_rad(12.0)}, b{5.1, 2.9, deg_to_rad(15.0)};
    const ModeEvaluator ev(settings.mechanism);
    REQUIRE(ev.is_valid(a, mode));
    REQUIRE(ev.is_valid(b, mode));
    TrajectoryOptions o;
    o.max_jerk_deg_s3 = 300.0;
    o.dt = 0.002;
    const Trajectory tr = time_parameterize(settings, ModePath{{{a, mode}, {b, mode}}}, o);
    const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2),
                 jmax = deg_to_rad(o.max_jerk_deg_s3);
    // Limits by finite differences of the sampled joints (uniform samples only).
    double pv = 0.0, pa = 0.0, pj = 0.0, moved = 0.0;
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
    for (int i = 0; i < 3; ++i) moved = std::max(moved, std::abs(s.back().q[i] - s.front().q[i]));
    CHECK(pv <= vmax);
    CHECK(pa <= amax);
    CHECK(pj <= jmax);
    // No motion of the joints can beat the most-moving joint's own time-optimal motion;
    // the other joints, the 97 % safety factor and the conservative bounds keep it within
    // 30 % of it here (measured 1.23).
    const double bound = scurve_time(moved, vmax, amax, jmax);
    CHECK(tr.duration >= bound);
    CHECK(tr.duration <= 1.3 * bound);
}

TEST_CASE("jerk-limited timing: bad input is named", "[trajectory][jerk]") {
    const auto grid = linear_grid(Eigen::Vector3d(0.5, 0.2, 0.1), 1.0, 50);
    CHECK_THROWS_WITH(jerk_limited_scaling(grid, {0.0, 1.0}, 0.0, 1.0, 1.0), Catch::Contains("max_velocity"));
    CHECK_THROWS_WITH(jerk_limited_scaling(grid, {0.0, 1.0}, 1.0, std::nan(""), 1.0), Catch::Contains("max_acceleration"));
    CHECK_THROWS_WITH(jerk_limited_scaling(grid, {0.0, 1.0}, 1.0, 1.0, -2.0), Catch::Contains("max_jerk"));
    CHECK_THROWS_WITH(jerk_limited_scaling(grid, {0.0, 0.5}, 1.0, 1.0, 1.0), Catch::Contains("junctions"));
    CHECK_THROWS_WITH(jerk_limited_scaling(grid, {0.0, 0.6, 0.4, 1.0}, 1.0, 1.0, 1.0), Catch::Contains("junctions[2]"));
    auto bad = grid;
    bad[7].s = bad[6].s;
    CHECK_THROWS_WITH(jerk_limited_scaling(bad, {0.0, 1.0}, 1.0, 1.0, 1.0), Catch::Contains("grid[7].s"));
    bad = grid;
    bad[3].qpp[1] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(jerk_limited_scaling(bad, {0.0, 1.0}, 1.0, 1.0, 1.0), Catch::Contains("grid[3]"));
    CHECK_THROWS_AS(jerk_limited_scaling({grid[0]}, {0.0, 1.0}, 1.0, 1.0, 1.0), Error);
}

}  // namespace test_jerk_timing
