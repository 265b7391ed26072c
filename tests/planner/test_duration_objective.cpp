// The duration objective (docs/planner.md, "Plans chosen by duration"): its plan is never
// longer than the length objective's at switch costs 0.1, 1, 3 and 10 under either
// schedule, computed here through the public API and timed here; its cost is its
// trajectory's duration; its path passes the exact re-check; the lower bound it skips
// candidates by is below every timed duration; its search cost's heuristic is below its
// cost; bad requests are refused naming the field.

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "committed_queries.hpp"
#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_duration_objective {

using namespace vam;
using namespace vam::planner;

namespace {

/// examples/geometries/tabletop_upright.json: a torque limit of 3 N m that binds under
/// gravity with a 0.5 kg payload.
Mechanism upright() {
    return Mechanism(Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_upright.json"));
}

/// Fast joints, so that the torque limit (with a dynamics object) and the holds matter.
TrajectoryOptions fast_timing() {
    TrajectoryOptions t;
    t.max_velocity_deg_s = 360.0;
    t.max_acceleration_deg_s2 = 3600.0;
    return t;
}

struct Case {
    std::string name;
    PlanRequest request;  ///< the length objective's request; the duration objective's adds timing
    TrajectoryOptions timing;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    const auto add = [&](const std::string& name, const Pose& start, const Pose& goal, const Mechanism* m,
                         const TrajectoryOptions& timing) {
        Case c;
        c.name = name;
        c.request.start = start;
        c.request.goal = goal;
        c.request.iterations = 300;
        c.request.seed = 3;
        if (m) c.request.settings.mechanism = *m;
        c.timing = timing;
        out.push_back(c);
    };
    const PlanRequest demo = demonstration_request();
    const Mechanism table = upright();
    add("demonstration", demo.start, demo.goal, nullptr, TrajectoryOptions{});
    add("demonstration upright", demo.start, demo.goal, &table, fast_timing());
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    for (const std::size_t k : {std::size_t{2}, std::size_t{11}}) {
        REQUIRE(k < qs.size());
        add(qs[k].id, qs[k].start, qs[k].goal, nullptr, TrajectoryOptions{});
    }
    return out;
}

double timed(const PlanningSettings& s, const ModePath& path, const TrajectoryOptions& timing) {
    return time_parameterize(s, path, timing).duration;
}

PlanRequest by_duration(const Case& c) {
    PlanRequest r = c.request;
    r.objective = Objective::Duration;
    r.timing = c.timing;
    return r;
}

std::string refused_field(const std::function<void()>& run) {
    try {
        run();
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::InvalidInput);
        return e.field();
    }
    return "(accepted)";
}

}  // namespace

TEST_CASE("the duration plan is never longer than the length objective at any swept switch cost or schedule",
          "[duration][sweep]") {
    for (const Case& c : cases()) {
        INFO("query " << c.name);
        const PlanResult d = plan(by_duration(c));
        REQUIRE(d.status == PlanStatus::Solved);
        const PlanningSettings& s = c.request.settings;
        // The cost is the duration of the trajectory the path gets, timed here again.
        CHECK(d.cost == timed(s, d.path, c.timing));
        REQUIRE(duration_choice(d).has_value());
        INFO("chosen: " << duration_choice(d)->candidate << ", " << d.cost << " s");
        // The exact re-check, independently of the planner's.
        const PathCheck check = verify_path(s.exact_evaluator(), d.path,
                                            verification_step(s.mechanism.characteristic_length()),
                                            c.request.start, c.request.goal);
        CHECK(check.ok);
        for (const double switch_cost : {0.1, 1.0, 3.0, 10.0}) {
            PlanRequest r = c.request;
            r.settings.switch_cost = switch_cost;
            const PlanResult length = plan(r);
            REQUIRE(length.status == PlanStatus::Solved);
            const double by_switches = timed(s, length.path, c.timing);
            PlanResult rescheduled = length;
            reschedule_by_time(r.settings, c.timing, r.start_mode, r.goal_mode, rescheduled);
            const double by_time = timed(s, rescheduled.path, c.timing);
            INFO("switch cost " << switch_cost << ": " << by_switches << " s, by time " << by_time << " s");
            CHECK(d.cost <= by_switches);
            CHECK(d.cost <= by_time);
        }
    }
}

