// The duration objective's first plan under a wall-clock cap (docs/planner.md, "Plans
// chosen by duration"): a quick first search's path, timed coarsely at once
// (duration_first_timing), whose cost is the duration of a trajectory within every limit.
// The trajectories are checked from their samples: joint rates and accelerations by
// divided differences, torques by the inverse dynamics of each sample's state, validity
// under the exact thresholds.

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "committed_queries.hpp"
#include "duration_fixtures.hpp"
#include "path_compare.hpp"
#include "trajectory_checks.hpp"
#include "vam/base/error.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration.hpp"
#include "vam/planner/plan_report.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_duration_first_plan {

using namespace vam;
using namespace vam::planner;
using test::same_path;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The largest share of the torque limit any sample's state needs, by the inverse
/// dynamics of the sample's pose, twist and acceleration in its mode (not the
/// trajectory's own torques).
double peak_torque_share(const PlanningSettings& settings, const Trajectory& tr) {
    const auto& dyn = settings.mechanism.geometry().dynamics;
    REQUIRE(dyn);
    REQUIRE(dyn->max_torque);
    const DynamicsModel model(settings.mechanism);
    DynamicsData data;
    double peak = 0.0;
    const double unit = model.length_unit();  // geometry units -> metres (the dynamics' SI)
    for (const TrajectorySample& s : tr.samples) {
        const Eigen::Vector3d twist(unit * s.velocity[0], unit * s.velocity[1], s.velocity[2]);
        const Eigen::Vector3d accel(unit * s.acceleration[0], unit * s.acceleration[1], s.acceleration[2]);
        const ModeTorques& t = inverse_dynamics(model, data, s.pose, twist, accel, settings.wrench())[s.mode.number() - 1];
        REQUIRE(t.status == DynamicsStatus::Ok);
        for (int i = 0; i < 3; ++i) peak = std::max(peak, std::abs(t.torque[i]) / (*dyn->max_torque)[i]);
    }
    return peak;
}

/// A trajectory of `path` keeps the joint-rate, acceleration and torque limits of
/// `timing` at its samples, and every sample is valid.
void check_limits(const PlanningSettings& settings, const Trajectory& tr, const TrajectoryOptions& timing) {
    const double vmax = deg_to_rad(timing.max_velocity_deg_s), amax = deg_to_rad(timing.max_acceleration_deg_s2);
    REQUIRE(tr.samples.size() >= 3);
    CHECK(tr.samples.back().t == Approx(tr.duration).margin(1e-9));
    CHECK(test::peak_divided_difference(tr, 1, 1e-4) <= vmax * 1.001);
    CHECK(test::peak_divided_difference(tr, 2, 1e-4) <= amax * 1.001);
    CHECK(peak_torque_share(settings, tr) <= 1.0 + 1e-6);
    test::check_samples_valid(tr, settings.exact_evaluator());
}

}  // namespace

TEST_CASE("the first plan's coarse timing keeps every limit and times the same curve", "[duration][first]") {
    PlanningSettings settings;
    settings.mechanism = test::example_table("tabletop_upright.json");
    const TrajectoryOptions timing = test::fast_timing();
    const TrajectoryOptions coarse = duration_first_timing(timing);
    CHECK(coarse.grid_step >= timing.grid_step);
    CHECK(coarse.grid_per_motion <= timing.grid_per_motion);
    CHECK_NOTHROW(coarse.validate());
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    int checked = 0;
    for (std::size_t k = 0; k < qs.size() && checked < 4; ++k) {
        PlanRequest r;
        r.start = qs[k].start;
        r.goal = qs[k].goal;
        r.settings = settings;
        r.iterations = 200;
        r.seed = 2;
        PlanResult p;
        try {
            p = plan(r);
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);  // an end valid in no mode on this table
            continue;
        }
        if (p.status != PlanStatus::Solved) continue;
        INFO("query " << qs[k].id);
        const Trajectory fine = time_parameterize(settings, p.path, timing);
        const Trajectory rough = time_parameterize(settings, p.path, coarse);
        check_limits(settings, rough, timing);
        // The same path, stopped at the same switches, never faster than its lower bound.
        CHECK(rough.switches.size() == fine.switches.size());
        CHECK(rough.duration >= duration_lower_bound(settings, p.path, timing));
        CHECK(rough.samples.front().pose.x == fine.samples.front().pose.x);
        CHECK(rough.samples.back().pose.x == fine.samples.back().pose.x);
        ++checked;
    }
    CHECK(checked >= 3);
}

