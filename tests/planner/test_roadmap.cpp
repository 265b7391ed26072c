// ModeSwitchingRoadmap as an OMPL planner: solves a query that needs a switch with a
// path the independent re-check accepts, is a function of the seed under a work bound,
// honours fixed modes, exposes its parameters, and reuses its roadmap across queries.

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "vam/base/error.hpp"
#include "vam/planner/objective.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/roadmap.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"
#include "vam/path/verify.hpp"

namespace test_roadmap {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace vam;
using namespace vam::planner;

namespace {

struct Query {
    ob::SpaceInformationPtr si;
    ob::ProblemDefinitionPtr pdef;
    std::shared_ptr<ModeSwitchingRoadmap> planner;
};

// A query with the given start / goal modes (every planning-valid mode when empty).
Query make_query(const Pose& start, const Pose& goal, ModeSet start_modes = {}, ModeSet goal_modes = {},
                 std::uint32_t seed = 1) {
    // Re-seeding before each query is intended; OMPL's complaint about it is not.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const PlanningSettings settings;
    Query q;
    q.si = make_space_information(settings);
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    if (start_modes.empty()) start_modes = planning.valid_modes(start);
    if (goal_modes.empty()) goal_modes = planning.valid_modes(goal);
    q.pdef = std::make_shared<ob::ProblemDefinition>(q.si);
    auto goals = std::make_shared<ob::GoalStates>(q.si);
    ob::State* s = q.si->allocState();
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (start_modes.contains(m)) {
            ModeStateSpace::set(s, start, m);
            q.pdef->addStartState(s);
        }
        if (goal_modes.contains(m)) {
            ModeStateSpace::set(s, goal, m);
            goals->addState(s);
        }
    }
    q.si->freeState(s);
    q.pdef->setGoal(goals);
    q.pdef->setOptimizationObjective(make_objective(Objective::Length, q.si, settings.switch_cost));
    q.planner = std::make_shared<ModeSwitchingRoadmap>(q.si);
    q.planner->setProblemDefinition(q.pdef);
    q.planner->setup();
    return q;
}

ob::PlannerTerminationCondition samples(unsigned n) {
    auto count = std::make_shared<unsigned>(0);
    return ob::PlannerTerminationCondition([count, n] { return ++*count > n; });
}

ModePath solution(const Query& q) {
    ModePath path;
    const auto& states = q.pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    for (const ob::State* s : states) path.waypoints.push_back({ModeStateSpace::pose(s), ModeStateSpace::mode(s)});
    return path;
}

PathCheck recheck(const ModePath& path, const Pose& start, const Pose& goal) {
    const PlanningSettings settings;
    const ModeEvaluator exact(settings.mechanism, settings.index, settings.thresholds);
    return verify_path(exact, path, 0.0, start, goal);
}

ModeSet only(int mode) { return ModeSet(static_cast<std::uint8_t>(1u << (mode - 1))); }

}  // namespace

TEST_CASE("vamrm solves the demonstration query with a switch and a path that re-checks", "[roadmap]") {
    const PlanRequest demo = demonstration_request();
    Query q = make_query(demo.start, demo.goal);
    REQUIRE(q.planner->solve(samples(2000)) == ob::PlannerStatus::EXACT_SOLUTION);
    const ModePath path = solution(q);
    const PathCheck check = recheck(path, demo.start, demo.goal);
    INFO(check.reason);
    REQUIRE(check.ok);
    CHECK(path.switches() >= 1);
    CHECK(q.planner->sampleCount() == 2000);
    CHECK(q.planner->timeToFirstSolution() >= 0.0);
    // Lazy: far fewer motion checks than edges.
    CHECK(q.planner->checkedEdgeCount() < q.planner->edgeCount() / 10);
}

