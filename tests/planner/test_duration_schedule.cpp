// The schedule by time with its durations from a callback (time_schedule.hpp,
// ScheduleDuration), as the duration objective's stoppable schedule uses it: with
// time_parameterize's durations it is schedule_by_time, with and without switch poses
// added between the given ones (the search over the added ones, and the fallback to the
// given ones alone, both through the callback); it asks the callback for every duration it
// uses, and a callback that stops after k timings ends it with no schedule after those k.

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "committed_queries.hpp"
#include "path_compare.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_duration_schedule {

using namespace vam;
using namespace vam::planner;

namespace {

using test::same_path;

}  // namespace

TEST_CASE("the schedule by time through a duration callback is schedule_by_time", "[duration][schedule]") {
    PlanningSettings settings;  // the paper's mechanism
    const TrajectoryOptions timing;
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    int compared = 0, stopped = 0;
    for (std::size_t k = 0; k < qs.size() && compared < 6; ++k) {
        PlanRequest r;
        r.start = qs[k].start;
        r.goal = qs[k].goal;
        r.settings = settings;
        r.settings.switch_cost = 0.1;  // switches, so that there are modes to choose
        r.iterations = 200;
        r.seed = 5;
        PlanResult p;
        try {
            p = plan(r);
        } catch (const Error& e) {
            CHECK(e.kind() == Error::Kind::InvalidInput);
            continue;
        }
        if (p.status != PlanStatus::Solved) continue;
        INFO("query " << qs[k].id);
        for (const double spacing : {0.0, 0.5 * settings.mechanism.characteristic_length()}) {
            INFO("spacing " << spacing);
            TimeSchedule expected;
            try {
                expected = schedule_by_time(r.settings, p.path, timing, std::nullopt, std::nullopt, spacing);
            } catch (const Error& e) {
                REQUIRE(e.kind() == Error::Kind::InvalidInput);
                continue;
            }
            int asked = 0;
            const ScheduleDuration timed = [&](const ModePath& path) -> std::optional<double> {
                ++asked;
                return time_parameterize(r.settings, path, timing).duration;
            };
            const std::optional<TimeSchedule> got =
                schedule_by_time(r.settings, p.path, timing, std::nullopt, std::nullopt, spacing, timed);
            REQUIRE(got.has_value());
            CHECK(same_path(got->path, expected.path));
            CHECK(got->duration == expected.duration);
            CHECK(got->given_duration == expected.given_duration);
            CHECK(got->runs_timed == expected.runs_timed);
            // The given path, every distinct run, and the result (twice each with the
            // fallback's second search, which times its own given path and runs again).
            CHECK(asked >= expected.runs_timed + 2);
            // Its duration is the path's own timing.
            CHECK(got->duration == time_parameterize(r.settings, got->path, timing).duration);
            ++compared;
            if (asked > 3) {
                int timings = 0;
                const ScheduleDuration stop_after_two = [&](const ModePath& path) -> std::optional<double> {
                    if (timings == 2) return std::nullopt;
                    ++timings;
                    return time_parameterize(r.settings, path, timing).duration;
                };
                CHECK_FALSE(schedule_by_time(r.settings, p.path, timing, std::nullopt, std::nullopt, spacing,
                                             stop_after_two)
                                .has_value());
                CHECK(timings == 2);
                ++stopped;
            }
        }
    }
    CHECK(compared >= 6);
    CHECK(stopped >= 1);
}

}  // namespace test_duration_schedule
