// verify_path, the independent final re-check: it catches broken paths and reports
// where and why.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/dynamics/static_torque_limit.hpp"
#include "vam/path/settings.hpp"
#include "vam/path/verify.hpp"

namespace test_verify {

using namespace vam;

namespace {

// A pose valid (exact thresholds) in two modes, seeded search.
Pose two_mode_pose(const ModeEvaluator& ev, ActuatingMode& a, ActuatingMode& b) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(3.0, 7.0), uy(1.5, 5.0), up(-0.5, 0.5);
    for (;;) {
        const Pose p{ux(rng), uy(rng), up(rng)};
        const ModeSet s = ev.valid_modes(p);
        if (s.size() < 2) continue;
        int n = 0;
        for (ActuatingMode m : all_actuating_modes())
            if (s.contains(m)) (n++ == 0 ? a : b) = m;
        return p;
    }
}

}  // namespace

TEST_CASE("verify_path accepts a valid switch and rejects a switch with a moved pose") {
    const ModeEvaluator exact{Mechanism()};
    ActuatingMode a, b;
    const Pose p = two_mode_pose(exact, a, b);
    ModePath ok{{{p, a}, {p, b}}};
    const PathCheck good = verify_path(exact, ok);
    REQUIRE(good.ok);
    REQUIRE(good.reason.empty());
    REQUIRE(good.min_inv_kappa > 0.15);
    REQUIRE(good.max_psi_deg < 75.0);

    ModePath moved = ok;
    moved.waypoints[1].pose.y = std::nextafter(p.y, 100.0);
    const PathCheck bad = verify_path(exact, moved);
    REQUIRE_FALSE(bad.ok);
    REQUIRE(bad.failure.waypoint == 0);
    REQUIRE(bad.reason.find("switch") != std::string::npos);
}

TEST_CASE("verify_path finds the first invalid sample of a motion and names the index") {
    const Mechanism mech;
    const ModeEvaluator exact{mech};
    ActuatingMode a, b;
    const Pose p = two_mode_pose(exact, a, b);
    // Walk from p along +x until the pose leaves mode a's valid region, then beyond.
    Pose q = p;
    while (exact.is_valid(q, a)) q.x += 0.01;
    q.x += 0.2;
    const ModePath path{{{p, a}, {q, a}}};
    const PathCheck check = verify_path(exact, path);
    REQUIRE_FALSE(check.ok);
    REQUIRE(check.failure.waypoint == 0);
    REQUIRE(check.failure.sample > 0);
    REQUIRE(check.failure.mode == a);
    REQUIRE(!exact.is_valid(check.failure.pose, a));
    REQUIRE(check.failure.pose.x > p.x);
    REQUIRE((check.reason.find("kappa_F^-1") != std::string::npos || check.reason.find("psi") != std::string::npos ||
             check.reason.find("reachable") != std::string::npos || check.reason.find("singularity") != std::string::npos));
    // Extremes are reported where they occur.
    REQUIRE(check.min_inv_kappa == Approx(exact.evaluate(check.min_inv_kappa_at.pose, a).inv_kappa));
}

TEST_CASE("verify_path checks start and goal, the step and its input") {
    const ModeEvaluator exact{Mechanism()};
    ActuatingMode a, b;
    const Pose p = two_mode_pose(exact, a, b);
    const ModePath path{{{p, a}}};
    REQUIRE(verify_path(exact, path, 0.0, p, p).ok);
    REQUIRE_FALSE(verify_path(exact, path, 0.0, Pose{p.x + 0.1, p.y, p.phi}, p).ok);
    REQUIRE_FALSE(verify_path(exact, path, 0.0, p, Pose{p.x, p.y, p.phi + 0.1}).ok);
    REQUIRE_THROWS_AS(verify_path(exact, path, 0.01), vam::Error);  // coarser than the re-check step
    REQUIRE_THROWS_AS(verify_path(exact, ModePath{}), vam::Error);
    REQUIRE(verification_step(5.0 / std::sqrt(3.0)) == Approx(0.005).epsilon(1e-3));
}

TEST_CASE("the planning evaluator holds static torques a margin inside the limit, and the exact one at it") {
    PlanningSettings s;
    CHECK(s.exact_evaluator().torque_limit() == nullptr);  // the paper's geometry has no torque limit
    Geometry g;
    DynamicsParameters d;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.platform.mass = 0.5;
    d.gravity = Eigen::Vector2d(0.0, -9.81);
    d.max_torque = LegValues{{1.0, 1.0, 1.0}};
    g.dynamics = d;
    s.mechanism = Mechanism(g);
    s.torque_margin = 0.05;
    REQUIRE(s.exact_evaluator().torque_limit() != nullptr);
    CHECK(s.exact_evaluator().torque_limit()->bound() == 1.0);
    CHECK(s.planning_evaluator().torque_limit()->bound() == Approx(0.95));
    for (const double bad : {-0.01, 1.0, std::nan("")}) {
        s.torque_margin = bad;
        REQUIRE_THROWS_WITH(s.validate(), Catch::Contains("settings.torque_margin"));
    }
}

TEST_CASE("the motion-check step is bounded by the platform's size, so a check's work is bounded") {
    PlanningSettings s;
    const double rho = s.mechanism.characteristic_length();
    s.check_step = 1e-4 * rho;
    CHECK_NOTHROW(s.validate());
    s.check_step = rho;
    CHECK_NOTHROW(s.validate());
    for (const double bad : {0.5e-4 * rho, 1e-300, 1.01 * rho, 1e300}) {
        s.check_step = bad;
        REQUIRE_THROWS_WITH(s.validate(), Catch::Contains("settings.check_step"));
    }
}

}  // namespace test_verify
