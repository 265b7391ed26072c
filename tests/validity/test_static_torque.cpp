// The static torque criterion of validity: with a torque limit and a static load
// (gravity or the wrench the platform delivers), a mode is valid only where its static
// torques J^T (grad V + w) lie strictly within the limit; every query of the evaluator
// agrees, and without a limit nothing changes.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "dynamics/dynamics_reference.hpp"
#include "test_support.hpp"
#include "vam/validity/batch.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace test_static_torque {

using namespace vam;

namespace {

Geometry loaded_geometry(std::optional<double> max_torque, Eigen::Vector2d gravity) {
    Geometry g;
    DynamicsParameters d;
    d.length_unit_m = 0.05;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.distal.mass = {{0.2, 0.2, 0.2}};
    d.platform.mass = 0.5;
    d.gravity = gravity;
    if (max_torque) d.max_torque = LegValues{{*max_torque, *max_torque, *max_torque}};
    g.dynamics = d;
    return g;
}

double max_abs(const Eigen::Vector3d& t) { return t.cwiseAbs().maxCoeff(); }

// The modes' valid bits by every query of the evaluator, checked against each other.
ModeSet valid_by_every_query(const ModeEvaluator& e, const Pose& pose) {
    PoseEvaluation all;
    e.evaluate(pose, all);
    REQUIRE(e.valid_modes(pose) == all.valid);
    REQUIRE(e.index_valid_modes(pose) == all.valid);  // no limits or scene here
    for (ActuatingMode mode : all_actuating_modes()) {
        INFO("mode " << mode.number());
        REQUIRE(e.is_valid(pose, mode) == all.valid.contains(mode));
        REQUIRE(e.index_valid(pose, mode) == all.valid.contains(mode));
        const ModeIndices one = e.evaluate(pose, mode);
        REQUIRE(one.valid == all.valid.contains(mode));
        REQUIRE(one.static_torque_ratio == all.modes[mode.number() - 1].static_torque_ratio);
    }
    return all.valid;
}

}  // namespace

TEST_CASE("static torques beyond the limit make a pose invalid in that mode", "[dynamics][static_torque]") {
    const Eigen::Vector2d gravity(0.0, -9.81);
    const Mechanism unlimited(loaded_geometry(std::nullopt, gravity));
    const ModeEvaluator free_evaluator(unlimited);
    const DynamicsModel model(unlimited);
    DynamicsData data;
    int checked = 0;
    for (const Pose& pose : test::interior_poses(unlimited, 20, 31)) {
        const ModeSet free_valid = valid_by_every_query(free_evaluator, pose);
        for (ActuatingMode mode : all_actuating_modes()) {
            if (!free_valid.contains(mode)) continue;
            const ModeTorques t = static_torques(model, data, pose, mode, Eigen::Vector3d::Zero());
            REQUIRE(t.valid());
            const double peak = max_abs(t.torque);
            REQUIRE(peak > 0.0);
            INFO("pose " << pose.x << ", " << pose.y << ", " << pose.phi << " mode " << mode.number() << " peak " << peak);
            // A limit below the peak: invalid in this mode; above it: valid as without a limit.
            const ModeEvaluator tight(Mechanism(loaded_geometry(0.9 * peak, gravity)));
            const ModeEvaluator loose(Mechanism(loaded_geometry(1.1 * peak, gravity)));
            REQUIRE_FALSE(valid_by_every_query(tight, pose).contains(mode));
            REQUIRE(valid_by_every_query(loose, pose).contains(mode));
            ++checked;
        }
    }
    REQUIRE(checked > 20);
}

TEST_CASE("the static torque ratio equals static_torques() over the limit", "[dynamics][static_torque]") {
    const double limit = 0.8;
    const Eigen::Vector3d wrench(1.5, -2.0, 0.05);
    const Mechanism m(loaded_geometry(limit, Eigen::Vector2d(3.0, -9.81)));
    const ModeEvaluator e(m, {}, {}, nullptr, wrench);
    REQUIRE(e.torque_limit() != nullptr);
    REQUIRE(e.torque_limit()->loaded());
    const DynamicsModel model(m);
    DynamicsData data;
    PoseEvaluation all;
    int exceeded = 0, within = 0;
    for (const Pose& pose : test::interior_poses(m, 30, 32)) {
        e.evaluate(pose, all);
        for (ActuatingMode mode : all_actuating_modes()) {
            const ModeTorques t = static_torques(model, data, pose, mode, wrench);
            const double ratio = all.modes[mode.number() - 1].static_torque_ratio;
            if (!t.valid()) {
                REQUIRE(std::isinf(ratio));
                REQUIRE_FALSE(all.valid.contains(mode));
                continue;
            }
            REQUIRE(ratio == Approx(max_abs(t.torque) / limit).epsilon(1e-12));
            if (ratio >= 1.0) {
                REQUIRE_FALSE(all.valid.contains(mode));
                ++exceeded;
            } else {
                ++within;
            }
        }
    }
    REQUIRE(exceeded > 0);
    REQUIRE(within > 0);
}

