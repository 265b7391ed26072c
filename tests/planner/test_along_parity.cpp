// plan() along a given pose path and the planner-free plan_along (vam/path/along.hpp)
// give the same plan: `vam plan --along` writes the same document with and without the
// planner. The planner adds only the request's memory budget to the report.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "path_compare.hpp"
#include "vam/base/error.hpp"
#include "vam/path/along.hpp"
#include "vam/planner/planner.hpp"

namespace test_along_parity {

using namespace vam;

namespace {

Pose deg_pose(double x, double y, double phi_deg) { return Pose{x, y, deg_to_rad(phi_deg)}; }

using test::same_path;

}  // namespace

TEST_CASE("plan along a pose path is the plan_along path with the memory budget of the request", "[planner]") {
    planner::PlanRequest r;
    r.set_along({deg_pose(4.2, 0.25, 10.0), deg_pose(5.925, 1.925, 10.0), deg_pose(6.8, 2.9, 0.0),
                 deg_pose(7.65, 3.6, 10.0)});
    r.settings.switch_cost = 2.5;
    r.seed = 9;
    r.max_memory_mb = 50.0;
    const PlanResult by_planner = planner::plan(r);
    const PlanResult alone = plan_along(r, r.settings);
    REQUIRE(by_planner.status == PlanStatus::Solved);
    REQUIRE(alone.status == PlanStatus::Solved);
    CHECK(same_path(by_planner.path, alone.path));
    CHECK(by_planner.planner == alone.planner);
    CHECK(by_planner.cost == alone.cost);
    CHECK(by_planner.length == alone.length);
    CHECK(by_planner.switches == alone.switches);
    CHECK(by_planner.clutch_changes == alone.clutch_changes);
    CHECK(by_planner.min_inv_kappa == alone.min_inv_kappa);
    CHECK(by_planner.max_psi_deg == alone.max_psi_deg);
    CHECK(by_planner.seed == 9);
    CHECK(alone.seed == 9);
    CHECK(by_planner.switch_cost == 2.5);
    CHECK(by_planner.max_memory_mb == 50.0);
    CHECK(planner::planner_memory_mb(by_planner) == 0.0);
}

TEST_CASE("plan and plan_along name the same pose of a path that cannot be carried", "[planner]") {
    planner::PlanRequest r;
    r.set_along({deg_pose(4.2, 0.25, 10.0), deg_pose(100.0, 100.0, 0.0), deg_pose(7.65, 3.6, 10.0)});
    std::string by_planner, alone;
    try {
        planner::plan(r);
    } catch (const Error& e) {
        by_planner = std::string(e.what());
    }
    try {
        plan_along(r, r.settings);
    } catch (const Error& e) {
        alone = std::string(e.what());
    }
    CHECK(by_planner.find("pose 2") != std::string::npos);
    CHECK(by_planner == alone);
}

}  // namespace test_along_parity
