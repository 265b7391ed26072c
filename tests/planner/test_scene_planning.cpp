// Planning with physical feasibility (docs/conventions.md section 7): pegs.json makes the
// demonstration's straight motion collide, wall_gap.json's wall blocks the platform so
// that P crosses it in the gap, every planner still solves the demonstration query, and
// every path re-checks with the scene; infeasible start / goal poses name their cause;
// the motion validator cannot be fooled by a wall thinner than its sampling step.

#include <catch2/catch.hpp>

#include "committed_scenes.hpp"
#include "input_errors.hpp"

#include <memory>
#include <string>
#include <vector>


#include "vam/base/error.hpp"
#include "vam/kinematics/pose.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/schedule.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"
#include "vam/path/verify.hpp"

namespace test_scene_planning {

using namespace vam;
using namespace vam::planner;
using Catch::Matchers::Contains;
namespace ob = ompl::base;

namespace {

using vam::test::committed_scene;

PlanRequest scene_request(const std::string& scene, const std::string& planner) {
    vam::planner::set_log_level(vam::planner::LogLevel::Error);
    PlanRequest r = demonstration_request();
    r.planner = parse_planner(planner);
    // A work budget for every planner (roadmap samples for vamrm, iterations for OMPL's,
    // expansions for the lattice), no clock: whether a query is solved does not depend
    // on the machine, and the tests below may require it.
    r.iterations = planner == "vamrm" ? 3000 : planner == "lattice" ? 1'000'000 : 20000;
    r.settings.scene = committed_scene(scene);
    return r;
}

// The test's own re-check of a returned path: the re-check of docs/conventions.md
// section 5 with the scene, plus every motion certified and every sample feasible by
// the scene's own model.
void require_feasible(const PlanRequest& r, const PlanResult& result) {
    REQUIRE(result.status == PlanStatus::Solved);
    const PathCheck check = verify_path(r.settings.exact_evaluator(), result.path, 0.0, r.start, r.goal);
    INFO(to_string(r.planner) << ": " << check.reason);
    REQUIRE(check.ok);
    const Feasibility f(r.settings.mechanism, r.settings.scene);
    const auto& w = result.path.waypoints;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        CHECK(f.check(w[i].pose).feasible());
        if (w[i].mode == w[i + 1].mode) CHECK(f.check_motion(w[i].pose, w[i + 1].pose).feasible);
    }
}

std::string error_message(const PlanRequest& r) {
    return vam::test::invalid_input([&] { plan(r); }, false);
}

// wall_gap.json's wall: the line x = 4.7, blocked below y = -1.2 and over [5.2, 5.75].
constexpr double kWallX = 4.7, kGapLow = -1.2, kGapHigh = 5.2;

// The heights at which P crosses the wall's line along the path (every motion sampled
// 200 times; a switch does not move P).
std::vector<double> wall_crossings(const ModePath& path) {
    std::vector<double> ys;
    const auto& w = path.waypoints;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        Pose a = w[i].pose;
        for (int k = 1; k <= 200; ++k) {
            const Pose b = interpolate(w[i].pose, w[i + 1].pose, k / 200.0);
            if ((a.x - kWallX) * (b.x - kWallX) < 0.0) ys.push_back(a.y + (b.y - a.y) * (kWallX - a.x) / (b.x - a.x));
            a = b;
        }
    }
    return ys;
}

void require_through_the_gap(const ModePath& path) {
    const std::vector<double> ys = wall_crossings(path);
    CHECK(ys.size() % 2 == 1);  // the start is left of the wall, the goal right of it
    for (const double y : ys) {
        INFO("P crosses the wall's line at y = " << y);
        CHECK(y > kGapLow);
        CHECK(y < kGapHigh);
    }
}

}  // namespace

TEST_CASE("pegs.json blocks the demonstration's straight motion, not its ends", "[plan][scene]") {
    const PlanRequest r = scene_request("pegs.json", "vamrm");
    const Feasibility f(r.settings.mechanism, r.settings.scene);
    CHECK(f.check(r.start).feasible());
    CHECK(f.check(r.goal).feasible());
    CHECK_FALSE(f.check_motion(r.start, r.goal).feasible);
    // Without the scene the path found crosses an obstacle.
    PlanRequest free = r;
    free.settings.scene = nullptr;
    const PlanResult fr = plan(free);
    REQUIRE(fr.status == PlanStatus::Solved);
    CHECK_FALSE(verify_path(r.settings.exact_evaluator(), fr.path, 0.0, r.start, r.goal).ok);
}