TEST_CASE("vamrm with a sample budget depends on the seed alone", "[roadmap][determinism]") {
    const PlanRequest demo = demonstration_request();
    auto run = [&](std::uint32_t seed) {
        Query q = make_query(demo.start, demo.goal, {}, {}, seed);
        REQUIRE(q.planner->solve(samples(1500)) == ob::PlannerStatus::EXACT_SOLUTION);
        return solution(q);
    };
    const ModePath a = run(3), b = run(3), c = run(4);
    REQUIRE(a.waypoints.size() == b.waypoints.size());
    for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
        CHECK(a.waypoints[i].pose.x == b.waypoints[i].pose.x);
        CHECK(a.waypoints[i].pose.y == b.waypoints[i].pose.y);
        CHECK(a.waypoints[i].pose.phi == b.waypoints[i].pose.phi);
        CHECK(a.waypoints[i].mode == b.waypoints[i].mode);
    }
    // Another seed samples another roadmap (a check that the seed is used at all).
    const bool same = a.waypoints.size() == c.waypoints.size() &&
                      a.waypoints[1].pose.x == c.waypoints[1].pose.x;
    CHECK_FALSE(same);
}

TEST_CASE("vamrm honours fixed start and goal modes", "[roadmap]") {
    // Both ends valid in several modes; fix modes that differ from the free choice.
    const Pose start{4.6, 2.6, deg_to_rad(12.0)}, goal{5.5, 2.7, deg_to_rad(22.0)};
    const PlanningSettings settings;
    const ModeEvaluator planning(settings.mechanism, settings.index, settings.planning_thresholds());
    REQUIRE(planning.valid_modes(start).contains(ActuatingMode::from_number(1)));
    REQUIRE(planning.valid_modes(goal).contains(ActuatingMode::from_number(8)));
    Query q = make_query(start, goal, only(1), only(8));
    REQUIRE(q.planner->solve(samples(1500)) == ob::PlannerStatus::EXACT_SOLUTION);
    const ModePath path = solution(q);
    REQUIRE(recheck(path, start, goal).ok);
    CHECK(path.waypoints.front().mode.number() == 1);
    CHECK(path.waypoints.back().mode.number() == 8);
    CHECK(path.switches() >= 1);
}

TEST_CASE("vamrm reports no solution when the budget is too small", "[roadmap]") {
    const PlanRequest demo = demonstration_request();
    Query q = make_query(demo.start, demo.goal);
    // Start and goal share no mode: without samples there is no path at all.
    CHECK(q.planner->solve(samples(0)) == ob::PlannerStatus::TIMEOUT);
    CHECK_FALSE(q.pdef->hasExactSolution());
}

TEST_CASE("vamrm declares its parameters and rejects bad values by name", "[roadmap]") {
    const PlanRequest demo = demonstration_request();
    Query q = make_query(demo.start, demo.goal);
    const auto& params = q.planner->params();
    for (const char* name : {"connection_factor", "focus_fraction", "focus_radius", "search_growth", "max_edge_length"}) {
        INFO(name);
        CHECK(params.hasParam(name));
    }
    REQUIRE(q.planner->params().setParam("connection_factor", "2"));
    CHECK(q.planner->getConnectionFactor() == 2.0);
    try {
        q.planner->setFocusFraction(1.5);
        FAIL("no exception");
    } catch (const Error& e) {
        CHECK(e.field() == "vamrm.focus_fraction");
    }
    CHECK_THROWS_AS(q.planner->setConnectionFactor(0.0), Error);
    CHECK_THROWS_AS(q.planner->setSearchGrowth(-1.0), Error);
}

