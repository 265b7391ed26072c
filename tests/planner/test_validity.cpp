// The state validity checker and the motion validator against docs/conventions.md section 5.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <ompl/base/ScopedState.h>

#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace test_validity {

using namespace vam;
using namespace vam::planner;
namespace ob = ompl::base;

namespace {

struct Fixture {
    PlanningSettings settings;
    ob::SpaceInformationPtr si = make_space_information(settings);
    ModeEvaluator planning{settings.mechanism, settings.index, settings.planning_thresholds()};
    std::mt19937 rng{2024};

    Pose random_pose() {
        const Box2 b = settings.mechanism.reachable_box();
        std::uniform_real_distribution<double> ux(b.lo.x(), b.hi.x()), uy(b.lo.y(), b.hi.y()), up(-0.6, 0.6);
        return Pose{ux(rng), uy(rng), up(rng)};
    }
    // A pose valid in at least two modes; returns the first two.
    Pose pose_in_two_modes(ActuatingMode& a, ActuatingMode& b) {
        for (;;) {
            const Pose p = random_pose();
            const ModeSet s = planning.valid_modes(p);
            if (s.size() < 2) continue;
            int found = 0;
            for (ActuatingMode m : all_actuating_modes())
                if (s.contains(m)) (found++ == 0 ? a : b) = m;
            return p;
        }
    }
};

}  // namespace

TEST_CASE("the validity checker agrees with ModeEvaluator under the planning thresholds") {
    Fixture f;
    ob::ScopedState<> s(f.si);
    const auto* checker = f.si->getStateValidityChecker().get();
    int valid = 0;
    for (int i = 0; i < 2000; ++i) {
        const Pose p = f.random_pose();
        const ActuatingMode m = ActuatingMode::from_number(1 + i % 8);
        ModeStateSpace::set(s.get(), p, m);
        const bool expected = f.planning.is_valid(p, m);
        REQUIRE(checker->isValid(s.get()) == expected);
        // clearance is positive exactly on valid states (docs/conventions.md section 3, strict thresholds)
        REQUIRE((checker->clearance(s.get()) > 0.0) == expected);
        double dist = 0;
        REQUIRE(checker->isValid(s.get(), dist) == expected);
        REQUIRE(dist == checker->clearance(s.get()));
        valid += expected;
    }
    REQUIRE(valid > 100);   // the sample saw both outcomes
    REQUIRE(valid < 1900);
    // The margin is honoured: a pose valid under the exact thresholds but within the
    // margin is invalid while planning.
    ModeIndices edge;
    edge.inv_kappa = 0.152;
    edge.cos_psi = 0.9;
    REQUIRE(threshold_margin(edge, f.settings.thresholds) > 0.0);
    REQUIRE(threshold_margin(edge, f.settings.planning_thresholds()) < 0.0);
}

TEST_CASE("a mode change is valid only at a bit-identical pose valid in both modes") {
    Fixture f;
    ActuatingMode a, b;
    const Pose p = f.pose_in_two_modes(a, b);
    ob::ScopedState<> s1(f.si), s2(f.si), last(f.si);
    ModeStateSpace::set(s1.get(), p, a);
    ModeStateSpace::set(s2.get(), p, b);
    REQUIRE(f.si->checkMotion(s1.get(), s2.get()));
    std::pair<ob::State*, double> lv{last.get(), -1.0};
    REQUIRE(f.si->getMotionValidator()->checkMotion(s1.get(), s2.get(), lv));

    // Any pose change with the mode change is refused, however small.
    ModeStateSpace::set(s2.get(), Pose{std::nextafter(p.x, 100.0), p.y, p.phi}, b);
    REQUIRE_FALSE(f.si->checkMotion(s1.get(), s2.get()));
    REQUIRE_FALSE(f.si->getMotionValidator()->checkMotion(s1.get(), s2.get(), lv));
    REQUIRE(lv.second == 0.0);
    REQUIRE(ModeStateSpace::pose(last.get()).x == p.x);

    // A switch into a mode in which the pose is invalid is refused.
    for (ActuatingMode m : all_actuating_modes())
        if (!f.planning.is_valid(p, m)) {
            ModeStateSpace::set(s2.get(), p, m);
            REQUIRE_FALSE(f.si->checkMotion(s1.get(), s2.get()));
        }
}

TEST_CASE("lastValid reports the last valid sample of a motion that leaves the valid region") {
    Fixture f;
    ob::ScopedState<> s1(f.si), s2(f.si), last(f.si);
    const auto& mv = f.si->getMotionValidator();
    int checked = 0;
    for (int i = 0; i < 5000 && checked < 20; ++i) {
        const Pose a = f.random_pose(), b = f.random_pose();
        const ActuatingMode m = ActuatingMode::from_number(1 + i % 8);
        if (!f.planning.is_valid(a, m) || f.planning.is_valid(b, m)) continue;
        ++checked;
        ModeStateSpace::set(s1.get(), a, m);
        ModeStateSpace::set(s2.get(), b, m);
        std::pair<ob::State*, double> lv{last.get(), -1.0};
        REQUIRE_FALSE(mv->checkMotion(s1.get(), s2.get(), lv));
        REQUIRE_FALSE(mv->checkMotion(s1.get(), s2.get()));
        REQUIRE(lv.second >= 0.0);
        REQUIRE(lv.second < 1.0);
        REQUIRE(f.si->isValid(last.get()));
        REQUIRE(ModeStateSpace::mode(last.get()) == m);
        // The prefix up to the reported state is a valid motion.
        REQUIRE(mv->checkMotion(s1.get(), last.get()));
    }
    REQUIRE(checked == 20);
}

TEST_CASE("PlanningSettings::validate names the bad field") {
    PlanningSettings s;
    s.check_step = -1;
    try {
        make_space_information(s);
        FAIL("no exception");
    } catch (const vam::Error& e) {
        REQUIRE(e.field() == "settings.check_step");
    }
    s = PlanningSettings{};
    s.psi_margin_deg = 80;
    REQUIRE_THROWS_AS(s.validate(), vam::Error);
    s = PlanningSettings{};
    s.switch_cost = NAN;
    REQUIRE_THROWS_AS(s.validate(), vam::Error);
}

}  // namespace test_validity
