// plan(): every planner's path re-checks, the demonstration needs and gets a switch,
// vamrm is close to the lattice optimum, seeds reproduce, and bad requests and bad
// start / goal poses are rejected with messages that say why.

#include <catch2/catch.hpp>

#include "input_errors.hpp"

#include <string>


#include "vam/base/error.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/verify.hpp"

namespace test_roadmap_plan {

using namespace vam;
using namespace vam::planner;
using Catch::Matchers::Contains;

namespace {

PlanRequest request(const Pose& start, const Pose& goal, const std::string& planner = "vamrm") {
    vam::planner::set_log_level(vam::planner::LogLevel::Error);
    PlanRequest r;
    r.start = start;
    r.goal = goal;
    r.planner = parse_planner(planner);
    return r;
}

Pose deg(double x, double y, double phi_deg) { return Pose{x, y, deg_to_rad(phi_deg)}; }

// The test's own re-check of what plan() returned, at the step and exact thresholds of
// docs/conventions.md section 5.
void require_valid(const PlanRequest& r, const PlanResult& result) {
    REQUIRE(result.status == PlanStatus::Solved);
    const ModeEvaluator exact(r.settings.mechanism, r.settings.index, r.settings.thresholds);
    const PathCheck check = verify_path(exact, result.path, 0.0, r.start, r.goal);
    INFO(to_string(r.planner) << ": " << check.reason);
    REQUIRE(check.ok);
    const double rho = r.settings.mechanism.characteristic_length();
    CHECK(result.cost == Approx(result.path.cost(rho, r.settings.switch_cost)));
    CHECK(result.switches == result.path.switches());
    CHECK(result.min_inv_kappa > r.settings.thresholds.min_inv_kappa);
    CHECK(result.max_psi_deg < r.settings.thresholds.max_psi_deg);
}

std::string error_message(const PlanRequest& r) {
    return test::invalid_input([&] { plan(r); }, false);
}

}  // namespace

TEST_CASE("the demonstration query needs a switch and is solved with one", "[plan][demo]") {
    PlanRequest r = demonstration_request();
    const ModeEvaluator exact(r.settings.mechanism, r.settings.index, r.settings.thresholds);
    const ModeSet at_start = exact.valid_modes(r.start), at_goal = exact.valid_modes(r.goal);
    REQUIRE_FALSE(at_start.empty());
    REQUIRE_FALSE(at_goal.empty());
    REQUIRE((at_start & at_goal).empty());  // no single mode serves both ends
    r.iterations = 3000;
    const PlanResult result = plan(r);
    require_valid(r, result);
    CHECK(result.switches >= 1);
    CHECK(result.clutch_changes >= result.switches);
}

// Short queries whose straight line is invalid in every mode: each needs a detour or
// a switch, and the lattice solves them in about a second.
const std::pair<Pose, Pose> kSmallQueries[] = {
    {deg(7.866, 2.786, -32.68), deg(7.977, 3.614, -19.42)},
    {deg(7.659, 0.820, 8.00), deg(7.252, 1.344, 16.90)},
    {deg(3.222, 0.987, -26.74), deg(3.468, -0.036, -10.60)},
};

TEST_CASE("every planner's path passes the re-check", "[plan][planners]") {
    // An easy query (valid in several modes along the way) and one that needs a switch.
    const std::pair<Pose, Pose> queries[] = {{deg(4.6, 2.6, 12.0), deg(5.5, 2.7, 22.0)}, kSmallQueries[1]};
    for (const std::string& name : planner_names()) {
        for (const auto& [start, goal] : queries) {
            PlanRequest r = request(start, goal, name);
            // Work budgets, no clock, so that what solves does not depend on the machine:
            // the lattice's in expansions (each of its coarse-to-fine levels), the others'
            // in iterations.
            r.iterations = name == "lattice" ? 1'000'000 : 3000;
            INFO(name);
            const PlanResult result = plan(r);
            CHECK(result.planner == name);
            // The planners that plan switches solve both queries.
            const bool switches = name == "vamrm" || name == "lattice";
            if (result.status == PlanStatus::Solved || switches) {
                require_valid(r, result);
                CHECK(result.reason.empty());
                continue;
            }
            // OMPL's stock planners need not solve the harder query within the budget; when
            // they do not, the reason says so: the budget that ran out, or that the planner
            // cannot switch.
            INFO(result.reason);
            REQUIRE_FALSE(result.reason.empty());
            CHECK_THAT(result.reason, Contains(name));
            const bool names_budget = result.reason.find("within 3000 iterations") != std::string::npos;
            const bool names_switch = result.reason.find("switch") != std::string::npos;
            CHECK((names_budget || names_switch));
        }
    }
}

TEST_CASE("vamrm's cost is within 10% of the lattice optimum", "[plan][optimality][sweep]") {
    for (const auto& [start, goal] : kSmallQueries) {
        PlanRequest lattice = request(start, goal, "lattice");
        const PlanResult best = plan(lattice);
        require_valid(lattice, best);
        PlanRequest rm = request(start, goal, "vamrm");
        rm.iterations = 20000;
        const PlanResult ours = plan(rm);
        require_valid(rm, ours);
        INFO("lattice " << best.cost << ", vamrm " << ours.cost);
        CHECK(ours.cost <= 1.10 * best.cost);
    }
}

TEST_CASE("the same seed and work budget give the same path", "[plan][determinism]") {
    PlanRequest r = demonstration_request();
    r.iterations = 2000;
    r.seed = 11;
    const PlanResult a = plan(r), b = plan(r);
    require_valid(r, a);
    REQUIRE(a.path.waypoints.size() == b.path.waypoints.size());
    for (std::size_t i = 0; i < a.path.waypoints.size(); ++i) {
        CHECK(a.path.waypoints[i].pose.x == b.path.waypoints[i].pose.x);
        CHECK(a.path.waypoints[i].pose.y == b.path.waypoints[i].pose.y);
        CHECK(a.path.waypoints[i].pose.phi == b.path.waypoints[i].pose.phi);
        CHECK(a.path.waypoints[i].mode == b.path.waypoints[i].mode);
    }
    CHECK(a.cost == b.cost);
}

TEST_CASE("fixed start and goal modes are kept", "[plan]") {
    PlanRequest r = request(deg(4.6, 2.6, 12.0), deg(5.5, 2.7, 22.0));
    r.start_mode = ActuatingMode::from_number(1);
    r.goal_mode = ActuatingMode::from_number(8);
    r.iterations = 2000;
    const PlanResult result = plan(r);
    require_valid(r, result);
    CHECK(result.path.waypoints.front().mode.number() == 1);
    CHECK(result.path.waypoints.back().mode.number() == 8);
}

TEST_CASE("the clearance objective keeps farther from the thresholds", "[plan][objective]") {
    PlanRequest r = demonstration_request();
    r.iterations = 4000;
    const PlanResult shortest = plan(r);
    r.objective = Objective::Clearance;
    const PlanResult clear = plan(r);
    require_valid(r, shortest);
    require_valid(r, clear);
    CHECK(clear.length >= shortest.length * 0.999);
    CHECK(clear.min_inv_kappa >= shortest.min_inv_kappa);
}

TEST_CASE("start and goal in disconnected valid regions give no path", "[plan]") {
    // With psi < 25 deg the poses valid in some mode split into separate regions; a
    // flood fill of the union over modes (0.05 x 0.05 x 1 deg grid) puts these two
    // orientations at the centre in different ones (the gap near phi = -15 deg is
    // several degrees wide). Both ends are valid, so this is no_path, not bad input.
    PlanRequest r = request(deg(5.0, 2.9, 0.0), deg(5.0, 2.9, -60.0));
    r.settings.thresholds.max_psi_deg = 25.0;
    r.iterations = 20000;
    const PlanResult result = plan(r);
    CHECK(result.status == PlanStatus::NoPath);
    CHECK(result.path.waypoints.empty());
    CHECK_THAT(result.reason, Contains("20000 iterations"));
}

TEST_CASE("bad requests name the field", "[plan][input]") {
    const PlanRequest demo = demonstration_request();
    auto field_of = [](PlanRequest r) {
        try {
            plan(r);
        } catch (const Error& e) {
            return e.field();
        }
        return std::string("accepted");
    };
    PlanRequest r = demo;
    r.start.x = std::nan("");
    CHECK(field_of(r) == "start.x");
    r = demo;
    r.goal.phi = std::numeric_limits<double>::infinity();
    CHECK(field_of(r) == "goal.phi");
    CHECK_THROWS_WITH(parse_planner("RRTfoo"), Catch::Contains("unknown planner") && Catch::Contains("vamrm"));
    CHECK_THROWS_WITH(parse_objective("fast"), Catch::Contains("unknown objective"));
    r = demo;
    r.planner_params["no_such_parameter"] = "1";
    CHECK(field_of(r) == "planner_params.no_such_parameter");
    r = demo;
    r.planner_params["connection_factor"] = "fast";
    CHECK(field_of(r) == "planner_params.connection_factor");
    r = demo;
    r.settings.modes = ModeSet{};
    CHECK(field_of(r) == "settings.modes");
    r = demo;
    r.time_limit_s = -1.0;
    CHECK(field_of(r) == "time_limit_s");
    r = demo;
    r.seed = 0;
    CHECK(field_of(r) == "seed");
}

TEST_CASE("bad start and goal poses say why, mode by mode", "[plan][input]") {
    const PlanRequest demo = demonstration_request();
    PlanRequest r = demo;
    r.goal = deg(0.2, 9.0, 0.0);
    CHECK_THAT(error_message(r), Contains("goal") && Contains("not reachable"));

    // Reachable but valid in no mode: near the edge of the reachable region.
    const ModeEvaluator exact(r.settings.mechanism, r.settings.index, r.settings.thresholds);
    Pose bad = deg(3.25, 5.25, 15.0);
    REQUIRE(exact.evaluate(bad, ActuatingMode{}).inv_kappa >= 0.0);
    PoseEvaluation e;
    exact.evaluate(bad, e);
    REQUIRE(e.reachable);
    REQUIRE(e.valid.empty());
    r = demo;
    r.goal = bad;
    const std::string message = error_message(r);
    CHECK_THAT(message, Contains("goal") && Contains("valid in no actuating mode"));
    for (int m = 1; m <= 8; ++m) CHECK_THAT(message, Contains("mode " + std::to_string(m) + ":"));
    CHECK_THAT(message, Contains("kappa_F^-1") || Contains("psi"));

    // Valid, but not in the requested mode.
    r = demo;
    r.start_mode = ActuatingMode::from_number(1);
    CHECK_THAT(error_message(r), Contains("start") && Contains("not valid in actuating mode 1"));
}

TEST_CASE("planners by kind: the registry, their parameters, and parameters set through the request",
          "[plan][planners][params]") {
    REQUIRE(planners().front().kind == PlannerKind::Vamrm);
    for (const PlannerInfo& p : planners()) {
        CHECK(parse_planner(p.name) == p.kind);
        CHECK(to_string(p.kind) == p.name);
    }
    const std::vector<PlannerParameter> vamrm = planner_parameters(PlannerKind::Vamrm);
    const auto has = [](const std::vector<PlannerParameter>& ps, const std::string& name) {
        return std::any_of(ps.begin(), ps.end(), [&](const PlannerParameter& p) { return p.name == name; });
    };
    CHECK(has(vamrm, "connection_factor"));
    CHECK(has(vamrm, "max_memory_mb"));
    CHECK(has(planner_parameters(PlannerKind::Lattice), "xy_resolution"));

    // A parameter changes the run: a coarser lattice examines fewer vertices and still
    // returns a checked path.
    PlanRequest r = request(deg(5.0, 2.9, 0.0), deg(5.6, 2.9, 0.0), "lattice");
    r.iterations = 0;
    const PlanResult fine = plan(r);
    r.planner_params["xy_resolution"] = "0.2";
    r.planner_params["phi_resolution_deg"] = "4";
    const PlanResult coarse = plan(r);
    REQUIRE(fine.status == vam::PlanStatus::Solved);
    REQUIRE(coarse.status == vam::PlanStatus::Solved);
    CHECK(planner_memory_mb(coarse) < planner_memory_mb(fine));
}

TEST_CASE("a mode restriction plans within those modes only", "[plan][modes]") {
    // The demonstration query needs a switch: restricted to one mode valid at the start,
    // no goal mode is allowed.
    PlanRequest r = demonstration_request();
    r.iterations = 400;
    r.settings.modes = ModeSet(static_cast<std::uint8_t>(1u << (4 - 1)));  // mode 4
    CHECK_THROWS_AS(plan(r), Error);
    // A query one mode can serve: every waypoint in that mode, no switch.
    PlanRequest one = request(deg(5.0, 2.9, 0.0), deg(5.6, 2.9, 0.0));
    one.settings.modes = ModeSet(static_cast<std::uint8_t>(1u << (1 - 1)));  // mode 1
    const PlanResult result = plan(one);
    REQUIRE(result.status == vam::PlanStatus::Solved);
    CHECK(result.switches == 0);
    for (const auto& w : result.path.waypoints) CHECK(w.mode.number() == 1);
}

}  // namespace test_roadmap_plan