TEST_CASE("plans under tiny wall-clock caps are returned re-checked and their cost is their trajectory's duration",
          "[duration][first]") {
    PlanRequest r = demonstration_request();
    r.settings.mechanism = test::example_table("tabletop_upright.json");
    r.objective = Objective::Duration;
    r.timing = test::fast_timing();
    int solved = 0, coarse_first = 0, first_returned_count = 0;
    for (const double cap : {0.02, 0.05, 0.1, 0.3}) {
        INFO("cap " << cap << " s");
        PlanRequest capped = r;
        capped.time_limit_s = 0.5 * cap;
        capped.max_wall_time_s = cap;
        const PlanResult p = plan(capped);
        if (p.status != PlanStatus::Solved) continue;  // a loaded machine may find nothing in 20 ms
        ++solved;
        const auto choice = duration_choice(p);
        REQUIRE(choice.has_value());
        CHECK(verify_path(r.settings.exact_evaluator(), p.path, 0.0, r.start, r.goal).ok);
        // The first timed candidate is the quick search's first path, timed coarsely, and
        // it came first: its duration is no shorter than the returned plan's.
        if (ends_with(choice->first_candidate, ", first path, coarse timing")) ++coarse_first;
        CHECK(choice->first_timed_s >= 0.0);
        CHECK(choice->first_timed_s <= p.planning_time_s);
        // Another path replaced the first timed one only when strictly faster. (The first
        // may come from a later search when the quick one finds nothing within its budget;
        // returned, it has lost the coarse timing's suffix.)
        std::string first_name = choice->first_candidate;
        const std::string coarse = ", coarse timing";
        if (ends_with(first_name, coarse)) first_name.resize(first_name.size() - coarse.size());
        const bool first_returned = choice->candidate == first_name;
        first_returned_count += first_returned ? 1 : 0;
        if (!first_returned) CHECK(choice->first_duration_s > p.cost);
        // The cost is the duration of the trajectory the request's timing gives the path
        // (what the front ends write), also when the first path was returned before its
        // exact timing.
        CHECK(choice->candidate.find("coarse timing") == std::string::npos);
        const Trajectory tr = time_parameterize(r.settings, p.path, *r.timing);
        CHECK(p.cost == tr.duration);
        check_limits(r.settings, tr, *r.timing);
    }
    CHECK(solved >= 2);
    CHECK(coarse_first >= 1);
    INFO("plans that returned the first path: " << first_returned_count);
    SUCCEED();
}

}  // namespace test_duration_first_plan

namespace test_duration_first_plan {

TEST_CASE("under an iteration budget a short cap that does not bite changes nothing", "[duration][first]") {
    // Caps of at most 2 s coarsen the refinement's rough timing and any cap adds the quick
    // first search, but only under a time budget.
    PlanRequest r = demonstration_request();
    r.objective = Objective::Duration;
    r.timing = TrajectoryOptions{};
    r.iterations = 60;
    r.seed = 4;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult a = plan(r);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PlanRequest capped = r;
    capped.max_wall_time_s = 2.0;
    const PlanResult b = plan(capped);
    REQUIRE(a.status == PlanStatus::Solved);
    REQUIRE(b.status == PlanStatus::Solved);
    INFO("uncapped plan " << took << " s, capped " << b.planning_time_s << " s");
    // The cap bit nowhere when the capped plan ended well before it (a loaded or
    // sanitized machine may be too slow for that: then nothing is compared).
    if (took > 0.8 * capped.max_wall_time_s || b.planning_time_s > 0.8 * capped.max_wall_time_s) return;
    CHECK(same_path(a.path, b.path));
    CHECK(a.cost == b.cost);
    CHECK(duration_choice(a)->candidate == duration_choice(b)->candidate);
    CHECK(duration_choice(a)->timed == duration_choice(b)->timed);
    CHECK(duration_choice(b)->first_candidate.find("coarse timing") == std::string::npos);
}

}  // namespace test_duration_first_plan
