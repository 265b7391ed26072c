// The single-mode dynamics the duration objective's exact timings use under a torque
// limit (mode_inverse_dynamics, mode_static_torques: the torque constraint and the
// sampled torque checks solve only the curve's mode): the same numbers, bit for bit, as
// inverse_dynamics and static_torques give that mode, at poses and rates drawn over the
// upright table-top's workspace, in every mode; and the torque coefficients they give
// (tau = a sddot + b sdot^2 + c) reproduce inverse_dynamics at other rates.

#include <catch2/catch.hpp>

#include <random>

#include "duration_fixtures.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/trajectory/smooth_path.hpp"
#include "vam/trajectory/torque_constraint.hpp"

namespace test_duration_exact_timing {

using namespace vam;

namespace {

// The ends of the demonstration query on the upright table-top (benchmarks/queries/dynamic_queries.csv).
const Pose kStart{4.2, 0.25, deg_to_rad(10.0)}, kGoal{7.65, 3.6, deg_to_rad(10.0)};

Pose shifted(const Pose& p, double dx, double dy, double dphi) { return {p.x + dx, p.y + dy, p.phi + dphi}; }

}  // namespace

TEST_CASE("one mode's torques at a kept state are inverse_dynamics' own", "[duration][dynamics]") {
    const Mechanism m = test::example_table("tabletop_upright.json");
    REQUIRE(m.geometry().dynamics);
    const DynamicsModel model(m);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const Eigen::Vector3d wrench(0.3, -0.2, 0.05);
    int compared = 0, singular = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // Around the segment between the demonstration query's ends.
        const Pose pose = shifted(interpolate(kStart, kGoal, 0.5 + 0.5 * unit(rng)), unit(rng), unit(rng), 0.5 * unit(rng));
        Posture posture;
        if (!inverse_kinematics(m, pose, posture)) continue;
        const Eigen::Vector3d twist(unit(rng), unit(rng), 3.0 * unit(rng));
        const Eigen::Vector3d accel(5.0 * unit(rng), 5.0 * unit(rng), 20.0 * unit(rng));
        DynamicsData all;
        const std::array<ModeTorques, 8> full = inverse_dynamics(model, all, pose, twist, accel, wrench);
        DynamicsData kept;
        if (compute_dynamics_state(model, kept, pose, twist) != DynamicsStatus::Ok) continue;
        for (const ActuatingMode& mode : all_actuating_modes()) {
            const ModeTorques& want = full[mode.number() - 1];
            const ModeTorques got = mode_inverse_dynamics(model, kept, mode, accel, wrench);
            REQUIRE(got.status == want.status);
            // Bit for bit: the same arithmetic on the same state.
            REQUIRE(got.torque[0] == want.torque[0]);
            REQUIRE(got.torque[1] == want.torque[1]);
            REQUIRE(got.torque[2] == want.torque[2]);
            DynamicsData rest;
            const ModeTorques stat = static_torques(model, rest, pose, mode, wrench);
            const ModeTorques stat_kept = mode_static_torques(model, kept, mode, wrench);  // at a moving state
            REQUIRE(stat_kept.status == stat.status);
            REQUIRE(stat_kept.torque[0] == stat.torque[0]);
            REQUIRE(stat_kept.torque[1] == stat.torque[1]);
            REQUIRE(stat_kept.torque[2] == stat.torque[2]);
            if (want.valid()) ++compared;
            else ++singular;
        }
    }
    CHECK(compared > 500);
    INFO("singular " << singular);
}

TEST_CASE("the torque coefficients reproduce inverse_dynamics along a curve", "[duration][dynamics]") {
    const Mechanism m = test::example_table("tabletop_upright.json");
    const auto model = std::make_shared<const DynamicsModel>(m);
    const Eigen::Vector3d wrench = Eigen::Vector3d::Zero();
    const Pose a = kStart, b = shifted(interpolate(kStart, kGoal, 0.5), 0.2, -0.3, 0.2);
    Posture pa, pb;
    REQUIRE(inverse_kinematics(m, a, pa));
    REQUIRE(inverse_kinematics(m, b, pb));
    int compared = 0;
    for (const ActuatingMode& mode : all_actuating_modes()) {
        // One straight piece in the metric u = (x, y, rho phi).
        const double rho = m.characteristic_length();
        SmoothCurve::Piece line;
        line.b[0] = Eigen::Vector3d(a.x, a.y, rho * a.phi);
        line.b[1] = Eigen::Vector3d(b.x, b.y, rho * b.phi);
        line.len = (line.b[1] - line.b[0]).norm();
        const SmoothCurve curve(mode, a, b, {line}, rho);
        for (int k = 0; k <= 10; ++k) {
            const double s = curve.length() * k / 10.0;
            TorqueCoefficients c;
            try {
                c = torque_coefficients(*model, curve, s, wrench);
            } catch (const Error&) {
                continue;  // no torques in this mode here
            }
            const Pose pose = curve.pose(s);
            Eigen::Vector3d d1, d2;
            curve.derivatives(s, d1, d2);
            const Eigen::Vector3d si(model->length_unit(), model->length_unit(), 1.0);
            for (const double sdot : {0.3, 1.7}) {
                for (const double sddot : {-2.0, 0.5}) {
                    DynamicsData data;
                    const ModeTorques& t = inverse_dynamics(*model, data, pose, (d1 * sdot).cwiseProduct(si),
                                                            (d2 * (sdot * sdot) + d1 * sddot).cwiseProduct(si),
                                                            wrench)[mode.number() - 1];
                    REQUIRE(t.valid());
                    const Eigen::Vector3d want = t.torque;
                    const Eigen::Vector3d got = c.a * sddot + c.b * (sdot * sdot) + c.c;
                    for (int i = 0; i < 3; ++i) REQUIRE(got[i] == Approx(want[i]).margin(1e-9));
                    ++compared;
                }
            }
        }
    }
    CHECK(compared > 100);
}

}  // namespace test_duration_exact_timing
