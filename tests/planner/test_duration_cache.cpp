// The duration objective's cache of timed paths (duration_cache.hpp): a duration from
// the cache is the path's own time_parameterize duration, timed here without it, for
// paths planned on the committed queries, as planned and rescheduled by time, with and
// without a torque limit; and the duration plan is never longer than the length plans of
// the committed dynamic queries (benchmarks/queries/dynamic_queries.csv) on the wall-mounted
// table-top under the same iteration budget.

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "committed_queries.hpp"
#include "duration_fixtures.hpp"
#include "sanitizers.hpp"
#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration_cache.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_duration_cache {

using namespace vam;
using namespace vam::planner;

namespace {

double uncached(const PlanningSettings& s, const ModePath& path, const TrajectoryOptions& timing) {
    return time_parameterize(s, path, timing).duration;
}

struct DynamicQuery {
    std::string id, geometry;
    Pose start, goal;
};

std::vector<DynamicQuery> dynamic_queries() {
    const std::string path = std::string(VAM_SOURCE_DIR) + "/benchmarks/queries/dynamic_queries.csv";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string line;
    std::getline(in, line);  // id,geometry,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg
    std::vector<DynamicQuery> out;
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::vector<std::string> f;
        for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
        if (f.size() != 8) continue;
        out.push_back({f[0], f[1], {std::stod(f[2]), std::stod(f[3]), deg_to_rad(std::stod(f[4]))},
                       {std::stod(f[5]), std::stod(f[6]), deg_to_rad(std::stod(f[7]))}});
    }
    return out;
}

}  // namespace

TEST_CASE("a cached duration is the uncached timing of the same path", "[duration][cache]") {
    struct Setup {
        PlanningSettings settings;
        TrajectoryOptions timing;
    };
    std::vector<Setup> setups(2);
    setups[1].settings.mechanism = test::example_table("tabletop_upright.json");
    setups[1].timing = test::fast_timing();
    setups[1].timing.switch_duration_s = 0.2;
    const std::vector<test::CommittedQuery> qs = test::committed_queries();
    // Under the sanitizers each torque-limited timing costs 30-40 times its time here:
    // two queries instead of six.
    const std::size_t queries = test::kSanitized ? 2 : 6;
    int compared = 0, rescheduled = 0;
    for (const Setup& setup : setups) {
        TimedPathCache cache(setup.settings, setup.timing);
        for (std::size_t k = 0; k < qs.size() && k < queries; ++k) {
            for (const double switch_cost : {0.1, 3.0}) {
                PlanRequest r;
                r.start = qs[k].start;
                r.goal = qs[k].goal;
                r.settings = setup.settings;
                r.settings.switch_cost = switch_cost;
                r.iterations = 200;
                r.seed = 7;
                PlanResult p;
                try {
                    p = plan(r);
                } catch (const Error& e) {
                    CHECK(e.kind() == Error::Kind::InvalidInput);  // an end valid in no mode on this table
                    continue;
                }
                if (p.status != PlanStatus::Solved) continue;
                INFO("query " << qs[k].id << " switch cost " << switch_cost);
                double exact = 0.0;
                try {
                    exact = uncached(setup.settings, p.path, setup.timing);
                } catch (const Error&) {
                    // Not timed: the cache refuses it alike and keeps nothing.
                    CHECK_THROWS_AS(cache.duration(p.path), Error);
                    CHECK_FALSE(cache.find(p.path).has_value());
                    continue;
                }
                // Rescheduled through the cache and without it: the same path, and the
                // durations it kept on the way are both paths' own timings.
                PlanResult through = p, plain = p;
                const std::size_t timings = cache.timings();
                cache.reschedule(std::nullopt, std::nullopt, through);
                reschedule_by_time(r.settings, setup.timing, std::nullopt, std::nullopt, plain);
                REQUIRE(through.path.waypoints.size() == plain.path.waypoints.size());
                for (std::size_t w = 0; w < plain.path.waypoints.size(); ++w) {
                    CHECK(through.path.waypoints[w].mode == plain.path.waypoints[w].mode);
                    CHECK(through.path.waypoints[w].pose.x == plain.path.waypoints[w].pose.x);
                    CHECK(through.path.waypoints[w].pose.y == plain.path.waypoints[w].pose.y);
                    CHECK(through.path.waypoints[w].pose.phi == plain.path.waypoints[w].pose.phi);
                }
                REQUIRE(cache.find(p.path).has_value());
                CHECK(*cache.find(p.path) == exact);
                REQUIRE(cache.find(through.path).has_value());
                CHECK(*cache.find(through.path) == uncached(setup.settings, through.path, setup.timing));
                // Both are then returned from the cache, without timing them again.
                CHECK(cache.duration(p.path) == exact);
                CHECK(cache.duration(through.path) == uncached(setup.settings, through.path, setup.timing));
                CHECK(cache.timings() == timings);
                rescheduled += through.path.switches() != p.path.switches() ? 1 : 0;
                // A path met for the first time is timed once, then kept.
                ModePath reversed = p.path;
                std::reverse(reversed.waypoints.begin(), reversed.waypoints.end());
                double back = 0.0;
                try {
                    back = uncached(setup.settings, reversed, setup.timing);
                } catch (const Error&) {
                    ++compared;
                    continue;
                }
                const std::size_t hits = cache.hits();
                const std::size_t known = cache.find(reversed).has_value() ? 1 : 0;  // another switch cost's path
                CHECK(cache.duration(reversed) == back);
                CHECK(cache.timings() == timings + 1 - known);
                CHECK(cache.hits() == hits + known);
                CHECK(cache.duration(reversed) == back);
                CHECK(cache.hits() == hits + known + 1);
                ++compared;
            }
        }
    }
    CHECK(compared >= static_cast<int>(2 * queries));
    INFO("rescheduled to other switches: " << rescheduled);
}