TEST_CASE("vamrm exports its roadmap and reuses it for a second query", "[roadmap]") {
    const PlanRequest demo = demonstration_request();
    Query q = make_query(demo.start, demo.goal);
    REQUIRE(q.planner->solve(samples(1000)) == ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(q.si);
    q.planner->getPlannerData(data);
    CHECK(data.numVertices() == q.planner->vertexCount());
    CHECK(data.numStartVertices() >= 1);
    CHECK(data.numGoalVertices() >= 1);

    // Second query, reversed, on the same roadmap: no new samples needed.
    q.planner->clearQuery();
    q.pdef->clearSolutionPaths();
    q.pdef->clearStartStates();
    const ModeEvaluator planning(PlanningSettings{}.mechanism, IndexOptions{}, PlanningSettings{}.planning_thresholds());
    auto goals = std::make_shared<ob::GoalStates>(q.si);
    ob::State* s = q.si->allocState();
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (planning.valid_modes(demo.goal).contains(m)) {
            ModeStateSpace::set(s, demo.goal, m);
            q.pdef->addStartState(s);
        }
        if (planning.valid_modes(demo.start).contains(m)) {
            ModeStateSpace::set(s, demo.start, m);
            goals->addState(s);
        }
    }
    q.si->freeState(s);
    q.pdef->setGoal(goals);
    q.planner->setProblemDefinition(q.pdef);
    const std::size_t poses = q.planner->poseCount();
    REQUIRE(q.planner->solve(samples(0)) == ob::PlannerStatus::EXACT_SOLUTION);
    CHECK(q.planner->poseCount() == poses);
    REQUIRE(recheck(solution(q), demo.goal, demo.start).ok);
}

TEST_CASE("vamrm stays within its memory budget, keeps improving, and stays deterministic", "[roadmap][memory]") {
    const PlanRequest demo = demonstration_request();
    constexpr double kBudgetMb = 16.0;
    auto run = [&](unsigned n, std::uint32_t seed, double budget_mb) {
        Query q = make_query(demo.start, demo.goal, {}, {}, seed);
        q.planner->setMaxMemory(budget_mb);
        REQUIRE(q.planner->solve(samples(n)) == ob::PlannerStatus::EXACT_SOLUTION);
        return q;
    };
    const Query small = run(1500, 2, kBudgetMb);
    const Query large = run(20000, 2, kBudgetMb);
    // The budget held: pruning ran and the estimate ends within it.
    CHECK(large.planner->pruneCount() >= 1);
    CHECK(large.planner->prunedPoseCount() > 0);
    CHECK(static_cast<double>(large.planner->memoryBytes()) <= kBudgetMb * 1e6);
    // ... and so does the peak, which plan() reports as planner_memory_mb.
    CHECK(static_cast<double>(large.planner->peakMemoryBytes()) <= kBudgetMb * 1e6);
    // Without a tight budget the same run keeps far more poses.
    const Query free = run(20000, 2, 4096.0);
    CHECK(free.planner->poseCount() > large.planner->poseCount());
    CHECK(static_cast<double>(free.planner->memoryBytes()) > kBudgetMb * 1e6);
    // The first 1500 samples of both runs are the same, and pruning never drops the best
    // path, so the longer run's cost is no worse; its path still re-checks.
    const double rho = PlanningSettings{}.mechanism.characteristic_length();
    const ModePath a = solution(small), b = solution(large);
    CHECK(b.cost(rho, 1.0) <= a.cost(rho, 1.0) + 1e-9);
    const PathCheck check = recheck(b, demo.start, demo.goal);
    INFO(check.reason);
    CHECK(check.ok);
    // Pruning draws from the planner's generator: the same seed gives the same path.
    const ModePath again = solution(run(20000, 2, kBudgetMb));
    REQUIRE(again.waypoints.size() == b.waypoints.size());
    for (std::size_t i = 0; i < b.waypoints.size(); ++i) {
        CHECK(again.waypoints[i].pose.x == b.waypoints[i].pose.x);
        CHECK(again.waypoints[i].mode == b.waypoints[i].mode);
    }
}

TEST_CASE("vamrm rejects a memory budget below the minimum", "[roadmap][memory]") {
    const PlanRequest demo = demonstration_request();
    Query q = make_query(demo.start, demo.goal);
    CHECK_THROWS_AS(q.planner->setMaxMemory(1.0), vam::Error);
    CHECK_THROWS_AS(q.planner->setMaxMemory(std::nan("")), vam::Error);
    PlanRequest request = demo;
    request.max_memory_mb = 8.0;
    CHECK_THROWS_WITH(request.validate(), Catch::Contains("max_memory_mb"));
}

}  // namespace test_roadmap
