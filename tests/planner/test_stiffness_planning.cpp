// Planning with stiffness (docs/elastostatics.md, "Planning with stiffness"):
// - every path planned under a deflection bound, sampled densely and independently of
//   the planner, stays within the bound (DeflectionLimit::translations in its mode);
// - a pose path that the bound makes impossible is no path, with the deflection named;
// - the stiffness schedule's peak is the smallest over every mode sequence (brute force
//   over the sequences of a short path, each motion checked by the OMPL validator), with
//   the fewest switches among those of that peak; and never above the default schedule's.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>

#include "vam/elastostatics/deflection_limit.hpp"
#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/schedule.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace test_stiffness_planning {

using namespace vam;
using namespace vam::planner;
namespace ob = ompl::base;

namespace {

const Eigen::Vector3d kWrench(0.0, -20.0, 0.0);

PlanningSettings stiff_settings() {
    PlanningSettings s;
    s.mechanism =
        Mechanism(Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json"));
    s.process_wrench = kWrench;
    return s;
}

Pose deg_pose(double x, double y, double phi_deg) { return Pose{x, y, deg_to_rad(phi_deg)}; }

// The largest |(dx, dy)| (metres) of a mode path sampled every `step` in the path metric
// by plain interpolation between its waypoints; each waypoint in both modes at a switch.
double dense_peak_m(const PlanningSettings& s, const ModePath& path, double step) {
    const DeflectionLimit limit(ElastostaticModel(s.mechanism), *s.process_wrench, 1.0);
    const double rho = s.mechanism.characteristic_length();
    double peak = 0.0;
    const auto at = [&](const Pose& p, ActuatingMode m) {
        peak = std::max(peak, limit.translations(p)[static_cast<std::size_t>(m.number() - 1)]);
    };
    const auto& w = path.waypoints;
    for (std::size_t k = 0; k < w.size(); ++k) {
        at(w[k].pose, w[k].mode);
        if (k + 1 == w.size() || w[k].mode != w[k + 1].mode) continue;
        const int n = std::max(1, static_cast<int>(std::ceil(pose_distance(w[k].pose, w[k + 1].pose, rho) / step)));
        for (int j = 1; j < n; ++j) at(interpolate(w[k].pose, w[k + 1].pose, static_cast<double>(j) / n), w[k].mode);
    }
    return peak;
}

// The peak (metres) of one mode per motion over the scheduler's samples (every pose, each
// motion at check_step), the peak being the criterion's definition; the minimisation
// below is brute force.
struct BruteForce {
    double peak = std::numeric_limits<double>::infinity();
    int switches = -1;
};
BruteForce brute_force(const PlanningSettings& s, const std::vector<Pose>& poses) {
    const auto si = make_space_information(s);
    const DeflectionLimit limit(ElastostaticModel(s.mechanism), *s.process_wrench, 1.0);
    const double rho = s.mechanism.characteristic_length();
    const std::size_t n = poses.size() - 1;
    std::vector<std::array<double, 8>> weight(n);  // +inf: the motion is invalid in the mode
    ob::ScopedState<> a(si), b(si);
    for (std::size_t i = 0; i < n; ++i) {
        std::array<double, 8> peak{};
        const int steps = motion::segment_count(pose_distance(poses[i], poses[i + 1], rho), s.check_step);
        for (int j = 0; j <= steps; ++j) {
            const std::array<double, 8> t = limit.translations(motion::motion_sample(poses[i], poses[i + 1], j, steps));
            for (int m = 0; m < 8; ++m) peak[m] = std::max(peak[m], t[m]);
        }
        for (ActuatingMode m : all_actuating_modes()) {
            ModeStateSpace::set(a.get(), poses[i], m);
            ModeStateSpace::set(b.get(), poses[i + 1], m);
            const bool ok = si->isValid(a.get()) && si->isValid(b.get()) && si->checkMotion(a.get(), b.get());
            weight[i][m.number() - 1] = ok ? peak[m.number() - 1] : std::numeric_limits<double>::infinity();
        }
    }
    BruteForce best;
    std::vector<int> seq(n);
    std::function<void(std::size_t, double, int)> rec = [&](std::size_t i, double peak, int switches) {
        if (i == n) {
            if (peak < best.peak || (peak == best.peak && switches < best.switches)) best = {peak, switches};
            return;
        }
        for (int m = 0; m < 8; ++m) {
            if (!std::isfinite(weight[i][m])) continue;
            seq[i] = m;
            rec(i + 1, std::max(peak, weight[i][m]), switches + (i > 0 && seq[i - 1] != m ? 1 : 0));
        }
    };
    rec(0, 0.0, 0);
    return best;
}

}  // namespace

TEST_CASE("every path planned under a deflection bound stays within it when sampled densely",
          "[planner][stiffness]") {
    int solved = 0;
    for (const double bound : {0.009, 0.006, 0.004}) {
        for (const std::uint32_t seed : {1u, 2u}) {
            PlanRequest r;
            r.settings = stiff_settings();
            r.settings.max_deflection = bound;
            r.start = deg_pose(4.2, 0.25, 10.0);
            r.goal = deg_pose(7.65, 3.6, 10.0);
            r.iterations = 3000;
            r.seed = seed;
            const PlanResult result = plan(r);
            INFO("bound " << bound << " seed " << seed << ": " << result.reason);
            if (result.status != PlanStatus::Solved) continue;
            ++solved;
            const double unit = ElastostaticModel(r.settings.mechanism).length_unit();
            const double peak = dense_peak_m(r.settings, result.path, 2e-4);
            CHECK(peak <= bound * unit);
            // The bound binds: the default straight path in mode 8 reaches 0.0093.
            if (bound < 0.009) CHECK(result.path.waypoints.size() > 2);
        }
    }
    CHECK(solved >= 4);
}

TEST_CASE("a pose path that the deflection bound makes impossible is no path naming the deflection",
          "[planner][stiffness]") {
    PlanRequest r;
    r.settings = stiff_settings();
    r.set_along({deg_pose(4.2, 0.25, 10.0), deg_pose(5.925, 1.925, 10.0), deg_pose(7.65, 3.6, 10.0)});
    const PlanResult without = plan(r);
    REQUIRE(without.status == PlanStatus::Solved);
    r.settings.max_deflection = 0.004;  // 0.2 mm: more than the stiffest mode gives midway
    const PlanResult with = plan(r);
    CHECK(with.status != PlanStatus::Solved);
    CHECK_THAT(with.reason, Catch::Contains("deflection under the process wrench"));
}

TEST_CASE("the stiffness schedule has the smallest peak over every mode sequence then the fewest switches",
          "[planner][stiffness][schedule]") {
    const PlanningSettings s = stiff_settings();
    const ModeEvaluator ev = s.planning_evaluator();
    const double unit = ElastostaticModel(s.mechanism).length_unit();
    const Box2 box = s.mechanism.reachable_box();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()),
        uphi(-0.5, 0.5), turn(-kPi, kPi);
    int compared = 0, switched = 0;
    for (int attempt = 0; attempt < 400 && compared < 25; ++attempt) {
        // Five poses on a straight line of length about 1.2 in the metric, every pose valid.
        const Pose a{ux(rng), uy(rng), uphi(rng)};
        const double heading = turn(rng);
        const Pose b{a.x + 1.2 * std::cos(heading), a.y + 1.2 * std::sin(heading), a.phi + uphi(rng) * 0.5};
        std::vector<Pose> poses;
        for (int i = 0; i <= 4; ++i) poses.push_back(interpolate(a, b, i / 4.0));
        if (std::any_of(poses.begin(), poses.end(), [&](const Pose& p) { return ev.valid_modes(p).empty(); })) continue;
        ScheduleOptions o;
        o.criterion = ScheduleCriterion::Stiffness;
        const ScheduleResult by_stiffness = schedule_modes(s, poses, o);
        const BruteForce best = brute_force(s, poses);
        INFO("attempt " << attempt);
        REQUIRE(by_stiffness.ok == std::isfinite(best.peak));
        if (!by_stiffness.ok) continue;
        ++compared;
        CHECK(by_stiffness.peak_deflection * unit == Approx(best.peak).epsilon(1e-12));
        CHECK(by_stiffness.path.switches() == best.switches);
        // The emitted path weighs what the schedule says, by the library's own measure.
        CHECK(schedule_peak_deflection(s, by_stiffness.path) == Approx(by_stiffness.peak_deflection).epsilon(1e-12));
        // Never above the fewest-switches schedule's peak.
        const ScheduleResult by_switches = schedule_modes(s, poses, ScheduleOptions{});
        REQUIRE(by_switches.ok);
        CHECK(by_stiffness.peak_deflection <= schedule_peak_deflection(s, by_switches.path));
        CHECK(by_switches.path.switches() <= by_stiffness.path.switches());
        if (by_stiffness.path.switches() > 0) ++switched;
    }
    CHECK(compared >= 10);
    CHECK(switched >= 1);  // some of the cases need a switch for the smallest peak
}

