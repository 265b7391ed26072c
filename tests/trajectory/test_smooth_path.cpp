// Smoothed, time-optimal trajectories along given curves (docs/planner.md, "Smoothing" and
// "Timing"): the time-optimal solver against a closed form and against dynamic programming
// on a fine (s, sdot) grid written here; the blends' geometry; the curve validator; zig-zags
// with and without a jerk limit; a path that turns back on itself; the options' checks.
// No planner: tests/planner/test_trajectory_smooth.cpp times planned paths.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "trajectory_checks.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/trajectory/curve_validator.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/time_optimal.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_smooth_path {

using namespace vam;

namespace {

// A zig-zag in mode 1 across the middle of the workspace (every pose valid and far from
// the thresholds), corners turning by ~90 degrees.
std::vector<Pose> zigzag() {
    std::vector<Pose> p;
    for (int k = 0; k <= 5; ++k) p.push_back(Pose{4.0 + 0.4 * k, k % 2 ? 3.1 : 2.7, deg_to_rad(10.0 + k)});
    return p;
}

ModePath in_one_mode(const std::vector<Pose>& poses, ActuatingMode mode) {
    ModePath path;
    for (const Pose& p : poses) path.waypoints.push_back({p, mode});
    return path;
}

// q(s) of a curve's actuated joints through the IK alone, unwrapped against `near`.
Eigen::Vector3d joints(const Mechanism& m, const SmoothCurve& c, double s, const Eigen::Vector3d& near) {
    Posture q;
    REQUIRE(inverse_kinematics(m, c.pose(s), q));
    const auto a = actuated_joints(m, q, c.mode());
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = near[i] + std::remainder(a[i] - near[i], 2 * kPi);
    return v;
}

// The time optimum of a rest-to-rest motion along `c` by dynamic programming on a grid of
// (s, x = sdot^2): ns + 1 points of s, nx + 1 levels of x; between neighbouring points
// sddot = (x' - x) / (2 ds) is constant and the limits hold at both ends; the least time
// to each (s, x) from rest. The controls between two levels are spaced dx / (2 ds), so
// the levels must be much finer than the s grid: nx >> ns. q' and q'' come from finite
// differences of the IK, not from the library's Jacobians.
double dp_optimum(const Mechanism& m, const SmoothCurve& c, double vmax, double amax, int ns, int nx) {
    const double len = c.length(), ds = len / ns, h = 1e-4;
    std::vector<Eigen::Vector3d> qp(ns + 1), qpp(ns + 1);
    for (int i = 0; i <= ns; ++i) {
        const double s = i * ds;
        const double base = std::clamp(s, h, len - h);  // centred stencil inside the curve
        const Eigen::Vector3d q0 = joints(m, c, base - h, Eigen::Vector3d::Zero());
        const Eigen::Vector3d q1 = joints(m, c, base, q0), q2 = joints(m, c, base + h, q1);
        const Eigen::Vector3d d1 = (q2 - q0) / (2 * h), d2 = (q2 - 2 * q1 + q0) / (h * h);
        qp[i] = d1 + (s - base) * d2;
        qpp[i] = d2;
    }
    const double inf = std::numeric_limits<double>::infinity();
    // The sddot interval at (i, x) (empty when lo > hi).
    auto bounds = [&](int i, double x, double& lo, double& hi) {
        lo = -inf;
        hi = inf;
        for (int j = 0; j < 3; ++j) {
            if (qp[i][j] * qp[i][j] * x > vmax * vmax) {
                lo = inf;
                return;
            }
            const double a = (-amax - qpp[i][j] * x) / qp[i][j], b = (amax - qpp[i][j] * x) / qp[i][j];
            lo = std::max(lo, std::min(a, b));
            hi = std::min(hi, std::max(a, b));
        }
    };
    double xtop = 0.0;  // the largest sdot^2 the velocity limits allow anywhere
    for (int i = 0; i <= ns; ++i) xtop = std::max(xtop, vmax * vmax / qp[i].cwiseAbs2().maxCoeff());
    const double dx = xtop / nx;
    std::vector<double> cost(nx + 1, inf), next(nx + 1), lo0(nx + 1), hi0(nx + 1), lo1(nx + 1), hi1(nx + 1);
    cost[0] = 0.0;
    for (int k = 0; k <= nx; ++k) bounds(0, k * dx, lo0[k], hi0[k]);
    for (int i = 0; i < ns; ++i) {
        for (int k = 0; k <= nx; ++k) bounds(i + 1, k * dx, lo1[k], hi1[k]);
        std::fill(next.begin(), next.end(), inf);
        for (int a = 0; a <= nx; ++a) {
            if (cost[a] == inf || lo0[a] > hi0[a]) continue;
            const double xa = a * dx;
            // The levels some feasible sddot reaches from here.
            const int b0 = std::max(0, static_cast<int>(std::ceil((xa + 2 * ds * lo0[a]) / dx - 1e-9)));
            const int b1 = std::min(nx, static_cast<int>(std::floor((xa + 2 * ds * hi0[a]) / dx + 1e-9)));
            for (int b = b0; b <= b1; ++b) {
                if (a == 0 && b == 0) continue;
                const double xb = b * dx, u = (xb - xa) / (2 * ds);
                if (u < lo1[b] || u > hi1[b]) continue;
                next[b] = std::min(next[b], cost[a] + 2 * ds / (std::sqrt(xa) + std::sqrt(xb)));
            }
        }
        cost.swap(next);
        lo0.swap(lo1);
        hi0.swap(hi1);
    }
    return cost[0];
}

PlanningSettings default_settings() { return PlanningSettings{}; }

}  // namespace