TEST_CASE("wall_gap.json's wall blocks the platform as well as the links", "[plan][scene]") {
    const PlanRequest r = scene_request("wall_gap.json", "vamrm");
    const Feasibility f(r.settings.mechanism, r.settings.scene);
    CHECK(f.check(r.start).feasible());
    CHECK(f.check(r.goal).feasible());
    // P on the wall's line just above the lower part: the platform's lower edge, not a
    // link, meets obstacle 1 (on the link layers only, the pose would be feasible).
    const FeasibilityReport low = f.check(Pose{kWallX, 0.0, 0.0});
    CHECK_FALSE(low.collision_free);
    CHECK_THAT(low.cause, Contains("platform and obstacle 1"));
    // P on the wall itself is never feasible: P lies inside the platform.
    for (const double y : {-1.5, 5.5}) CHECK_FALSE(f.check(Pose{kWallX, y, deg_to_rad(10.0)}).collision_free);
}

TEST_CASE("every planner solves the scene queries with feasible paths", "[plan][scene]") {
    for (const char* name : {"pegs.json", "wall_gap.json"}) {
        // The lattice planner has its own, coarser test below (its default resolution
        // takes tens of seconds here).
        for (const char* planner : {"vamrm", "RRTConnect"}) {
            INFO(name << " " << planner);
            const PlanRequest r = scene_request(name, planner);
            const PlanResult result = plan(r);
            require_feasible(r, result);
            if (std::string(name) == "wall_gap.json") require_through_the_gap(result.path);
        }
    }
}

TEST_CASE("the lattice planner applies the scene", "[lattice][scene]") {
    const PlanRequest r = scene_request("wall_gap.json", "lattice");
    LatticeOptions o;
    o.xy_resolution = 0.15;
    o.phi_resolution_deg = 3.0;
    const LatticeResult lr = plan_lattice(r.settings, r.start, r.goal, o);
    REQUIRE(lr.solved);
    const PathCheck check = verify_path(r.settings.exact_evaluator(), lr.path, 0.0, r.start, r.goal);
    INFO(check.reason);
    CHECK(check.ok);
    require_through_the_gap(lr.path);
}

TEST_CASE("infeasible start and goal poses are invalid input naming the cause", "[plan][scene]") {
    PlanRequest r = scene_request("pegs.json", "vamrm");
    // A disc on distal link 2 of the start posture, 0.04 from its capsule, clearance 0.05.
    Posture q;
    REQUIRE(inverse_kinematics(r.settings.mechanism, r.start, q));
    const Vec2 d = (q.c[1] - q.b[1]).normalized();
    Obstacle disc;
    disc.shape = Obstacle::Shape::Circle;
    disc.radius = 0.1;
    disc.center = 0.5 * (q.b[1] + q.c[1]) + Vec2(-d.y(), d.x()) * (0.1 + 0.04 + 0.1);
    auto s = std::make_shared<Scene>(*r.settings.scene);
    s->obstacles.push_back(disc);
    s->clearance = 0.05;
    r.settings.scene = s;
    CHECK_THAT(error_message(r), Contains("start: distal link 2 and obstacle 4 are 0.04 apart (clearance 0.05)"));

    // The goal's elbow 1 outside a limit that admits the start's.
    PlanRequest g = demonstration_request();
    Posture qg;
    REQUIRE(inverse_kinematics(g.settings.mechanism, g.goal, qg));
    const double e = rad_to_deg(joint_angles(g.settings.mechanism, qg).elbow[0]);
    Geometry geo;
    geo.joint_limits.elbow[0] = AngleInterval{e + 0.5, e + 359.0};
    g.settings.mechanism = Mechanism(geo);
    const std::string msg = error_message(g);
    CHECK_THAT(msg, Contains("goal: elbow of leg 1 at "));
    CHECK_THAT(msg, Contains("is outside ["));
}

