#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>

#include "test_support.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_indices {

using namespace vam;

namespace {

Vec2 centre(const Mechanism& m) {
    const auto& a = m.geometry().base_points;
    return (a[0] + a[1] + a[2]) / 3.0;
}

// psi_i by an independent construction: solve for I_i with a 2x2 system, take angles
// with atan2 (docs/conventions.md section 3).
double psi_reference_deg(const Mechanism& m, const Posture& q, ActuatingMode mode) {
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const ForceLine li = force_line(m, q, i, mode.actuation(i));
        const ForceLine lj = force_line(m, q, j, mode.actuation(j));
        const ForceLine lk = force_line(m, q, k, mode.actuation(k));
        Eigen::Matrix2d a;
        a << lj.direction, -lk.direction;
        Vec2 v;
        if (std::abs(a.determinant()) < 1e-12 * lj.direction.norm() * lk.direction.norm()) {
            v = Vec2(-lj.direction.y(), lj.direction.x());  // translation perpendicular to both
        } else {
            const Eigen::Vector2d ts = a.fullPivLu().solve(lk.point - lj.point);
            const Vec2 ic = lj.point + ts[0] * lj.direction;
            const Vec2 r = li.point - ic;
            if (r.norm() < 1e-12) return 90.0;
            v = Vec2(-r.y(), r.x());
        }
        double ang = std::abs(std::atan2(li.direction.x() * v.y() - li.direction.y() * v.x(), li.direction.dot(v)));
        if (ang > kPi / 2) ang = kPi - ang;
        worst = std::max(worst, rad_to_deg(ang));
    }
    return worst;
}

}  // namespace

TEST_CASE("the division-free kappa_F^-1 equals the plain formula away from singularities") {
    const Mechanism m;
    const double rho = m.characteristic_length();
    const Eigen::Matrix3d n = Eigen::Vector3d(rho, rho, 1.0).asDiagonal();
    const Eigen::Matrix3d na = Eigen::Vector3d(1.0, 1.0, 1.0 / kDefaultDirectLength).asDiagonal();
    IndexOptions aopt;
    aopt.index = ConditionIndex::A;
    for (const Pose& pose : test::random_reachable_poses(m, 300, 21)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        for (ActuatingMode mode : all_actuating_modes()) {
            const auto k = actuated_rates_jacobian(m, q, mode);
            REQUIRE(k);
            // t_n = [xdot/L, ydot/L, phidot]: K_n = K diag(L, L, 1).
            const double plain = inverse_condition_number(Eigen::Matrix3d(*k * n));
            const double fast = inverse_condition_number(m, q, mode, IndexOptions{});
            CHECK(fast == Approx(plain).margin(1e-9));
            CHECK(fast >= 0.0);
            CHECK(fast <= 1.0);
            // The A index: kappa_F^-1(A diag(1, 1, 1/L)).
            const double plain_a = inverse_condition_number(Eigen::Matrix3d(direct_jacobian(m, q, mode) * na));
            CHECK(inverse_condition_number(m, q, mode, aopt) == Approx(plain_a).margin(1e-9));
        }
    }
}

TEST_CASE("kappa_F^-1 is exactly 0 at both kinds of singularity, never NaN") {
    const Mechanism m;
    Posture q;
    // Serial: leg 1 stretched.
    REQUIRE(inverse_kinematics(m, test::stretched_leg_pose(m, 0), q));
    for (ActuatingMode mode : all_actuating_modes()) {
        const double k = inverse_condition_number(m, q, mode, IndexOptions{});
        CHECK(k == Approx(0.0).margin(1e-5));
        CHECK_FALSE(std::isnan(k));
    }
    // Parallel: at P = O, phi = 0 the lines A_iC_i meet at O (mode 8, relative drive).
    const Vec2 o = centre(m);
    REQUIRE(inverse_kinematics(m, Pose{o.x(), o.y(), 0.0}, q));
    const double k8 = inverse_condition_number(m, q, ActuatingMode::from_number(8), IndexOptions{});
    CHECK(k8 == Approx(0.0).margin(1e-12));
    CHECK(inverse_condition_number(Eigen::Matrix3d::Zero()) == 0.0);
    // Concurrent force lines: leg 1 sees I_1 = O on its own force line, psi = 90.
    CHECK(transmission_angle(m, q, ActuatingMode::from_number(8)) == Approx(90.0));
}

TEST_CASE("transmission angle agrees with an independent construction") {
    for (DriveModel drive : {DriveModel::Relative, DriveModel::Parallelogram}) {
        Geometry g;
        g.drive = drive;
        const Mechanism m(g);
        for (const Pose& pose : test::random_reachable_poses(m, 200, 22)) {
            Posture q;
            REQUIRE(inverse_kinematics(m, pose, q));
            for (ActuatingMode mode : all_actuating_modes()) {
                const double psi = transmission_angle(m, q, mode);
                CHECK(psi >= 0.0);
                CHECK(psi <= 90.0);
                CHECK(psi == Approx(psi_reference_deg(m, q, mode)).margin(1e-6));
            }
        }
    }
}

