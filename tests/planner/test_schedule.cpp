// Mode scheduling along a pose path: the fewest switches, compared with brute force
// over every mode sequence on short paths; failures name the pose or the motion.

#include <catch2/catch.hpp>

#include <functional>
#include <array>
#include <random>

#include <ompl/base/ScopedState.h>

#include "vam/base/error.hpp"
#include "vam/path/schedule.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace test_schedule {

using namespace vam;
using namespace vam::planner;
namespace ob = ompl::base;

namespace {

// Fewest switches over all assignments of one mode per motion, each motion checked
// by the OMPL motion validator; -1 when no assignment works.
int brute_force_switches(const ob::SpaceInformationPtr& si, const std::vector<Pose>& poses) {
    const std::size_t n = poses.size() - 1;
    std::vector<std::array<bool, 8>> ok(n);
    ob::ScopedState<> a(si), b(si);
    for (std::size_t i = 0; i < n; ++i)
        for (ActuatingMode m : all_actuating_modes()) {
            ModeStateSpace::set(a.get(), poses[i], m);
            ModeStateSpace::set(b.get(), poses[i + 1], m);
            ok[i][m.number() - 1] = si->isValid(a.get()) && si->isValid(b.get()) && si->checkMotion(a.get(), b.get());
        }
    int best = -1;
    std::vector<int> seq(n);
    std::function<void(std::size_t, int)> rec = [&](std::size_t i, int switches) {
        if (best >= 0 && switches >= best) return;
        if (i == n) {
            best = switches;
            return;
        }
        for (int m = 0; m < 8; ++m)
            if (ok[i][m]) {
                seq[i] = m;
                rec(i + 1, switches + (i > 0 && seq[i - 1] != m));
            }
    };
    rec(0, 0);
    return best;
}

}  // namespace

TEST_CASE("schedule_modes finds the fewest switches along a straight pose path (brute force)") {
    const PlanningSettings settings;
    const auto si = make_space_information(settings);
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> ux(2.5, 7.5), uy(1.0, 6.0), up(-0.6, 0.6);
    int with_switch = 0, solved = 0, unsolvable = 0;
    for (int trial = 0; trial < 300 && with_switch < 6; ++trial) {
        const Pose a{ux(rng), uy(rng), up(rng)}, b{ux(rng), uy(rng), up(rng)};
        std::vector<Pose> poses;
        for (int k = 0; k <= 5; ++k) poses.push_back(interpolate(a, b, k / 5.0));
        const int best = brute_force_switches(si, poses);
        const ScheduleResult r = schedule_modes(settings, poses);
        REQUIRE(r.ok == (best >= 0));
        if (!r.ok) {
            ++unsolvable;
            REQUIRE(!r.failure.reason.empty());
            REQUIRE((r.failure.pose_index >= 0 || r.failure.segment >= 0));
            continue;
        }
        ++solved;
        REQUIRE(r.path.switches() == best);
        with_switch += best > 0;
        // The given poses appear in order, a switch duplicates its pose.
        REQUIRE(r.path.waypoints.size() == poses.size() + static_cast<std::size_t>(best));
        REQUIRE(r.path.waypoints.front().pose.x == poses.front().x);
        REQUIRE(r.path.waypoints.back().pose.x == poses.back().x);
    }
    INFO("solved " << solved << ", unsolvable " << unsolvable);
    REQUIRE(with_switch >= 1);
    REQUIRE(unsolvable >= 1);
}

TEST_CASE("schedule_modes names the pose no mode can serve") {
    const PlanningSettings settings;
    const std::vector<Pose> poses{{5.0, 2.9, 0.0}, {50.0, 2.9, 0.0}, {5.2, 2.9, 0.0}};
    const ScheduleResult r = schedule_modes(settings, poses);
    REQUIRE_FALSE(r.ok);
    REQUIRE(r.failure.pose_index == 1);
    REQUIRE(r.failure.reason.find("reachable") != std::string::npos);
    REQUIRE_THROWS_AS(schedule_modes(settings, {Pose{5, 3, 0}}), vam::Error);
}

}  // namespace test_schedule