TEST_CASE("rescheduling a plan by stiffness keeps its poses and lowers no index below the thresholds",
          "[planner][stiffness][schedule]") {
    PlanRequest r;
    r.settings = stiff_settings();
    r.start = deg_pose(4.2, 0.25, 10.0);
    r.goal = deg_pose(7.65, 3.6, 10.0);
    r.iterations = 2000;
    PlanResult result = plan(r);
    REQUIRE(result.status == PlanStatus::Solved);
    const ModePath given = result.path;
    const StiffnessSchedule s = reschedule_by_stiffness(r.settings, std::nullopt, std::nullopt, result);
    REQUIRE(s.ok);
    CHECK(s.peak_deflection <= s.given_peak_deflection);
    CHECK(s.peak_deflection == Approx(schedule_peak_deflection(r.settings, result.path)).epsilon(1e-12));
    // Every rescheduled pose lies on the given path's polyline.
    const double rho = r.settings.mechanism.characteristic_length();
    for (const Waypoint& w : result.path.waypoints) {
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < given.waypoints.size(); ++k) {
            const Pose& p = given.waypoints[k].pose;
            const Pose& q = given.waypoints[k + 1].pose;
            const double d = pose_distance(p, q, rho);
            nearest = std::min(nearest, pose_distance(p, w.pose, rho) + pose_distance(w.pose, q, rho) - d);
        }
        CHECK(nearest < 1e-9);
    }
    // Without a process wrench the schedule is refused, naming it.
    PlanningSettings plain = r.settings;
    plain.process_wrench.reset();
    REQUIRE_THROWS_WITH(reschedule_by_stiffness(plain, std::nullopt, std::nullopt, result),
                        Catch::Contains("process_wrench"));
}

}  // namespace test_stiffness_planning