TEST_CASE("time-optimal scaling matches the closed form on a path of constant tangent") {
    // q' constant, q'' = 0: accelerate at a / |q'|max, cruise at v / |q'|max, decelerate.
    const Eigen::Vector3d qp(0.5, -0.2, 0.1);
    const double v = 1.0, a = 2.0;
    for (const double len : {3.0, 0.5}) {
        std::vector<PathGridPoint> grid(2001);
        for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = {len * i / 2000.0, qp, Eigen::Vector3d::Zero()};
        const TimeScaling ts = time_optimal_scaling(
            grid, {std::make_shared<JointVelocityConstraint>(v), std::make_shared<JointAccelerationConstraint>(a)});
        const double vs = v / 0.5, as = a / 0.5;
        const double expected = len >= vs * vs / as ? len / vs + vs / as : 2.0 * std::sqrt(len / as);
        INFO("length " << len);
        CHECK(ts.duration() == Approx(expected).epsilon(2e-3));
        CHECK(ts.s_at(0.0) == 0.0);
        CHECK(ts.s_at(ts.duration()) == len);
        CHECK(ts.s_at(0.5 * ts.duration()) == Approx(0.5 * len).epsilon(1e-3));  // symmetric profile
    }
}

TEST_CASE("smoothing a time scaling keeps rest at both ends and is monotone") {
    std::vector<PathGridPoint> grid(401);
    for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = {2.0 * i / 400.0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()};
    const TimeScaling base = time_optimal_scaling(
        grid, {std::make_shared<JointVelocityConstraint>(1.0), std::make_shared<JointAccelerationConstraint>(1.0)});
    const TimeScaling smooth = base.with_smoothing(0.4, 1.3);
    CHECK(smooth.duration() == Approx(1.3 * (base.duration() + 0.4)));
    CHECK(smooth.s_at(0.0) == 0.0);
    CHECK(smooth.s_at(smooth.duration()) == 2.0);
    double prev = 0.0, peak_v = 0.0;
    const double h = 1e-3;
    for (double t = h; t <= smooth.duration(); t += h) {
        const double s = smooth.s_at(t);
        CHECK(s >= prev - 1e-15);
        peak_v = std::max(peak_v, (s - prev) / h);
        prev = s;
    }
    CHECK(peak_v <= 1.0 / 1.3 + 1e-6);  // averaging never exceeds the profile's speed
    CHECK((smooth.s_at(h) - smooth.s_at(0.0)) / h < 1e-3);  // at rest at the start
}

