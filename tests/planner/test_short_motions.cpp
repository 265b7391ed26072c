// No needless micro-motions: the simplifier folds motions shorter than
// SimplifyOptions::min_motion_length into their neighbours, in constructed paths and in
// every plan of the committed query set, and never at the price of validity or cost.

#include <catch2/catch.hpp>

#include "committed_queries.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/simplify.hpp"
#include "vam/path/verify.hpp"

namespace test_short_motions {

using namespace vam;
using namespace vam::planner;

namespace {

/// The shortest motion of a path with more than one motion (infinity otherwise).
double shortest_motion(const ModePath& path, double rho, int& motions) {
    double shortest = std::numeric_limits<double>::infinity();
    motions = 0;
    for (std::size_t i = 0; i + 1 < path.waypoints.size(); ++i) {
        if (path.waypoints[i].mode != path.waypoints[i + 1].mode) continue;
        ++motions;
        shortest = std::min(shortest, pose_distance(path.waypoints[i].pose, path.waypoints[i + 1].pose, rho));
    }
    return motions > 1 ? shortest : std::numeric_limits<double>::infinity();
}

}  // namespace

TEST_CASE("a micro-motion beside a switch or inside a run is folded away") {
    const PlanningSettings settings;
    const double rho = settings.mechanism.characteristic_length();
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    // The demonstration query switches from {4, 7} to {3, 6}; plan it, then plant
    // micro-motions of 5e-4 and 5e-7 next to its first switch and inside a motion.
    PlanRequest request = demonstration_request();
    request.iterations = 2000;
    const PlanResult planned = plan(request);
    REQUIRE(planned.status == PlanStatus::Solved);
    std::vector<Waypoint> w = planned.path.waypoints;
    std::size_t s = 0;
    while (s + 1 < w.size() && w[s].mode == w[s + 1].mode) ++s;
    REQUIRE(s + 1 < w.size());  // w[s] -> w[s + 1] is the switch
    REQUIRE(s >= 1);
    for (double tiny : {5e-4, 5e-7}) {
        std::vector<Waypoint> planted = w;
        // Before the switch: the run in w[s]'s mode ends with a tiny motion.
        const double f = 1.0 - tiny / pose_distance(w[s - 1].pose, w[s].pose, rho);
        planted.insert(planted.begin() + static_cast<long>(s), Waypoint{interpolate(w[s - 1].pose, w[s].pose, f), w[s].mode});
        const ModePath with{planted};
        int motions = 0;
        REQUIRE(shortest_motion(with, rho, motions) < 1e-3);
        const ModePath out = simplify_path(settings, with);
        INFO("planted " << tiny);
        CHECK(shortest_motion(out, rho, motions) >= 1e-3);
        CHECK(out.cost(rho, settings.switch_cost) <= with.cost(rho, settings.switch_cost) + 1e-12);
        const PathCheck check = verify_path(exact, out, 0.0, request.start, request.goal);
        INFO(check.reason);
        CHECK(check.ok);
    }
    // With folding off, the planted motion stays (so the check above can fail).
    std::vector<Waypoint> planted = w;
    planted.insert(planted.begin() + static_cast<long>(s),
                   Waypoint{interpolate(w[s - 1].pose, w[s].pose, 1.0 - 5e-7 / pose_distance(w[s - 1].pose, w[s].pose, rho)),
                            w[s].mode});
    SimplifyOptions keep;
    keep.min_motion_length = 0.0;
    keep.rounds = 0;
    int motions = 0;
    CHECK(shortest_motion(simplify_path(settings, ModePath{planted}, keep), rho, motions) < 1e-3);
}

TEST_CASE("a single short motion is the whole path and stays") {
    const PlanningSettings settings;
    const Pose a{5.0, 2.5, deg_to_rad(17.5)};
    const Pose b{5.0 + 4e-4, 2.5, deg_to_rad(17.5)};
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    const ModeSet modes = planning.valid_modes(a);
    REQUIRE(!modes.empty());
    ActuatingMode m;
    for (const ActuatingMode& c : all_actuating_modes()) {
        if (modes.contains(c)) m = c;
    }
    const ModePath out = simplify_path(settings, ModePath{{Waypoint{a, m}, Waypoint{b, m}}});
    REQUIRE(out.waypoints.size() == 2);
}

TEST_CASE("no plan of the committed query set has a motion shorter than 1e-3") {
    const PlanningSettings settings;
    const double rho = settings.mechanism.characteristic_length();
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    int solved = 0;
    for (const auto& q : test::committed_queries()) {
        PlanRequest request;
        request.start = q.start;
        request.goal = q.goal;
        request.iterations = 1500;
        const PlanResult r = plan(request);
        if (r.status != PlanStatus::Solved) continue;
        ++solved;
        int motions = 0;
        INFO(q.id);
        CHECK(shortest_motion(r.path, rho, motions) >= 1e-3);
        const PathCheck check = verify_path(exact, r.path, 0.0, q.start, q.goal);
        INFO(check.reason);
        CHECK(check.ok);
    }
    CHECK(solved >= 28);
}

}  // namespace test_short_motions
