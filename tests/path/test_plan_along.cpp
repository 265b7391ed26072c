// plan_along, the plan along a given pose path without a planner (`vam plan --along`):
// its path is checked here by means it does not use (the independent re-check, the
// given polyline's length, the modes valid at the ends), and bad queries name the field.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/path/along.hpp"
#include "vam/path/verify.hpp"

namespace test_plan_along {

using namespace vam;

namespace {

Pose deg_pose(double x, double y, double phi_deg) { return Pose{x, y, deg_to_rad(phi_deg)}; }

// The demonstration's ends and a pose between them: the ends share no valid mode.
std::vector<Pose> demonstration_line() {
    return {deg_pose(4.2, 0.25, 10.0), deg_pose(5.925, 1.925, 10.0), deg_pose(7.65, 3.6, 10.0)};
}

PlanQuery along(const std::vector<Pose>& poses) {
    PlanQuery q;
    q.set_along(poses);
    return q;
}

bool same_pose(const Pose& a, const Pose& b) { return a.x == b.x && a.y == b.y && a.phi == b.phi; }

// The field of the vam::Error that `f` throws ("" when it throws none).
template <class F>
std::string error_field(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.field();
    }
    return "";
}

}  // namespace

TEST_CASE("plan_along schedules a pose path whose ends share no mode and its path passes the re-check") {
    const PlanningSettings settings;
    const std::vector<Pose> poses = demonstration_line();
    const PlanResult r = plan_along(along(poses), settings);
    REQUIRE(r.status == PlanStatus::Solved);
    CHECK(r.planner == "schedule");
    CHECK_FALSE(r.simplified);
    REQUIRE(r.path.waypoints.size() >= poses.size());
    CHECK(same_pose(r.path.waypoints.front().pose, poses.front()));
    CHECK(same_pose(r.path.waypoints.back().pose, poses.back()));

    // The exact re-check, called here on its own.
    const ModeEvaluator exact = settings.exact_evaluator();
    const PathCheck check = verify_path(exact, r.path, 0.0, poses.front(), poses.back());
    INFO(check.reason);
    CHECK(check.ok);
    CHECK(r.min_inv_kappa > settings.thresholds.min_inv_kappa);
    CHECK(r.max_psi_deg < settings.thresholds.max_psi_deg);

    // The path runs along the given polyline: the same length in the metric, and every
    // given pose is one of its waypoints, in order.
    const double rho = settings.mechanism.characteristic_length();
    double polyline = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) polyline += pose_distance(poses[i - 1], poses[i], rho);
    CHECK(r.length == Approx(polyline).epsilon(1e-9));
    std::size_t next = 0;
    for (const Waypoint& w : r.path.waypoints)
        if (next < poses.size() && same_pose(w.pose, poses[next])) ++next;
    CHECK(next == poses.size());

    // No mode is valid at both ends under the planning thresholds, so the path switches.
    const ModeEvaluator planning = settings.planning_evaluator();
    const ModeSet at_start = planning.valid_modes(poses.front()), at_goal = planning.valid_modes(poses.back());
    bool common = false;
    for (ActuatingMode m : all_actuating_modes()) common = common || (at_start.contains(m) && at_goal.contains(m));
    REQUIRE_FALSE(common);
    CHECK(r.switches >= 1);
    CHECK(at_start.contains(r.path.waypoints.front().mode));
    CHECK(at_goal.contains(r.path.waypoints.back().mode));
    CHECK(r.cost == Approx(r.length + settings.switch_cost * r.switches));
    CHECK(r.switches == r.path.switches());
}

TEST_CASE("plan_along keeps the end modes asked for and names a mode that is not valid") {
    const PlanningSettings settings;
    const std::vector<Pose> poses = demonstration_line();
    const ModeSet at_start = settings.planning_evaluator().valid_modes(poses.front());
    for (ActuatingMode m : all_actuating_modes()) {
        PlanQuery q = along(poses);
        q.start_mode = m;
        if (at_start.contains(m)) {
            const PlanResult r = plan_along(q, settings);
            REQUIRE(r.status == PlanStatus::Solved);
            CHECK(r.path.waypoints.front().mode == m);
        } else {
            CHECK(error_field([&] { plan_along(q, settings); }) == "pose 1");
        }
    }
}

TEST_CASE("plan_along names the pose that cannot carry the path") {
    const PlanningSettings settings;
    std::vector<Pose> poses = demonstration_line();
    poses.insert(poses.begin() + 2, deg_pose(100.0, 100.0, 0.0));  // far outside the workspace
    CHECK(error_field([&] { plan_along(along(poses), settings); }) == "pose 3");
}

TEST_CASE("plan_along refuses a query that is not a pose path naming the field") {
    const PlanningSettings settings;
    const std::vector<Pose> poses = demonstration_line();
    CHECK(error_field([&] { plan_along(PlanQuery{}, settings); }) == "along");
    CHECK(error_field([&] { plan_along(along({poses.front()}), settings); }) == "along");
    PlanQuery moved = along(poses);
    moved.goal.x += 0.1;  // the ends are no longer the path's
    CHECK(error_field([&] { plan_along(moved, settings); }) == "along");
    std::vector<Pose> nan = poses;
    nan[1].y = std::numeric_limits<double>::quiet_NaN();
    CHECK(error_field([&] { plan_along(along(nan), settings); }) == "along[1].y");
    PlanQuery unseeded = along(poses);
    unseeded.seed = 0;
    CHECK(error_field([&] { plan_along(unseeded, settings); }) == "seed");
}

}  // namespace test_plan_along