TEST_CASE("blended curves: exact ends, tangent and curvature continuous, within the blend distance") {
    const PlanningSettings settings = default_settings();
    const CurveValidator v = make_curve_validator(settings);
    const auto poses = zigzag();
    const ActuatingMode mode = ActuatingMode::from_number(1);
    for (const double blend : {0.05, 0.2}) {
        const SmoothRun run = smooth_run(v, poses, mode, blend);
        REQUIRE(run.curves.size() == 1);
        CHECK(run.stops.empty());
        CHECK(run.blends == 4);
        const SmoothCurve& c = run.curves[0];
        const Pose a = c.pose(0.0), b = c.pose(c.length());
        CHECK((a.x == poses.front().x && a.y == poses.front().y && a.phi == poses.front().phi));
        CHECK((b.x == poses.back().x && b.y == poses.back().y && b.phi == poses.back().phi));
        for (double s : c.junctions()) {
            if (s <= 0.0 || s >= c.length()) continue;
            Eigen::Vector3d l1, l2, r1, r2;
            c.derivatives(s - 1e-9, l1, l2);
            c.derivatives(s + 1e-9, r1, r2);
            CHECK((l1 - r1).norm() < 1e-6);
            CHECK((l2 - r2).norm() < 1e-3 / blend);  // zero curvature on both sides of a junction
        }
        // Each given corner lies within `blend` of the curve (dense samples in s).
        const double rho = settings.mechanism.characteristic_length();
        for (std::size_t k = 1; k + 1 < poses.size(); ++k) {
            double nearest = std::numeric_limits<double>::infinity();
            for (int j = 0; j <= 20000; ++j) nearest = std::min(nearest, pose_distance(c.pose(c.length() * j / 20000), poses[k], rho));
            INFO("corner " << k << ", blend " << blend);
            CHECK(nearest <= blend * (1 + 1e-9));
            if (blend < 0.1) CHECK(nearest >= 0.5 * blend);  // the blend uses the room it is given
        }
    }
    const SmoothRun none = smooth_run(v, poses, mode, 0.0);
    CHECK(none.curves.size() == 5);
    CHECK(none.stops.size() == 4);
    CHECK(none.stops[0] == StopReason::Requested);
}

TEST_CASE("the curve validator applies the exact thresholds tightened by a tenth of the margins") {
    PlanningSettings settings;
    const CurveValidator v = make_curve_validator(settings);
    const ModeEvaluator ev(settings.mechanism, settings.index,
                           settings.thresholds.tightened(0.1 * settings.inv_kappa_margin, 0.1 * settings.psi_margin_deg));
    std::uint32_t state = 12345;
    auto uniform = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0; };
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    int disagreements = 0, valid = 0;
    for (int i = 0; i < 2000; ++i) {
        const Pose p{2.0 + 6.0 * uniform(), 0.5 + 5.5 * uniform(), deg_to_rad(-30.0 + 60.0 * uniform())};
        const ActuatingMode m = ActuatingMode::from_number(1 + static_cast<int>(8 * uniform()) % 8);
        if (v.pose_valid(p, m) != ev.is_valid(p, m)) ++disagreements;
        if (v.exactly_valid(p, m) != exact.is_valid(p, m)) ++disagreements;
        if (v.pose_valid(p, m)) ++valid;
    }
    CHECK(disagreements == 0);
    CHECK(valid > 100);
    CHECK_FALSE(v.min_distance(Pose{5, 3, 0}).has_value());  // no scene yet
    CHECK(v.step() == verification_step(settings.mechanism.characteristic_length()));
}

TEST_CASE("trajectory duration is within 1.5 % of a dynamic-programming optimum of the same path") {
    const PlanningSettings settings = default_settings();
    const Mechanism& m = settings.mechanism;
    const ActuatingMode mode = ActuatingMode::from_number(1);
    const std::vector<Pose> all = zigzag();
    const std::vector<Pose> poses(all.begin(), all.begin() + 4);
    TrajectoryOptions o;
    o.limit_fraction = 1.0;  // the full limits, as the DP uses
    o.blend = 0.1;
    const SmoothRun run = smooth_run(make_curve_validator(settings), poses, mode, o.blend);
    REQUIRE(run.curves.size() == 1);
    const Trajectory tr = time_parameterize(settings, in_one_mode(poses, mode), o);
    const double optimum = dp_optimum(m, run.curves[0], deg_to_rad(o.max_velocity_deg_s),
                                      deg_to_rad(o.max_acceleration_deg_s2), 100, 16000);
    // Measured: library 1.7912 s, DP 1.8002 s; a forward-backward integration of the same
    // curve on 2e5 points gives 1.7904 s. The DP's discretisation is conservative and
    // converges from above: on the first two motions alone 1.2463, 1.2431 and 1.2382 s at
    // (ns, nx) = (50, 4000), (100, 8000), (200, 32000), against the library's 1.2337 s.
    INFO("library " << tr.duration << " s, dynamic programming " << optimum << " s");
    CHECK(std::abs(tr.duration / optimum - 1.0) < 0.015);
}