TEST_CASE("the OMPL motion validator rejects a motion across a wall 0.01 wide", "[validity][scene]") {
    PlanningSettings settings;
    const Pose a{4.8, 2.8867513459481287, 0.0}, b{5.2, 2.8867513459481287, 0.0};
    Posture q;
    REQUIRE(inverse_kinematics(settings.mechanism, interpolate(a, b, 0.5), q));
    // A wall through B_1's position halfway, across its path, touching only proximal links.
    Obstacle wall;
    const Vec2 c = q.b[0];
    wall.polygon = {c + Vec2(-0.005, -0.03), c + Vec2(0.005, -0.03), c + Vec2(0.005, 0.03), c + Vec2(-0.005, 0.03)};
    Posture qa;
    REQUIRE(inverse_kinematics(settings.mechanism, a, qa));
    const Vec2 path = q.b[0] - qa.b[0];
    const Vec2 n = Vec2(-path.y(), path.x()).normalized();  // the wall stands across the path
    for (Vec2& v : wall.polygon) {
        const Vec2 r = v - c;
        v = c + r.x() * path.normalized() * 1.0 + r.y() * n;
    }
    wall.layers = std::vector<int>{0};
    auto scene = std::make_shared<Scene>();
    scene->obstacles = {wall};
    scene->link_radius = 0.0;
    settings.scene = scene;
    const auto si = make_space_information(settings);
    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    const ModeEvaluator ev = settings.planning_evaluator();
    const ModeSet both = ev.valid_modes(a) & ev.valid_modes(b);
    REQUIRE_FALSE(both.empty());
    ActuatingMode m;
    for (ActuatingMode k : all_actuating_modes())
        if (both.contains(k)) m = k;
    ModeStateSpace::set(s1, a, m);
    ModeStateSpace::set(s2, b, m);
    CHECK(si->isValid(s1));
    CHECK(si->isValid(s2));
    CHECK_FALSE(si->checkMotion(s1, s2));
    std::pair<ob::State*, double> last{nullptr, 0.0};
    CHECK_FALSE(si->getMotionValidator()->checkMotion(s1, s2, last));
    CHECK(last.second < 0.5);
    // Without the wall the motion is fine.
    PlanningSettings open = settings;
    open.scene = std::make_shared<Scene>();
    const auto si_open = make_space_information(open);
    CHECK(si_open->checkMotion(s1, s2));
    si->freeState(s1);
    si->freeState(s2);
}

TEST_CASE("mode scheduling along a path applies the scene", "[schedule][scene]") {
    PlanningSettings settings;
    settings.scene = committed_scene("pegs.json");
    const PlanRequest demo = demonstration_request();
    // The straight line in three pieces: every given pose feasible, a piece blocked.
    std::vector<Pose> poses{demo.start, interpolate(demo.start, demo.goal, 1.0 / 3), interpolate(demo.start, demo.goal, 2.0 / 3),
                            demo.goal};
    const ScheduleResult r = schedule_modes(settings, poses);
    CHECK_FALSE(r.ok);
    INFO(r.failure.reason);
    CHECK((r.failure.segment >= 0 || r.failure.pose_index >= 0));
    settings.scene = nullptr;
    CHECK(schedule_modes(settings, poses).ok);
}

TEST_CASE("the clearance of a state counts the distance to obstacles", "[validity][scene]") {
    PlanningSettings settings;
    settings.scene = committed_scene("pegs.json");
    const auto si = make_space_information(settings);
    PlanningSettings free_settings;
    const auto si_free = make_space_information(free_settings);
    const Feasibility f(settings.mechanism, settings.scene);
    const double rho = settings.mechanism.characteristic_length();
    ob::State* s = si->allocState();
    const PlanRequest demo = demonstration_request();
    int bounded = 0;
    for (int k = 0; k <= 20; ++k) {
        const Pose p = interpolate(demo.start, demo.goal, k / 20.0);
        ModeStateSpace::set(s, p, ActuatingMode::from_number(4));
        const double c = si->getStateValidityChecker()->clearance(s);
        const double c_free = si_free->getStateValidityChecker()->clearance(s);
        const double obstacle = (f.check(p).distance - settings.scene->clearance) / rho;
        CHECK(c == Approx(std::min(c_free, obstacle)));
        bounded += obstacle < c_free;
    }
    CHECK(bounded > 0);
    si->freeState(s);
}

}  // namespace test_scene_planning