TEST_CASE("a prepared roadmap's duration plan is never longer than its length plans", "[duration][prepared]") {
    RoadmapBuildOptions o;
    o.samples = 1500;
    o.seed = 5;
    const PreparedRoadmap map = PreparedRoadmap::build(PlanningSettings{}, o);
    const TrajectoryOptions timing;
    PlanRequest r = map.request();
    r.start = demonstration_request().start;
    r.goal = demonstration_request().goal;
    PlanRequest d = r;
    d.objective = Objective::Duration;
    d.timing = timing;
    const PlanResult best = map.plan(d);
    REQUIRE(best.status == PlanStatus::Solved);
    CHECK(best.cost == timed(map.settings(), best.path, timing));
    for (const double switch_cost : {0.1, 1.0, 3.0, 10.0}) {
        INFO("switch cost " << switch_cost);
        r.settings.switch_cost = switch_cost;
        PlanResult length = map.plan(r);
        REQUIRE(length.status == PlanStatus::Solved);
        CHECK(best.cost <= timed(map.settings(), length.path, timing));
        reschedule_by_time(r.settings, timing, r.start_mode, r.goal_mode, length);
        CHECK(best.cost <= timed(map.settings(), length.path, timing));
    }
    // Clearance is still refused there.
    PlanRequest c = r;
    c.objective = Objective::Clearance;
    CHECK(refused_field([&] { map.plan(c); }) == "objective");
}

TEST_CASE("the duration lower bound is below the timed duration of every path", "[duration][bound][sweep]") {
    // Paths of many shapes (the committed queries' length plans, planned and raw) under
    // timings that stop at every corner or blend, with and without jerk, torque limits and
    // holds, and with limits per joint (each joint's own in the bound).
    std::vector<TrajectoryOptions> timings(5);
    timings[1].blend = 0.0;
    timings[2].max_jerk_deg_s3 = 900.0;
    timings[3] = fast_timing();
    timings[3].switch_duration_s = 0.1;
    timings[4].max_joint_velocity_deg_s = std::array<double, 3>{60.0, 20.0, 45.0};
    timings[4].max_joint_acceleration_deg_s2 = std::array<double, 3>{150.0, 90.0, 40.0};
    const Mechanism table = upright();
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    int compared = 0;
    for (std::size_t k = 0; k < qs.size() && k < 8; ++k) {
        for (const bool raw : {false, true}) {
            PlanRequest r;
            r.start = qs[k].start;
            r.goal = qs[k].goal;
            r.iterations = 200;
            r.simplify = !raw;
            const PlanResult p = plan(r);
            if (p.status != PlanStatus::Solved) continue;
            for (std::size_t t = 0; t < timings.size(); ++t) {
                PlanningSettings s = r.settings;
                if (t == 3) s.mechanism = table;  // the same path under a torque limit
                double exact = 0.0;
                try {
                    exact = timed(s, p.path, timings[t]);
                } catch (const Error&) {
                    continue;  // not valid under the table-top's torque limit
                }
                const double bound = duration_lower_bound(s, p.path, timings[t]);
                INFO("query " << qs[k].id << " raw " << raw << " timing " << t);
                CHECK(bound > 0.0);
                CHECK(bound <= exact);
                ++compared;
            }
        }
    }
    CHECK(compared >= 38);
    // The rest-to-rest time: the triangle below full speed, the trapezoid above, joined.
    CHECK(rest_to_rest_time(0.0, 1.0, 2.0) == 0.0);
    CHECK(rest_to_rest_time(0.5, 1.0, 2.0) == Approx(2.0 * std::sqrt(0.25)));
    CHECK(rest_to_rest_time(2.0, 1.0, 2.0) == Approx(2.0 + 0.5));
    CHECK(rest_to_rest_time(0.5 - 1e-12, 1.0, 2.0) == Approx(rest_to_rest_time(0.5, 1.0, 2.0)));
}

