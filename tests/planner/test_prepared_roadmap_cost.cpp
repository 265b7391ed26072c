// The cost of a prepared roadmap's query: corner cutting never raises a path's cost and
// its output re-checks, and a committed hard scene query comes within 5 % of the
// lattice's optimum, a value computed by another planner (benchmarks/queries/).

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "switch_query.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/path/simplify.hpp"

namespace test_prepared_roadmap_cost {

using namespace vam;
using namespace vam::planner;

TEST_CASE("corner cutting never raises the cost of a roadmap path and its output re-checks", "[prepared][cost]") {
    const PlanningSettings settings;
    RoadmapBuildOptions o;
    o.samples = 6000;
    o.seed = 3;
    const PreparedRoadmap rm = PreparedRoadmap::build(settings, o);
    const ModeEvaluator exact = settings.exact_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    int cheaper = 0;
    for (unsigned seed = 100; seed < 106; ++seed) {
        const auto [start, goal] = test::find_switch_query(settings, seed, 2.0);
        PlanQuery q;
        q.start = start;
        q.goal = goal;
        q.simplify = false;
        const PlanResult raw = rm.plan(q);
        REQUIRE(raw.status == PlanStatus::Solved);
        SimplifyOptions plain;
        plain.random_shortcuts = 0;
        SimplifyOptions cut = plain;
        cut.corner_passes = 3;
        const ModePath a = simplify_path(settings, raw.path, plain), b = simplify_path(settings, raw.path, cut);
        INFO("query seed " << seed);
        CHECK(b.cost(rho, settings.switch_cost) <= raw.cost + 1e-12);
        cheaper += b.cost(rho, settings.switch_cost) < a.cost(rho, settings.switch_cost) - 1e-6;
        const PathCheck check = verify_path(exact, b, 0.0, start, goal);
        INFO(check.reason);
        CHECK(check.ok);
        CHECK(b.waypoints.front().mode == raw.path.waypoints.front().mode);
        CHECK(b.waypoints.back().mode == raw.path.waypoints.back().mode);
    }
    CHECK(cheaper >= 1);  // the cuts lower what shortcuts alone leave (1 of these 6)
}

TEST_CASE("a hard committed scene query comes within 5 % of the lattice optimum", "[prepared][cost][scene][sweep]") {
    // Query s05 of benchmarks/queries/scene_queries.csv (pegs); its lattice optimum after
    // simplification is 2.9538 (scene_lattice_optima.csv). Before corner cutting and the
    // wider joins the roadmap's plan cost 3.50 (1.185x).
    PlanningSettings s;
    s.scene = std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/pegs.json"));
    RoadmapBuildOptions o;
    o.samples = 20000;
    o.seed = 1;
    const PreparedRoadmap rm = PreparedRoadmap::build(s, o);
    const double deg = M_PI / 180.0;
    PlanQuery q;
    q.start = Pose{6.705, 2.673, 14.9 * deg};
    q.goal = Pose{5.128, 2.022, 25.2 * deg};
    const PlanResult r = rm.plan(q);
    REQUIRE(r.status == PlanStatus::Solved);
    CHECK(verify_path(s.exact_evaluator(), r.path, 0.0, q.start, q.goal).ok);
    CHECK(r.cost <= 1.05 * 2.9537903);
}

}  // namespace test_prepared_roadmap_cost
