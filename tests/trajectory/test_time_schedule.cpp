// Mode choice by time: never slower than the given schedule, and equal to the best of an
// exhaustive search over every mode per motion on a small path.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

#include "sanitizers.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"
#include "vam/trajectory/time_schedule.hpp"

namespace test_time_schedule {

using namespace vam;

namespace {

Geometry torque_geometry() {
    Geometry g;
    DynamicsParameters d;
    d.length_unit_m = 0.05;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.distal.mass = {{0.2, 0.2, 0.2}};
    d.platform.mass = 0.5;
    d.rotor_inertia = {{4.5e-4, 4.5e-4, 4.5e-4}};
    d.gravity = Eigen::Vector2d(0.0, -9.81);
    d.max_torque = LegValues{{2.5, 2.5, 2.5}};
    g.dynamics = d;
    return g;
}

const Pose kA{4.6, 2.6, deg_to_rad(12.0)}, kB{5.2, 3.0, deg_to_rad(18.0)}, kC{5.5, 2.7, deg_to_rad(22.0)};

ModePath given_path() {
    const ActuatingMode m1 = ActuatingMode::from_number(1), m8 = ActuatingMode::from_number(8);
    const Pose mid{0.5 * (kA.x + kB.x), 0.5 * (kA.y + kB.y), 0.5 * (kA.phi + kB.phi)};
    return ModePath{{{kA, m1}, {mid, m1}, {kB, m1}, {kB, m8}, {kC, m8}}};
}

// Every assignment of one mode per motion, valid along it; runs of equal modes timed
// together (each distinct run once), one hold per change.
double exhaustive_best(const PlanningSettings& s, const std::vector<Pose>& poses, const TrajectoryOptions& o) {
    std::map<std::tuple<std::size_t, std::size_t, int>, double> timed;
    const ModeEvaluator ev = s.planning_evaluator();
    const double rho = s.mechanism.characteristic_length();
    const std::size_t k = poses.size() - 1;
    std::vector<ModeSet> along(k);
    for (std::size_t i = 0; i < k; ++i)
        along[i] = motion::motion_valid_modes(ev, poses[i], poses[i + 1], ModeSet::all(), rho, s.check_step);
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> mode(k, 1);
    for (long code = 0; code < std::lround(std::pow(8.0, double(k))); ++code) {
        long c = code;
        bool ok = true;
        for (std::size_t i = 0; i < k; ++i, c /= 8) {
            mode[i] = static_cast<int>(c % 8) + 1;
            ok = ok && along[i].contains(ActuatingMode::from_number(mode[i]));
        }
        if (!ok) continue;
        double total = 0.0;
        for (std::size_t j = 0; j < k && std::isfinite(total);) {
            std::size_t e = j;
            while (e + 1 < k && mode[e + 1] == mode[j]) ++e;
            const auto key = std::make_tuple(j, e + 1, mode[j]);
            if (timed.find(key) == timed.end()) {
                ModePath run;
                for (std::size_t p = j; p <= e + 1; ++p)
                    run.waypoints.push_back({poses[p], ActuatingMode::from_number(mode[j])});
                try {
                    timed[key] = time_parameterize(s, run, o).duration;
                } catch (const Error&) {
                    timed[key] = std::numeric_limits<double>::infinity();
                }
            }
            total += timed[key];
            if (j > 0) total += o.switch_duration_s;
            j = e + 1;
        }
        best = std::min(best, total);
    }
    return best;
}

}  // namespace

TEST_CASE("the time schedule equals an exhaustive search and is never slower than the given one",
          "[trajectory][schedule][sweep]") {
    for (const bool dynamics : {false, true}) {
        INFO("dynamics " << dynamics);
        PlanningSettings s;
        s.mechanism = dynamics ? Mechanism(torque_geometry()) : Mechanism();
        TrajectoryOptions o;
        o.switch_duration_s = 0.05;
        if (dynamics) {
            o.max_velocity_deg_s = 1e4;
            o.max_acceleration_deg_s2 = 1e6;
        }
        const ModePath given = given_path();
        const TimeSchedule t = schedule_by_time(s, given, o, std::nullopt, std::nullopt, 0.25);
        CHECK(t.duration <= t.given_duration);
        CHECK(t.duration == Approx(time_parameterize(s, t.path, o).duration).epsilon(1e-12));
        // The candidates: the given poses and the points between them, every 0.25 at most.
        const std::vector<Pose> poses = schedule_switch_poses(given, s.mechanism.characteristic_length(), 0.25);
        REQUIRE(poses.size() == static_cast<std::size_t>(t.candidate_poses));
        REQUIRE(poses.size() > 4);
        REQUIRE(poses.size() <= 8);  // 8^7 assignments at most
        const double best = exhaustive_best(s, poses, o);
        INFO("time schedule " << t.duration << " s, exhaustive " << best << " s, given " << t.given_duration << " s");
        CHECK(t.duration == Approx(best).epsilon(1e-9));
        CHECK(t.runs_timed > 0);
        // Switching only at the given poses: the exhaustive search over those alone, and
        // never faster than with the candidates between them.
        const TimeSchedule at_given = schedule_by_time(s, given, o);  // the default: the given poses only
        CHECK(at_given.candidate_poses == 4);
        CHECK(at_given.duration == Approx(exhaustive_best(s, {given.waypoints[0].pose, given.waypoints[1].pose, kB, kC}, o))
                                       .epsilon(1e-9));
        CHECK(t.duration <= at_given.duration * (1.0 + 1e-12));
        CHECK(at_given.duration <= at_given.given_duration);
    }
}

TEST_CASE("candidate switch poses cut each motion into equal pieces on its own line", "[trajectory][schedule]") {
    const ModePath given = given_path();
    const double rho = Mechanism().characteristic_length();
    for (const double spacing : {0.05, 0.1, 0.25, 1.0}) {
        INFO("spacing " << spacing);
        const std::vector<Pose> c = schedule_switch_poses(given, rho, spacing);
        // The given distinct poses, in order, bit for bit.
        const std::vector<Pose> own{given.waypoints[0].pose, given.waypoints[1].pose, kB, kC};
        std::size_t next = 0;
        for (const Pose& p : c)
            if (next < own.size() && p.x == own[next].x && p.y == own[next].y && p.phi == own[next].phi) ++next;
        CHECK(next == own.size());
        CHECK(c.front().x == kA.x);
        CHECK(c.back().x == kC.x);
        for (std::size_t k = 0; k + 1 < c.size(); ++k) {
            CHECK(pose_distance(c[k], c[k + 1], rho) <= spacing * (1.0 + 1e-12));
            CHECK(pose_distance(c[k], c[k + 1], rho) > 0.0);
        }
        // Between two given poses the pieces are equal and on the straight motion.
        for (std::size_t g = 0; g + 1 < own.size(); ++g) {
            const double whole = pose_distance(own[g], own[g + 1], rho);
            const int pieces = static_cast<int>(std::ceil(whole / spacing - 1e-12));
            std::size_t at = 0;
            while (!(c[at].x == own[g].x && c[at].y == own[g].y && c[at].phi == own[g].phi)) ++at;
            for (int k = 1; k < pieces; ++k) {
                const Pose& p = c[at + static_cast<std::size_t>(k)];
                CHECK(pose_distance(own[g], p, rho) == Approx(whole * k / pieces).epsilon(1e-9));
                CHECK(pose_distance(p, own[g + 1], rho) == Approx(whole * (pieces - k) / pieces).epsilon(1e-9));
            }
        }
    }
    CHECK(schedule_switch_poses(given, rho, 0.0).size() == 4);
    CHECK(schedule_switch_poses(given, rho, std::numeric_limits<double>::infinity()).size() == 4);
    CHECK_THROWS_AS(schedule_by_time(PlanningSettings{}, given, TrajectoryOptions{}, std::nullopt, std::nullopt, -1.0),
                    Error);
    CHECK_THROWS_AS(schedule_by_time(PlanningSettings{}, given, TrajectoryOptions{}, std::nullopt, std::nullopt,
                                     std::numeric_limits<double>::quiet_NaN()),
                    Error);
}

TEST_CASE("the time schedule keeps fixed first and last modes", "[trajectory][schedule]") {
    PlanningSettings s;
    const ModePath given = given_path();
    const ActuatingMode m1 = ActuatingMode::from_number(1), m8 = ActuatingMode::from_number(8);
    const TimeSchedule t = schedule_by_time(s, given, TrajectoryOptions{}, m1, m8);
    CHECK(t.path.waypoints.front().mode == m1);
    CHECK(t.path.waypoints.back().mode == m8);
    CHECK(t.duration <= t.given_duration);
    CHECK_THROWS_AS(schedule_by_time(s, ModePath{{given.waypoints[0]}}, TrajectoryOptions{}), Error);
}

TEST_CASE("a plan rescheduled by time passes the exact re-check and reports its own path",
          "[trajectory][schedule]") {
    PlanningSettings s;
    TrajectoryOptions o;
    o.switch_duration_s = 0.05;
    PlanResult result;
    result.status = PlanStatus::Solved;
    result.path = given_path();
    const TimeSchedule t = reschedule_by_time(s, o, std::nullopt, std::nullopt, result);
    CHECK(result.path.waypoints.size() == t.path.waypoints.size());
    const double rho = s.mechanism.characteristic_length();
    CHECK(result.switches == t.path.switches());
    CHECK(result.cost == Approx(t.path.cost(rho, s.switch_cost)));
    // The test's own re-check, and the extremes it reports, at the re-check step.
    const PathCheck check = verify_path(s.exact_evaluator(), result.path);
    REQUIRE(check.ok);
    CHECK(result.min_inv_kappa == check.min_inv_kappa);
    CHECK(result.max_psi_deg == check.max_psi_deg);
}

TEST_CASE("on a long path the time schedule times a bounded number of runs per candidate pose",
          "[trajectory][schedule]") {
    // Candidates every 0.03 along the given path: more than the 9 poses whose every
    // schedule the search compares, so runs span at most 8 motions and a mode may be
    // kept across a candidate (docs/dynamics.md). The search then times at most 8 runs
    // per mode and candidate, not one per pair of candidates.
    PlanningSettings s;
    TrajectoryOptions o;
    o.switch_duration_s = 0.05;
    const ModePath given = given_path();
    // Under the sanitizers every 0.07: still more candidates than the 9 of a window.
    const double spacing = test::kSanitized ? 0.07 : 0.03;
    const TimeSchedule t = schedule_by_time(s, given, o, std::nullopt, std::nullopt, spacing);
    const std::size_t n = static_cast<std::size_t>(t.candidate_poses);
    INFO(n << " candidate poses, " << t.runs_timed << " runs timed");
    REQUIRE(n >= (test::kSanitized ? 10u : 20u));
    CHECK(static_cast<std::size_t>(t.runs_timed) <= 8 * 8 * (n - 1));
    CHECK(t.duration <= t.given_duration);
    CHECK(t.duration == Approx(time_parameterize(s, t.path, o).duration).epsilon(1e-12));
    CHECK(verify_path(s.exact_evaluator(), t.path).ok);
    // Never slower than the schedule that may switch at the given poses only.
    CHECK(t.duration <= schedule_by_time(s, given, o).duration * (1.0 + 1e-12));
}

TEST_CASE("a path of more candidate poses than the time schedule takes is refused, naming the bound",
          "[trajectory][schedule]") {
    ModePath many;
    for (int k = 0; k <= 1000; ++k)
        many.waypoints.push_back({Pose{5.0 + 1e-4 * (k % 2), 2.9, deg_to_rad(12.0)}, ActuatingMode::from_number(1)});
    CHECK_THROWS_WITH(schedule_by_time(PlanningSettings{}, many, TrajectoryOptions{}),
                      Catch::Matchers::Contains("1001 candidate switch poses") &&
                          Catch::Matchers::Contains("at most 1000"));
}

}  // namespace test_time_schedule