TEST_CASE("zig-zag trajectory: valid, within the limits, no stop at the corners, faster than rest to rest") {
    const PlanningSettings settings = default_settings();
    const ModePath path = in_one_mode(zigzag(), ActuatingMode::from_number(1));
    TrajectoryOptions o;
    o.blend = 0.1;
    const Trajectory tr = time_parameterize(settings, path, o);
    const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2);
    CHECK(tr.stops.empty());
    CHECK(tr.blends == 4);
    vam::test::check_samples_valid(tr, ModeEvaluator(settings.mechanism, settings.index, settings.thresholds));
    CHECK(vam::test::peak_divided_difference(tr, 1, 1e-4) <= vmax * 1.01);
    CHECK(vam::test::peak_divided_difference(tr, 2, 1e-4) <= amax * 1.01);
    vam::test::check_rest(tr, amax, true);
    CHECK(tr.min_inv_kappa > 0.15);
    CHECK(tr.max_psi_deg < 75.0);

    o.blend = 0.0;
    const Trajectory stops = time_parameterize(settings, path, o);
    CHECK(stops.stops.size() == 4);
    vam::test::check_rest(stops, amax, true);
    CHECK(tr.duration < 0.85 * stops.duration);  // measured 0.80
}

TEST_CASE("with a jerk limit the sampled jerk, acceleration and velocity stay within the limits") {
    const PlanningSettings settings = default_settings();
    const ModePath path = in_one_mode(zigzag(), ActuatingMode::from_number(1));
    TrajectoryOptions o;
    o.blend = 0.1;
    o.max_jerk_deg_s3 = 400.0;
    const Trajectory tr = time_parameterize(settings, path, o);
    CHECK(vam::test::peak_divided_difference(tr, 1, 1e-4) <= deg_to_rad(o.max_velocity_deg_s) * 1.01);
    CHECK(vam::test::peak_divided_difference(tr, 2, 1e-4) <= deg_to_rad(o.max_acceleration_deg_s2) * 1.01);
    const double jerk = vam::test::peak_divided_difference(tr, 3, 1e-4);
    CHECK(jerk <= deg_to_rad(o.max_jerk_deg_s3) * 1.01);
    CHECK(jerk >= 0.5 * deg_to_rad(o.max_jerk_deg_s3));  // the limit is what shapes the timing
    vam::test::check_rest(tr, deg_to_rad(o.max_acceleration_deg_s2), false);
    vam::test::check_samples_valid(tr, ModeEvaluator(settings.mechanism, settings.index, settings.thresholds));
}

TEST_CASE("a path that turns back on itself stops at the turn, and only there") {
    const PlanningSettings settings = default_settings();
    const ActuatingMode mode = ActuatingMode::from_number(1);
    const std::vector<Pose> poses{{4.5, 2.8, 0.2}, {5.3, 3.0, 0.25}, {4.6, 2.83, 0.21}, {5.0, 3.3, 0.2}};
    const Trajectory tr = time_parameterize(settings, in_one_mode(poses, mode), TrajectoryOptions{});
    REQUIRE(tr.stops.size() == 1);
    CHECK(tr.stops[0].reason == StopReason::Reversal);
    CHECK(tr.stops[0].pose.x == poses[1].x);
    CHECK(tr.blends == 1);
    vam::test::check_rest(tr, deg_to_rad(TrajectoryOptions{}.max_acceleration_deg_s2), true);
}

TEST_CASE("trajectory options: jerk and blend are validated") {
    const PlanningSettings settings = default_settings();
    const ModePath path = in_one_mode(zigzag(), ActuatingMode::from_number(1));
    for (const double bad : {-1.0, std::nan("")}) {
        TrajectoryOptions o;
        o.max_jerk_deg_s3 = bad;
        CHECK_THROWS_AS(time_parameterize(settings, path, o), Error);
        o = TrajectoryOptions{};
        o.blend = bad;
        CHECK_THROWS_AS(time_parameterize(settings, path, o), Error);
    }
    // A path through an invalid pose is rejected, not timed.
    const ModePath bad_path = in_one_mode({{4.5, 2.8, 0.2}, {9.5, 0.5, 0.2}}, ActuatingMode::from_number(1));
    CHECK_THROWS_AS(time_parameterize(settings, bad_path, TrajectoryOptions{}), Error);
    // A waypoint far outside the workspace is rejected at once, naming it.
    const ModePath far = in_one_mode({{4.5, 2.8, 0.2}, {1e7, 0.0, 0.2}}, ActuatingMode::from_number(1));
    CHECK_THROWS_WITH(time_parameterize(settings, far, TrajectoryOptions{}), Catch::Contains("waypoints[1]"));
}

}  // namespace test_smooth_path
