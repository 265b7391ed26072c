// The payload capacity (vam/dynamics/payload_capacity.hpp) against an independent
// model: the same geometry with the capacity added to the platform's own mass (at P).
// At the capacity the worst actuator sits on its limit; a little more exceeds it.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/validity/payload_map.hpp"

namespace test_payload_capacity {

using namespace vam;

namespace {

Geometry upright(double platform_mass, std::optional<double> max_torque = 3.0, Eigen::Vector2d g = {0.0, -9.81}) {
    Geometry geometry;
    DynamicsParameters d;
    d.length_unit_m = 0.05;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.distal.mass = {{0.2, 0.2, 0.2}};
    d.platform.mass = platform_mass;
    d.gravity = g;
    if (max_torque) d.max_torque = LegValues{{*max_torque, 0.8 * *max_torque, 1.2 * *max_torque}};
    geometry.dynamics = d;
    return geometry;
}

// max_i |tau_i| / limit_i of `mode` at `pose` with the platform's mass `mass`: the model
// of the geometry itself, no wrench.
double worst_ratio(double mass, const Pose& pose, ActuatingMode mode) {
    const Mechanism m(upright(mass));
    const DynamicsModel model(m);
    DynamicsData data;
    const ModeTorques t = static_torques(model, data, pose, mode, Eigen::Vector3d::Zero());
    REQUIRE(t.valid());
    const LegValues& limit = *m.geometry().dynamics->max_torque;
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(t.torque[i]) / limit[i]);
    return worst;
}

}  // namespace

TEST_CASE("the payload capacity puts the worst actuator on its limit", "[dynamics][payload]") {
    const double platform = 0.5;
    const Mechanism mechanism(upright(platform));
    const auto capacity = PayloadCapacity::of(mechanism);
    REQUIRE(capacity);
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> ux(-2.0, 12.0), uy(-2.0, 10.0), uphi(-0.6, 0.6);
    int checked = 0, zero = 0;
    for (int trial = 0; trial < 400 && checked < 150; ++trial) {
        const Pose pose{ux(rng), uy(rng), uphi(rng)};
        const auto kg = capacity->kg(pose);
        for (ActuatingMode mode : all_actuating_modes()) {
            const auto& c = kg[static_cast<std::size_t>(mode.number() - 1)];
            if (!c) continue;
            INFO("pose (" << pose.x << ", " << pose.y << ", " << pose.phi << "), mode " << mode.number() << ", " << *c << " kg");
            REQUIRE(*c >= 0.0);
            if (!std::isfinite(*c)) continue;
            if (*c == 0.0) {
                CHECK(worst_ratio(platform, pose, mode) > 1.0 - 1e-9);  // the mechanism alone exceeds it
                ++zero;
                continue;
            }
            CHECK(worst_ratio(platform + *c, pose, mode) == Approx(1.0).epsilon(1e-6));
            CHECK(worst_ratio(platform + 0.99 * *c, pose, mode) < 1.0);
            CHECK(worst_ratio(platform + 1.01 * *c, pose, mode) > 1.0);
            ++checked;
        }
    }
    CHECK(checked >= 100);
}

TEST_CASE("largest_payload solves each actuator's interval", "[dynamics][payload]") {
    const std::array<double, 3> limit{{3.0, 2.0, 1.0}};
    CHECK(largest_payload({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, limit) == Approx(3.0));
    CHECK(largest_payload({1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, limit) == Approx(4.0));  // from +1 down to -3
    CHECK(largest_payload({0.0, 0.5, 0.0}, {0.0, 0.5, 0.25}, limit) == Approx(3.0));  // leg 2 binds first
    CHECK(largest_payload({0.0, 2.5, 0.0}, {1.0, 0.0, 0.0}, limit) == 0.0);           // already beyond
    CHECK(std::isinf(largest_payload({0.5, 0.5, 0.5}, {0.0, 0.0, 0.0}, limit)));
}

TEST_CASE("no payload capacity without a torque limit or gravity", "[dynamics][payload]") {
    CHECK_FALSE(PayloadCapacity::of(Mechanism(upright(0.5, std::nullopt))));
    CHECK_FALSE(PayloadCapacity::of(Mechanism(upright(0.5, 3.0, {0.0, 0.0}))));
    CHECK_FALSE(PayloadCapacity::of(Mechanism()));
    CHECK_THROWS_AS(PayloadCapacity::of(Mechanism(upright(0.5)), Eigen::Vector3d(0.0, NAN, 0.0)), vam::Error);
}

TEST_CASE("the payload map takes the best valid mode for the VAM", "[dynamics][payload]") {
    const Mechanism mechanism(upright(0.5));
    const auto capacity = PayloadCapacity::of(mechanism);
    REQUIRE(capacity);
    const ModeEvaluator kinematic(without_torque_limit(mechanism));
    CHECK(kinematic.torque_limit() == nullptr);
    const PayloadMap map = payload_map(*capacity, kinematic, 0.2, 40);
    long valid = 0;
    for (int iy = 0; iy < map.grid.ny; ++iy) {
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            const std::size_t i = map.grid.index(ix, iy);
            const Vec2 p = map.grid.node(ix, iy);
            const Pose pose{p.x(), p.y(), 0.2};
            const ModeSet modes = kinematic.valid_modes(pose);
            const auto kg = capacity->kg(pose);
            double best = -1.0;
            for (ActuatingMode mode : all_actuating_modes()) {
                const std::size_t k = static_cast<std::size_t>(mode.number() - 1);
                if (!modes.contains(mode) || !kg[k]) {
                    CHECK(std::isinf(map.kg[k][i]));
                    continue;
                }
                const double v = std::isfinite(*kg[k]) ? *kg[k] : std::numeric_limits<double>::max();
                CHECK(map.kg[k][i] == v);
                best = std::max(best, v);
            }
            if (best < 0.0) {
                CHECK(std::isinf(map.kg[8][i]));
                CHECK(map.best[i] == 0);
            } else {
                ++valid;
                CHECK(map.kg[8][i] == best);
                CHECK(map.kg[static_cast<std::size_t>(map.best[i] - 1)][i] == best);
            }
        }
    }
    CHECK(valid > 100);
}

}  // namespace test_payload_capacity