TEST_CASE("a wrench alone loads the criterion, and no load or no limit changes nothing", "[dynamics][static_torque]") {
    const Mechanism plain;  // no dynamics object
    const Mechanism unloaded(loaded_geometry(1e-6, Eigen::Vector2d::Zero()));  // a limit, no gravity
    const ModeEvaluator reference(plain);
    const ModeEvaluator no_load(unloaded);
    REQUIRE(reference.torque_limit() == nullptr);
    REQUIRE(no_load.torque_limit() != nullptr);
    REQUIRE_FALSE(no_load.torque_limit()->loaded());
    // A wrench on the massless paper mechanism with a limit: static torques = J^T w.
    Geometry limited;
    limited.dynamics = DynamicsParameters{};
    limited.dynamics->max_torque = LegValues{{1.0, 1.0, 1.0}};
    const ModeEvaluator pushed(Mechanism(limited), {}, {}, nullptr, Eigen::Vector3d(40.0, 0.0, 0.0));
    REQUIRE(pushed.torque_limit()->loaded());
    PoseEvaluation a, b;
    int removed = 0;
    for (const Pose& pose : test::interior_poses(plain, 40, 33)) {
        reference.evaluate(pose, a);
        no_load.evaluate(pose, b);
        REQUIRE(a.valid == b.valid);
        for (int n = 0; n < 8; ++n) {
            REQUIRE(a.modes[n].inv_kappa == b.modes[n].inv_kappa);
            REQUIRE(a.modes[n].cos_psi == b.modes[n].cos_psi);
            REQUIRE(a.modes[n].static_torque_ratio == 0.0);
            if (std::isfinite(b.modes[n].static_torque_ratio)) REQUIRE(b.modes[n].static_torque_ratio == 0.0);
        }
        const ModeSet with_wrench = valid_by_every_query(pushed, pose);
        REQUIRE((with_wrench & a.valid) == with_wrench);  // only ever removes modes
        removed += a.valid.size() - with_wrench.size();
    }
    REQUIRE(removed > 0);
}

TEST_CASE("a non-finite static wrench is invalid input naming it", "[dynamics][static_torque]") {
    const Mechanism m(loaded_geometry(1.0, Eigen::Vector2d(0.0, -9.81)));
    REQUIRE_THROWS_AS((void)ModeEvaluator(m, {}, {}, nullptr, Eigen::Vector3d(0.0, NAN, 0.0)), Error);
    try {
        const ModeEvaluator e(m, {}, {}, nullptr, Eigen::Vector3d(0.0, INFINITY, 0.0));
        FAIL("accepted an infinite wrench");
    } catch (const Error& e) {
        REQUIRE(e.field() == "payload[1]");
    }
}

TEST_CASE("the batch evaluator applies the static torque criterion as ModeEvaluator does", "[dynamics][static_torque]") {
    const Mechanism m(loaded_geometry(0.8, Eigen::Vector2d(0.0, -9.81)));
    const BatchEvaluator batch(m);
    const auto poses = test::interior_poses(m, 60, 34);
    PoseBatch b;
    for (const Pose& p : poses) {
        b.x.push_back(p.x);
        b.y.push_back(p.y);
        b.phi.push_back(p.phi);
    }
    BatchEvaluation out;
    batch.evaluate(b, out, kBatchValid);
    int removed = 0;
    const ModeEvaluator plain(Mechanism(loaded_geometry(std::nullopt, Eigen::Vector2d(0.0, -9.81))));
    for (std::size_t i = 0; i < poses.size(); ++i) {
        REQUIRE(out.valid[i] == batch.scalar().valid_modes(poses[i]));
        removed += plain.valid_modes(poses[i]).size() - out.valid[i].size();
    }
    REQUIRE(removed > 0);
}

TEST_CASE("a torque bound below 1 tightens the static torque criterion by exactly that ratio", "[dynamics][static_torque]") {
    const Mechanism m(loaded_geometry(1.0, Eigen::Vector2d(0.0, -9.81)));
    const ModeEvaluator exact(m, {}, {}, nullptr, Eigen::Vector3d::Zero());
    const ModeEvaluator tight(m, {}, {}, nullptr, Eigen::Vector3d::Zero(), 0.9);
    int between = 0;  // pose-modes valid at the limit but not within 0.9 of it
    for (const Pose& pose : test::random_reachable_poses(m, 400, 17)) {
        PoseEvaluation e, t;
        exact.evaluate(pose, e);
        tight.evaluate(pose, t);
        REQUIRE(valid_by_every_query(tight, pose) == t.valid);
        for (ActuatingMode mode : all_actuating_modes()) {
            const ModeIndices& a = e.modes[mode.number() - 1];
            const ModeIndices& b = t.modes[mode.number() - 1];
            INFO("mode " << mode.number());
            // The ratio reported is the same; only the bound it is held to differs.
            REQUIRE(b.static_torque_ratio == a.static_torque_ratio);
            REQUIRE(t.valid.contains(mode) == (e.valid.contains(mode) && a.static_torque_ratio < 0.9));
            if (e.valid.contains(mode) && !t.valid.contains(mode)) ++between;
        }
    }
    CHECK(between > 0);  // the sample reaches the band the bound removes
    for (const double bad : {0.0, -0.5, 1.5, std::nan("")}) {
        REQUIRE_THROWS_AS(ModeEvaluator(m, {}, {}, nullptr, Eigen::Vector3d::Zero(), bad), Error);
    }
}

}  // namespace test_static_torque
