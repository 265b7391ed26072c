// Smoothed, time-optimal trajectories of planned paths (docs/planner.md, "Smoothing"): on
// the committed benchmark queries, every sample valid and within the limits, at rest at the
// start, the goal and through every switch and nowhere else; with a jerk limit, never slower
// than stopping at every corner. The smoothing and timing of given curves, without a
// planner, are tested in tests/trajectory/test_smooth_path.cpp.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "committed_queries.hpp"
#include "trajectory_checks.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_trajectory_smooth {

using namespace vam;
using namespace vam::planner;

TEST_CASE("committed queries: samples valid, limits kept, rest only at the ends, switches and reported stops") {
    std::ifstream in(std::string(VAM_SOURCE_DIR) + "/benchmarks/queries/queries.csv");
    REQUIRE(in);
    std::string line;
    std::getline(in, line);  // header
    const TrajectoryOptions o;
    const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2);
    int queries = 0, fallbacks = 0;
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string f[8];
        for (auto& x : f) std::getline(ss, x, ',');
        PlanRequest r;
        r.start = Pose{std::stod(f[2]), std::stod(f[3]), deg_to_rad(std::stod(f[4]))};
        r.goal = Pose{std::stod(f[5]), std::stod(f[6]), deg_to_rad(std::stod(f[7]))};
        r.iterations = 300;
        r.seed = 1;
        const PlanResult plan = planner::plan(r);
        INFO("query " << f[0]);
        REQUIRE(plan.status == PlanStatus::Solved);
        const Trajectory tr = time_parameterize(r.settings, plan.path, o);
        CHECK(tr.switches.size() == static_cast<std::size_t>(plan.switches));
        vam::test::check_samples_valid(tr, ModeEvaluator(r.settings.mechanism, r.settings.index, r.settings.thresholds));
        CHECK(vam::test::peak_divided_difference(tr, 1, 1e-4) <= vmax * 1.01);
        CHECK(vam::test::peak_divided_difference(tr, 2, 1e-4) <= amax * 1.01);
        vam::test::check_rest(tr, amax, true);
        for (const auto& s : tr.stops) fallbacks += s.reason == StopReason::Fallback;
        CHECK(tr.stops.size() == 0);  // measured: no query needs a fallback or reverses
        ++queries;
    }
    CHECK(queries == 32);
    CHECK(fallbacks == 0);
}

TEST_CASE("with a jerk limit, the smoothed trajectory is never slower than stopping at every corner, "
          "on every committed query, and every sample stays within the limits",
          "[trajectory][jerk][sweep]") {
    TrajectoryOptions o;
    o.max_jerk_deg_s3 = 500.0;
    o.dt = 0.005;
    const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2),
                 jmax = deg_to_rad(o.max_jerk_deg_s3);
    TrajectoryOptions stop = o;
    stop.blend = 0.0;
    int queries = 0, faster = 0;
    double worst = 0.0;
    for (const vam::test::CommittedQuery& q : vam::test::committed_queries()) {
        PlanRequest r;
        r.start = q.start;
        r.goal = q.goal;
        r.iterations = 300;
        r.seed = 1;
        const PlanResult plan = planner::plan(r);
        INFO("query " << q.id);
        REQUIRE(plan.status == PlanStatus::Solved);
        const Trajectory smooth = time_parameterize(r.settings, plan.path, o);
        const Trajectory rest = time_parameterize(r.settings, plan.path, stop);
        CHECK(smooth.duration <= rest.duration * (1.0 + 1e-9));
        worst = std::max(worst, smooth.duration / rest.duration);
        for (const Trajectory* tr : {&smooth, &rest}) {
            // Divided differences of the sampled joints (trajectory_checks.hpp): at most the
            // largest derivative, so these are checks of the limits on the samples.
            CHECK(vam::test::peak_divided_difference(*tr, 1, 1e-4) <= vmax);
            CHECK(vam::test::peak_divided_difference(*tr, 2, 1e-4) <= amax);
            CHECK(vam::test::peak_divided_difference(*tr, 3, 1e-4) <= jmax);
            vam::test::check_samples_valid(*tr, ModeEvaluator(r.settings.mechanism, r.settings.index, r.settings.thresholds));
            vam::test::check_rest(*tr, amax, false);
            // Rest only where reported: within h of a rest, a joint moves at most
            // jmax h^3 / 6, so a sample interval that holds an unreported stop moves every
            // joint by at most jmax h^3 / 3. Intervals within 0.05 s of a reported rest
            // are not judged (a jerk-limited start moves less than that there).
            const std::vector<double> rests = vam::test::rest_instants(*tr);
            int still = 0;
            for (std::size_t k = 1; k < tr->samples.size(); ++k) {
                const auto& p = tr->samples[k - 1];
                const auto& n = tr->samples[k];
                const bool near = std::any_of(rests.begin(), rests.end(), [&](double t) {
                    return t >= p.t - 0.05 - 1e-9 && t <= n.t + 0.05 + 1e-9;
                });
                const bool hold = std::any_of(tr->switches.begin(), tr->switches.end(), [&](const SwitchEvent& e) {
                    return p.t >= e.t_start - 1e-9 && n.t <= e.t_end + 1e-9;
                });
                if (near || hold || p.mode != n.mode) continue;
                double moved = 0.0;
                for (int i = 0; i < 3; ++i) moved = std::max(moved, std::abs(n.q[i] - p.q[i]));
                const double h = n.t - p.t;
                if (!(moved > jmax * h * h * h / 3.0)) ++still;
            }
            CHECK(still == 0);
        }
        for (const auto& s : smooth.stops) faster += s.reason == StopReason::Faster;
        ++queries;
    }
    CHECK(queries == 32);
    INFO("worst smoothed / rest-to-rest " << worst << ", corners where stopping was faster " << faster);
    CHECK(worst <= 1.0 + 1e-9);
}

}  // namespace test_trajectory_smooth