TEST_CASE("the duration plan is never longer than the length plans of committed dynamic queries",
          "[duration][cache][dynamic]") {
    const PlanningSettings base = [] {
        PlanningSettings s;
        s.mechanism = test::example_table("tabletop_wall.json");
        return s;
    }();
    // One query, and the extreme switch costs of the sweep, under the sanitizers.
    const int queries = test::kSanitized ? 1 : 2;
    const std::vector<double> switch_costs =
        test::kSanitized ? std::vector<double>{0.1, 10.0} : std::vector<double>{0.1, 1.0, 3.0, 10.0};
    int planned = 0;
    for (const DynamicQuery& q : dynamic_queries()) {
        if (q.geometry != "tabletop_wall.json" || planned >= queries) continue;
        INFO("query " << q.id);
        PlanRequest r;
        r.start = q.start;
        r.goal = q.goal;
        r.settings = base;
        r.iterations = 300;  // a work budget: every run below makes the same iterations
        r.seed = 5;
        PlanRequest d = r;
        d.objective = Objective::Duration;
        d.timing = test::fast_timing();
        const PlanResult best = plan(d);
        REQUIRE(best.status == PlanStatus::Solved);
        // Its cost is its own path's timing, re-timed here.
        CHECK(best.cost == uncached(base, best.path, *d.timing));
        CHECK(verify_path(base.exact_evaluator(), best.path, 0.0, q.start, q.goal).ok);
        for (const double switch_cost : switch_costs) {
            PlanRequest l = r;
            l.settings.switch_cost = switch_cost;
            PlanResult length = plan(l);
            REQUIRE(length.status == PlanStatus::Solved);
            INFO("switch cost " << switch_cost);
            CHECK(best.cost <= uncached(base, length.path, *d.timing));
            reschedule_by_time(l.settings, *d.timing, std::nullopt, std::nullopt, length);
            CHECK(best.cost <= uncached(base, length.path, *d.timing));
        }
        ++planned;
    }
    CHECK(planned == queries);
}

}  // namespace test_duration_cache
