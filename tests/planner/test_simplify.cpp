// simplify_path never increases the cost, keeps start and goal, and its output verifies.

#include <catch2/catch.hpp>

#include "switch_query.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/path/simplify.hpp"
#include "vam/path/verify.hpp"

namespace test_simplify {

using namespace vam;
using namespace vam::planner;

TEST_CASE("simplify lowers the cost of lattice paths and its output verifies") {
    const PlanningSettings settings;
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    const double rho = settings.mechanism.characteristic_length();
    LatticeOptions o;
    o.xy_resolution = 0.1;
    o.phi_resolution_deg = 2.0;
    int simplified = 0;
    for (unsigned seed : {1u, 2u, 3u, 5u}) {
        const auto [start, goal] = test::find_switch_query(settings, seed, 0.5);
        const LatticeResult r = plan_lattice(settings, start, goal, o);
        if (!r.solved) continue;
        const ModePath out = simplify_path(settings, r.path);
        REQUIRE(out.cost(rho, settings.switch_cost) <= r.cost + 1e-12);
        simplified += out.cost(rho, settings.switch_cost) < r.cost - 1e-9;
        const PathCheck check = verify_path(exact, out, 0.0, start, goal);
        INFO(check.reason);
        REQUIRE(check.ok);
        REQUIRE(out.waypoints.front().mode == r.path.waypoints.front().mode);
        REQUIRE(out.waypoints.back().mode == r.path.waypoints.back().mode);
    }
    REQUIRE(simplified >= 1);
}

TEST_CASE("simplify straightens a zigzag in one mode and leaves an optimal path alone") {
    const PlanningSettings settings;
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    const double rho = settings.mechanism.characteristic_length();
    // Mode 1 is valid around the workspace centre at phi = 0.2 (paper Fig. 3).
    const Pose a{4.6, 2.6, 0.2}, b{5.4, 2.6, 0.2}, c{4.9, 2.9, 0.2};
    const ActuatingMode m = ActuatingMode::from_number(1);
    REQUIRE(planning.is_valid(a, m));
    REQUIRE(planning.is_valid(b, m));
    const ModePath zigzag{{{a, m}, {c, m}, {b, m}}};
    const ModePath out = simplify_path(settings, zigzag);
    REQUIRE(out.waypoints.size() == 2);
    REQUIRE(out.length(rho) == Approx(pose_distance(a, b, rho)));
    const ModePath again = simplify_path(settings, out);
    REQUIRE(again.cost(rho, 1.0) == out.cost(rho, 1.0));
    REQUIRE_THROWS(simplify_path(settings, ModePath{}));
}

}  // namespace test_simplify