TEST_CASE("transmission angle worked by hand: vertical and parallel force lines") {
    // Mode 1, force lines along B_iC_i: x = 0 through C_1, x = 2 through C_2, y = 1
    // through C_3 (two vertical lines break the paper's tan-based formulas).
    // I_1 = (2, 1): C_1 - I_1 = (-2, -1), v_1 = (1, -2), psi_1 = atan(1/2).
    // I_2 = (0, 1): C_2 - I_2 = (2, -1), v_2 = (1, 2), psi_2 = atan(1/2).
    // Lines 1 and 2 are parallel: the platform translates along x, psi_3 = 0.
    const Mechanism m;
    Posture q;
    q.c = {Vec2(0, 0), Vec2(2, 0), Vec2(1, 1)};
    q.b = {Vec2(0, -1), Vec2(2, -1), Vec2(0, 1)};
    q.a = {Vec2(-1, -1), Vec2(3, -1), Vec2(0, 2)};
    q.p = Vec2(1, 0.3);
    const TransmissionAngles t = transmission_angles(m, q, ActuatingMode::from_number(1));
    CHECK(t.cos_psi[0] == Approx(2.0 / std::sqrt(5.0)));
    CHECK(t.cos_psi[1] == Approx(2.0 / std::sqrt(5.0)));
    CHECK(t.cos_psi[2] == Approx(1.0));
    CHECK(t.max_psi_deg == Approx(rad_to_deg(std::atan(0.5))));
}

TEST_CASE("the all-modes evaluator agrees with the per-mode functions") {
    for (DriveModel drive : {DriveModel::Relative, DriveModel::Parallelogram}) {
        Geometry g;
        g.drive = drive;
        const Mechanism m(g);
        for (ConditionIndex index : {ConditionIndex::J, ConditionIndex::A}) {
            IndexOptions opt;
            opt.index = index;
            const ModeEvaluator ev(m, opt);
            PoseEvaluation e;
            for (const Pose& pose : test::random_reachable_poses(m, 300, 23, 0.0)) {
                Posture q;
                REQUIRE(inverse_kinematics(m, pose, q));
                ev.evaluate(pose, e);
                REQUIRE(e.reachable);
                const ModeSet fast = ev.valid_modes(pose);
                CHECK(fast == e.valid);
                for (ActuatingMode mode : all_actuating_modes()) {
                    const ModeIndices& mi = e.modes[mode.number() - 1];
                    const double k = inverse_condition_number(m, q, mode, opt);
                    const double psi = transmission_angle(m, q, mode);
                    CHECK(mi.inv_kappa == Approx(k).margin(1e-9));
                    CHECK(mi.psi_deg() == Approx(psi).margin(1e-6));
                    // Validity is strict on both thresholds; skip knife-edge values.
                    if (std::abs(k - 0.15) > 1e-9 && std::abs(psi - 75.0) > 1e-6) {
                        CHECK(mi.valid == (k > 0.15 && psi < 75.0));
                    }
                    CHECK(fast.contains(mode) == mi.valid);
                }
            }
        }
    }
}

TEST_CASE("unreachable poses give the worst values") {
    const ModeEvaluator ev{Mechanism{}};
    PoseEvaluation e;
    ev.evaluate(Pose{40.0, -3.0, 0.2}, e);
    CHECK_FALSE(e.reachable);
    CHECK(e.valid.empty());
    for (const ModeIndices& m : e.modes) {
        CHECK(m.inv_kappa == 0.0);
        CHECK(m.psi_deg() == 90.0);
        CHECK_FALSE(m.valid);
    }
}

TEST_CASE("120-degree symmetry: rotated pose, permuted legs, same indices") {
    const Mechanism m;
    const Vec2 o = centre(m);
    const double turn = 2.0 * kPi / 3.0;
    const Eigen::Matrix2d r = (Eigen::Matrix2d() << std::cos(turn), -std::sin(turn), std::sin(turn),
                               std::cos(turn)).finished();
    const ModeEvaluator ev(m);
    PoseEvaluation e0, e1;
    for (const Pose& pose : test::random_reachable_poses(m, 200, 24, 0.0)) {
        const Vec2 p = o + r * (Vec2(pose.x, pose.y) - o);
        const Pose rotated{p.x(), p.y(), pose.phi};  // c_i relabel too: phi is unchanged
        ev.evaluate(pose, e0);
        ev.evaluate(rotated, e1);
        REQUIRE(e1.reachable);
        for (ActuatingMode mode : all_actuating_modes()) {
            // Leg i of the rotated pose plays the role of leg i-1 of the original:
            // A_{i+1} = O + R (A_i - O) and c_{i+1} = R c_i.
            const unsigned mask = mode.mask();
            const unsigned shifted = ((mask << 1) | (mask >> 2)) & 7u;
            const ModeIndices& a = e0.modes[mode.number() - 1];
            const ModeIndices& b = e1.modes[ActuatingMode::from_mask(shifted).number() - 1];
            CHECK(a.inv_kappa == Approx(b.inv_kappa).margin(1e-9));
            CHECK(a.cos_psi == Approx(b.cos_psi).margin(1e-9));
        }
    }
}

TEST_CASE("thresholds and index options are validated") {
    Thresholds t;
    t.min_inv_kappa = 1.5;
    CHECK_THROWS_AS(t.validate(), Error);
    t = Thresholds{};
    t.max_psi_deg = NAN;
    CHECK_THROWS_AS(t.validate(), Error);
    CHECK_THROWS_AS(Thresholds{}.tightened(-0.1, 0.0), Error);
    const Thresholds tight = Thresholds{}.tightened(0.01, 1.0);
    CHECK(tight.min_inv_kappa == Approx(0.16));
    CHECK(tight.max_psi_deg == Approx(74.0));
    IndexOptions o;
    o.normalizing_length = -1.0;
    CHECK_THROWS_AS(o.validate(), Error);
    CHECK_THROWS_AS(parse_condition_index("K"), Error);
    CHECK(IndexOptions{}.length(Mechanism{}) == Approx(5.0 / std::sqrt(3.0)));
}

}  // namespace test_indices