TEST_CASE("the duration search cost's heuristic is never above its cost", "[duration][objective]") {
    // The paper's mechanism, and the upright table-top whose static torques weigh the cost.
    for (const bool torques : {false, true}) {
        INFO("torque share " << torques);
        PlanningSettings s;
        if (torques) s.mechanism = upright();
        const auto si = make_space_information(s);
        const TrajectoryOptions t = torques ? fast_timing() : TrajectoryOptions{};
        const DurationBoundObjective objective(si, s.mechanism, t, torques);
        const DurationBoundObjective plain(si, s.mechanism, t, false);
        const ModeEvaluator ev = s.planning_evaluator();
        const Box2 box = s.mechanism.reachable_box();
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()),
            uphi(-0.6, 0.6);
        ompl::base::State* a = si->allocState();
        ompl::base::State* b = si->allocState();
        int compared = 0, weighed = 0;
        while (compared < 300) {
            const Pose p{ux(rng), uy(rng), uphi(rng)};
            const Pose q = interpolate(p, Pose{ux(rng), uy(rng), uphi(rng)}, 0.1);
            const ModeSet both = ev.valid_modes(p) & ev.valid_modes(q);
            for (const ActuatingMode& m : all_actuating_modes()) {
                if (!both.contains(m)) continue;
                ModeStateSpace::set(a, p, m);
                ModeStateSpace::set(b, q, m);
                const double cost = objective.motionCost(a, b).value();
                CHECK(cost > 0.0);
                CHECK(objective.motionCostHeuristic(a, b).value() <= cost);
                // The static torques only ever slow the estimate.
                CHECK(cost >= plain.motionCost(a, b).value());
                weighed += cost > plain.motionCost(a, b).value() ? 1 : 0;
                ++compared;
            }
        }
        CHECK((weighed > 0) == torques);
        // A switch costs its hold and the stops around it.
        ModeStateSpace::set(b, ModeStateSpace::pose(a),
                            ActuatingMode::from_number(ModeStateSpace::mode(a).number() % 8 + 1));
        CHECK(objective.motionCost(a, b).value() ==
              Approx(t.switch_duration_s + t.max_velocity_deg_s / t.max_acceleration_deg_s2));
        si->freeState(a);
        si->freeState(b);
    }
}

TEST_CASE("the duration objective refuses a request without timing or with a pose path naming the field",
          "[duration][input]") {
    PlanRequest r = demonstration_request();
    r.iterations = 50;
    r.objective = Objective::Duration;
    CHECK(refused_field([&] { plan(r); }) == "timing");
    r.timing = TrajectoryOptions{};
    r.timing->max_velocity_deg_s = -1.0;
    CHECK(refused_field([&] { plan(r); }) == "max_velocity_deg_s");
    r.timing = TrajectoryOptions{};
    r.set_along({r.start, r.goal});
    CHECK(refused_field([&] { plan(r); }) == "objective");
    // The other objectives ignore the timing.
    PlanRequest length = demonstration_request();
    length.iterations = 50;
    PlanRequest with_timing = length;
    with_timing.timing = TrajectoryOptions{};
    const PlanResult a = plan(length), b = plan(with_timing);
    CHECK(a.cost == b.cost);
    CHECK_FALSE(duration_choice(b).has_value());
    CHECK(parse_objective("duration") == Objective::Duration);
    CHECK(to_string(Objective::Duration) == "duration");
    CHECK(to_string(parse_objective(to_string(Objective::Clearance))) == "clearance");
}

TEST_CASE("a cancelled or capped duration search returns no path and says why", "[duration][cancel]") {
    PlanRequest r = demonstration_request();
    r.iterations = 50;
    r.objective = Objective::Duration;
    r.timing = TrajectoryOptions{};
    r.cancel = std::make_shared<const std::atomic<bool>>(true);
    const PlanResult cancelled = plan(r);
    CHECK(cancelled.status == PlanStatus::NoPath);
    CHECK_THAT(cancelled.reason, Catch::Contains("cancelled"));
    CHECK(duration_choice(cancelled).has_value());
    // A cap far below one run's time: planning stops there, whatever the iterations.
    r.cancel = nullptr;
    r.iterations = 200000;
    r.max_wall_time_s = 0.02;
    const PlanResult capped = plan(r);
    // Past the cap no further run starts, no candidate is rescheduled, and only a first
    // solution is timed (no wall-clock assertion: the sanitizers slow everything).
    REQUIRE(duration_choice(capped).has_value());
    CHECK(duration_choice(capped)->timed <= 1);
    if (capped.status == PlanStatus::Solved) CHECK(duration_choice(capped)->candidate.find("schedule time") == std::string::npos);
}

}  // namespace test_duration_objective
