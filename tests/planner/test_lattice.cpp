// The lattice planner: finds a path needing a switch where no mode serves both ends,
// the path verifies, and fixed modes are honoured.

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <tuple>

#include "switch_query.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/verify.hpp"

namespace test_lattice {

using namespace vam;
using namespace vam::planner;

namespace {

LatticeOptions coarse() {
    LatticeOptions o;
    o.xy_resolution = 0.1;
    o.phi_resolution_deg = 2.0;
    return o;
}

}  // namespace

TEST_CASE("the lattice planner solves queries that need a switch, and its paths verify") {
    const PlanningSettings settings;
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    const double rho = settings.mechanism.characteristic_length();
    // A work budget, no clock: the search is deterministic, so each query is solved or
    // not whatever the machine. These three take between a few hundred and ten thousand
    // expansions at the coarse spacing; the budget leaves a wide margin.
    LatticeOptions o = coarse();
    o.max_expansions = 200'000;
    o.time_limit_s = 0.0;
    int solved = 0;
    for (unsigned seed : {1u, 2u, 3u}) {
        const auto [start, goal] = test::find_switch_query(settings, seed, 0.4);
        REQUIRE((planning.valid_modes(start) & planning.valid_modes(goal)).empty());
        const LatticeResult r = plan_lattice(settings, start, goal, o);
        INFO("seed " << seed << ": " << r.reason << ", expanded " << r.expanded);
        REQUIRE(r.solved);
        CHECK(r.reason.empty());
        CHECK(r.expanded <= o.max_expansions);
        ++solved;
        REQUIRE(r.path.switches() >= 1);
        REQUIRE(r.cost == Approx(r.path.cost(rho, settings.switch_cost)));
        REQUIRE(r.cost >= pose_distance(start, goal, rho) + settings.switch_cost - 1e-9);
        const PathCheck check = verify_path(exact, r.path, 0.0, start, goal);
        INFO(check.reason);
        REQUIRE(check.ok);
        REQUIRE(r.path.waypoints.front().pose.x == start.x);
        REQUIRE(r.path.waypoints.back().pose.phi == goal.phi);
        for (std::size_t i = 1; i < r.path.waypoints.size(); ++i)
            if (r.path.waypoints[i].mode != r.path.waypoints[i - 1].mode)
                REQUIRE(std::memcmp(&r.path.waypoints[i].pose, &r.path.waypoints[i - 1].pose, sizeof(Pose)) == 0);
    }
    CHECK(solved == 3);
}

TEST_CASE("the lattice planner honours fixed start and goal modes") {
    const PlanningSettings settings;
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    const auto [start, goal] = test::find_switch_query(settings, 4, 0.3);
    LatticeOptions o = coarse();
    for (ActuatingMode m : all_actuating_modes())
        if (!planning.is_valid(start, m)) {
            o.start_mode = m;
            const LatticeResult r = plan_lattice(settings, start, goal, o);
            REQUIRE_FALSE(r.solved);
            REQUIRE(r.reason.find("start") != std::string::npos);
            break;
        }
    o.start_mode.reset();
    for (ActuatingMode m : all_actuating_modes())
        if (planning.is_valid(goal, m)) o.goal_mode = m;
    const LatticeResult r = plan_lattice(settings, start, goal, o);
    if (r.solved) REQUIRE(r.path.waypoints.back().mode == *o.goal_mode);
}

TEST_CASE("the lattice planner validates its options") {
    const PlanningSettings settings;
    LatticeOptions o;
    o.phi_resolution_deg = 7.0;  // 360 / 7 is not an integer
    REQUIRE_THROWS_AS(plan_lattice(settings, Pose{5, 3, 0}, Pose{5, 3, 0}, o), vam::Error);
    o = LatticeOptions{};
    o.xy_resolution = 0.0;
    REQUIRE_THROWS_AS(plan_lattice(settings, Pose{5, 3, 0}, Pose{5, 3, 0}, o), vam::Error);
    REQUIRE_THROWS_AS(plan_lattice(settings, Pose{NAN, 3, 0}, Pose{5, 3, 0}), vam::Error);
}

TEST_CASE("the lattice stops at its memory budget and says so", "[sweep]") {
    const PlanningSettings settings;
    // The demonstration query at a fine lattice: its search holds far more than 16 MB.
    const Pose start{4.2, 0.25, deg_to_rad(10.0)}, goal{7.65, 3.6, deg_to_rad(10.0)};
    LatticeOptions o;
    o.xy_resolution = 0.02;
    o.phi_resolution_deg = 0.5;
    o.max_memory_mb = 16.0;
    const LatticeResult r = plan_lattice(settings, start, goal, o);
    REQUIRE_FALSE(r.solved);
    CHECK_THAT(r.reason, Catch::Contains("memory budget of 16 MB"));
    CHECK(static_cast<double>(r.memory_bytes) <= 16e6 + 4096);
    CHECK(r.memory_bytes > 15e6);
    // The same search with room to spare solves it (so the stop above is the budget's).
    LatticeOptions roomy = coarse();
    roomy.max_memory_mb = 160.0;
    const LatticeResult ok = plan_lattice(settings, start, goal, roomy);
    INFO(ok.reason);
    CHECK(ok.solved);
    CHECK(ok.memory_bytes > 16e6);
    CHECK(static_cast<double>(ok.memory_bytes) <= 160e6);
    o.max_memory_mb = 4.0;
    CHECK_THROWS_AS(plan_lattice(settings, start, goal, o), vam::Error);
}

TEST_CASE("the lattice stops at its time limit and says so", "[lattice][time]") {
    const PlanningSettings settings;
    // The demonstration query on the default (finest) lattice takes far longer than this.
    const Pose start{4.2, 0.25, deg_to_rad(10.0)}, goal{7.65, 3.6, deg_to_rad(10.0)};
    LatticeOptions o;
    o.time_limit_s = 0.3;
    const auto t0 = std::chrono::steady_clock::now();
    const LatticeResult r = plan_lattice(settings, start, goal, o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(r.reason << " after " << secs << " s");
    REQUIRE_FALSE(r.solved);
    CHECK(r.reason.find("time limit of 0.3 s reached") != std::string::npos);
    CHECK(r.reason.find("xy_resolution") != std::string::npos);  // names the option that coarsens it
    // How soon after the limit it stops is a figure for a benchmark, not a check here:
    // the reason above shows that the limit, and nothing else, ended the search.
    CHECK(r.xy_resolution == o.xy_resolution);
    o.time_limit_s = -1.0;
    CHECK_THROWS_AS(plan_lattice(settings, start, goal, o), Error);
}

TEST_CASE("coarse to fine returns the cheapest stage's path within the time", "[lattice][time]") {
    const PlanningSettings settings;
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    const auto [start, goal] = test::find_switch_query(settings, 1u, 0.4);
    LatticeOptions o = coarse();  // stages at 0.4 / 8 deg, 0.2 / 4 deg, 0.1 / 2 deg
    const LatticeResult all = plan_lattice_coarse_to_fine(settings, start, goal, o);
    INFO(all.stages);
    REQUIRE(all.solved);
    const PathCheck check = verify_path(exact, all.path, 0.0, start, goal);
    INFO(check.reason);
    CHECK(check.ok);
    // Its cost is the lowest of the stages, each computed on its own here.
    double lowest = 1e300;
    for (double factor : {4.0, 2.0, 1.0}) {
        LatticeOptions stage = o;
        stage.xy_resolution *= factor;
        stage.phi_resolution_deg *= factor;
        const LatticeResult r = plan_lattice(settings, start, goal, stage);
        if (r.solved) lowest = std::min(lowest, r.cost);
    }
    CHECK(all.cost == Approx(lowest).epsilon(1e-12));
    CHECK(all.time_to_first_s >= 0.0);
    CHECK(std::count(all.stages.begin(), all.stages.end(), '\n') == 3);
    // With almost no time, the coarsest stage answers (or the schedule says why not).
    o.time_limit_s = 0.05;
    const LatticeResult quick = plan_lattice_coarse_to_fine(settings, start, goal, o);
    INFO(quick.stages);
    // The stages it completed are a prefix of all of them: never cheaper than all three.
    if (quick.solved) CHECK(quick.cost >= all.cost - 1e-9);
    else CHECK_FALSE(quick.reason.empty());
}

namespace {

/// Whether `p` is a node of the lattice of spacing (h, h_phi_deg) over `box`.
bool on_lattice(const Pose& p, const Box2& box, double h, double h_phi_deg) {
    const auto whole = [](double v) { return std::abs(v - std::round(v)) < 1e-6; };
    return whole((p.x - box.lo.x()) / h) && whole((p.y - box.lo.y()) / h) && whole(rad_to_deg(p.phi) / h_phi_deg);
}

bool same(const Pose& a, const Pose& b) { return a.x == b.x && a.y == b.y && a.phi == b.phi; }

}  // namespace

TEST_CASE("plan() records the lattice's spacing, and the path's nodes lie on it", "[lattice]") {
    PlanRequest r;
    std::tie(r.start, r.goal) = test::find_switch_query(r.settings, 1u, 0.4);
    r.planner = PlannerKind::Lattice;
    r.simplify = false;  // the lattice's own path: its nodes, not shortcuts between them
    r.iterations = 1'000'000;  // expansions of each level: a work budget, no clock
    const Box2 box = r.settings.mechanism.reachable_box();
    const auto nodes_on = [&](const PlanResult& result, double h, double h_phi) {
        int nodes = 0;
        for (const Waypoint& w : result.path.waypoints) {
            if (same(w.pose, r.start) || same(w.pose, r.goal)) continue;
            CHECK(on_lattice(w.pose, box, h, h_phi));
            ++nodes;
        }
        return nodes;
    };
    SECTION("a spacing given is the one searched") {
        r.planner_params = {{"xy_resolution", "0.1"}, {"phi_resolution_deg", "2"}};
        const PlanResult result = plan(r);
        REQUIRE(result.status == PlanStatus::Solved);
        REQUIRE(lattice_spacing(result));
        CHECK(lattice_spacing(result)->xy_resolution == 0.1);
        CHECK(lattice_spacing(result)->phi_resolution_deg == 2.0);
        // No mode serves both ends, so the path switches at a node of the lattice.
        CHECK(nodes_on(result, 0.1, 2.0) >= 1);
        // The 0.4 / 8 deg lattice holds few of its nodes: the check can fail.
        bool all_coarse = true;
        for (const Waypoint& w : result.path.waypoints)
            if (!(same(w.pose, r.start) || same(w.pose, r.goal))) all_coarse = all_coarse && on_lattice(w.pose, box, 0.4, 8.0);
        CHECK_FALSE(all_coarse);
    }
    SECTION("coarse to fine records the level that produced the path") {
        const PlanResult result = plan(r);
        REQUIRE(result.status == PlanStatus::Solved);
        REQUIRE(lattice_spacing(result));
        const LatticeOptions d;
        const double factor = lattice_spacing(result)->xy_resolution / d.xy_resolution;
        INFO("spacing " << lattice_spacing(result)->xy_resolution << ", " << lattice_spacing(result)->phi_resolution_deg << " deg");
        CHECK((factor == Approx(1.0) || factor == Approx(2.0) || factor == Approx(4.0)));
        CHECK(lattice_spacing(result)->phi_resolution_deg == Approx(d.phi_resolution_deg * factor));
        CHECK(nodes_on(result, lattice_spacing(result)->xy_resolution, lattice_spacing(result)->phi_resolution_deg) >= 1);
    }
    SECTION("no_path still says which lattice was searched") {
        r.planner_params = {{"xy_resolution", "0.1"}, {"phi_resolution_deg", "2"}, {"max_expansions", "1"}};
        const PlanResult result = plan(r);
        REQUIRE(result.status == PlanStatus::NoPath);
        REQUIRE(lattice_spacing(result));
        CHECK(lattice_spacing(result)->xy_resolution == 0.1);
    }
    SECTION("other planners record none") {
        r.planner = PlannerKind::Vamrm;
        r.iterations = 500;
        CHECK_FALSE(lattice_spacing(plan(r)));
    }
}

}  // namespace test_lattice
