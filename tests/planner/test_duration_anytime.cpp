// The duration objective under a deadline (docs/planner.md, "Plans chosen by duration"):
// its schedule by time, stoppable between timings, is the trajectory module's own
// schedule; a short wall-clock cap returns soon after it with a re-checked plan whose
// cost is its own timed duration; and under an iteration budget the plan is the same
// whatever a cap that does not bite.

#include <catch2/catch.hpp>

#include <chrono>
#include <string>
#include <vector>

#include "committed_queries.hpp"
#include "duration_fixtures.hpp"
#include "path_compare.hpp"
#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration.hpp"
#include "vam/planner/duration_cache.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_duration_anytime {

using namespace vam;
using namespace vam::planner;

namespace {

using test::same_path;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("the stoppable schedule by time is the schedule by time", "[duration][anytime][sweep]") {
    struct Setup {
        PlanningSettings settings;
        TrajectoryOptions timing;
    };
    std::vector<Setup> setups(2);
    setups[1].settings.mechanism = test::example_table("tabletop_upright.json");
    setups[1].timing = test::fast_timing();
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    int compared = 0, stopped_early = 0;
    for (const Setup& setup : setups) {
        for (std::size_t k = 0; k < qs.size() && k < 4; ++k) {
            PlanRequest r;
            r.start = qs[k].start;
            r.goal = qs[k].goal;
            r.settings = setup.settings;
            r.settings.switch_cost = 0.1;  // switches, so that the schedule has modes to choose
            r.iterations = 200;
            r.seed = 3;
            PlanResult p;
            try {
                p = plan(r);
            } catch (const Error& e) {
                CHECK(e.kind() == Error::Kind::InvalidInput);  // an end valid in no mode on this table
                continue;
            }
            if (p.status != PlanStatus::Solved) continue;
            INFO("query " << qs[k].id);
            PlanResult plain = p, through = p;
            TimeSchedule expected;
            try {
                expected = reschedule_by_time(r.settings, setup.timing, std::nullopt, std::nullopt, plain);
            } catch (const Error& e) {
                REQUIRE(e.kind() == Error::Kind::InvalidInput);
                continue;
            }
            TimedPathCache cache(r.settings, setup.timing);
            const std::optional<TimeSchedule> got =
                cache.reschedule(std::nullopt, std::nullopt, through, [] { return false; });
            REQUIRE(got.has_value());
            CHECK(same_path(got->path, expected.path));
            CHECK(same_path(through.path, plain.path));
            CHECK(got->duration == expected.duration);
            CHECK(got->given_duration == expected.given_duration);
            CHECK(through.switches == plain.switches);
            CHECK(through.cost == plain.cost);
            // Its durations are the paths' own timings.
            CHECK(got->duration == time_parameterize(r.settings, got->path, setup.timing).duration);
            ++compared;
            // Stopped before its third timing: no schedule, the plan untouched.
            if (cache.timings() > 3) {
                TimedPathCache fresh(r.settings, setup.timing);
                PlanResult untouched = p;
                int asked = 0;
                const std::optional<TimeSchedule> none = fresh.reschedule(
                    std::nullopt, std::nullopt, untouched, [&] { return ++asked > 2; });
                CHECK_FALSE(none.has_value());
                CHECK(same_path(untouched.path, p.path));
                CHECK(fresh.timings() <= 2);
                ++stopped_early;
            }
        }
    }
    CHECK(compared >= 4);
    CHECK(stopped_early >= 1);
}

TEST_CASE("a short wall-clock cap returns a re-checked plan soon after it", "[duration][anytime]") {
    PlanRequest r = demonstration_request();
    r.settings.mechanism = test::example_table("tabletop_upright.json");
    r.objective = Objective::Duration;
    r.timing = test::fast_timing();
    r.time_limit_s = 0.2;
    r.max_wall_time_s = 0.4;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult p = plan(r);
    const double wall = seconds_since(t0);
    REQUIRE(p.status == PlanStatus::Solved);
    REQUIRE(duration_choice(p).has_value());
    const PathCheck check = verify_path(r.settings.exact_evaluator(), p.path, 0.0, r.start, r.goal);
    CHECK(check.ok);
    // The cost is the returned path's own timed duration, and the bound holds below it.
    const auto t1 = std::chrono::steady_clock::now();
    const double timed = time_parameterize(r.settings, p.path, *r.timing).duration;
    const double one_timing = seconds_since(t1);
    CHECK(p.cost == timed);
    CHECK(duration_lower_bound(r.settings, p.path, *r.timing) <= timed);
    // The cap interrupts every step between two timings: the plan returns within the cap
    // and a few timings more (generous: the machine may be loaded, or sanitized).
    INFO("wall " << wall << " s, one timing " << one_timing << " s");
    CHECK(wall < r.max_wall_time_s + 10.0 * one_timing + 1.0);
    CHECK(p.planning_time_s <= wall);
    // The first candidate was timed after the first solution, within the plan.
    CHECK(duration_choice(p)->timed >= 1);
    CHECK(duration_choice(p)->first_timed_s >= p.time_to_first_s);
    CHECK(duration_choice(p)->first_timed_s <= p.planning_time_s);
    CHECK(duration_choice(p)->first_timed_cpu_s >= 0.0);
}

TEST_CASE("under an iteration budget a cap that does not bite changes nothing", "[duration][anytime]") {
    PlanRequest r = demonstration_request();
    r.settings.mechanism = test::example_table("tabletop_wall.json");
    r.objective = Objective::Duration;
    r.timing = test::fast_timing();
    r.iterations = 150;
    r.seed = 5;
    const PlanResult a = plan(r);
    PlanRequest capped = r;
    capped.max_wall_time_s = 1e4;
    const PlanResult b = plan(capped);
    REQUIRE(a.status == PlanStatus::Solved);
    REQUIRE(b.status == PlanStatus::Solved);
    CHECK(same_path(a.path, b.path));
    CHECK(a.cost == b.cost);
    CHECK(duration_choice(a)->candidate == duration_choice(b)->candidate);
    CHECK(duration_choice(a)->timed == duration_choice(b)->timed);
    CHECK(a.cost == time_parameterize(r.settings, a.path, *r.timing).duration);
    CHECK(verify_path(r.settings.exact_evaluator(), a.path, 0.0, r.start, r.goal).ok);
}

}  // namespace test_duration_anytime
