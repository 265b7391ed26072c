// K = B^-1 A must map the twist to the actual actuated rates (docs/conventions.md section 2): checked
// against central finite differences of the inverse kinematics, for all eight modes and
// both drive models.

#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>

#include "test_support.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_jacobian {

using namespace vam;

namespace {

Eigen::Vector3d actuated(const Mechanism& m, const Pose& p, ActuatingMode mode) {
    Posture q;
    REQUIRE(inverse_kinematics(m, p, q));
    const auto a = actuated_joints(m, q, mode);
    return {a[0], a[1], a[2]};
}

double wrap(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }

void check_against_finite_differences(const Mechanism& m, unsigned seed) {
    const double h = 1e-6;
    int checked = 0;
    for (const Pose& pose : test::random_reachable_poses(m, 200, seed, 0.05)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        // Stay clear of the reach boundary so pose +- h stays reachable.
        bool inside = true;
        for (int i = 0; i < 3; ++i) inside &= (q.c[i] - q.a[i]).norm() < m.max_reach(i) - 1e-3;
        if (!inside) continue;
        for (ActuatingMode mode : all_actuating_modes()) {
            const auto k = actuated_rates_jacobian(m, q, mode);
            REQUIRE(k);
            Eigen::Matrix3d fd;
            for (int c = 0; c < 3; ++c) {
                Pose plus = pose, minus = pose;
                double* fp = c == 0 ? &plus.x : c == 1 ? &plus.y : &plus.phi;
                double* fm = c == 0 ? &minus.x : c == 1 ? &minus.y : &minus.phi;
                *fp += h;
                *fm -= h;
                const Eigen::Vector3d d = actuated(m, plus, mode) - actuated(m, minus, mode);
                for (int r = 0; r < 3; ++r) fd(r, c) = wrap(d[r]) / (2.0 * h);
            }
            const double scale = std::max(1.0, k->norm());
            INFO("mode " << mode.number() << " pose " << pose.x << "," << pose.y << "," << pose.phi);
            CHECK((fd - *k).norm() / scale < 1e-5);
            // J = A^-1 B is the inverse of K.
            const auto j = kinematic_jacobian(m, q, mode);
            REQUIRE(j);
            CHECK((*j * *k - Eigen::Matrix3d::Identity()).norm() < 1e-6 * std::max(1.0, j->norm() * scale));
        }
        ++checked;
    }
    CHECK(checked > 100);
}

}  // namespace

TEST_CASE("K = B^-1 A matches finite differences of the IK (relative drive)") {
    check_against_finite_differences(Mechanism{}, 11);
}

TEST_CASE("K = B^-1 A matches finite differences of the IK (parallelogram drive)") {
    Geometry g;
    g.drive = DriveModel::Parallelogram;
    check_against_finite_differences(Mechanism{g}, 12);
}

TEST_CASE("K matches finite differences for another working mode and link lengths") {
    Geometry g;
    g.working_mode = WorkingMode::parse("+--");
    g.proximal_lengths = {{3.0, 3.4, 2.7}};
    check_against_finite_differences(Mechanism{g}, 13);
}

TEST_CASE("rows of A are the paper's Eq. (5)") {
    const Mechanism m;
    for (const Pose& pose : test::random_reachable_poses(m, 20, 14)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        const Eigen::Matrix2d e = (Eigen::Matrix2d() << 0, -1, 1, 0).finished();
        for (int i = 0; i < 3; ++i) {
            for (Actuation a : {Actuation::Alpha, Actuation::Delta}) {
                const Vec2 h = a == Actuation::Alpha ? q.b[i] : q.a[i];
                const Vec2 ch = q.c[i] - h;
                const Eigen::RowVector3d row = direct_jacobian_row(m, q, i, a);
                CHECK(row(0) == Approx(ch.x()));
                CHECK(row(1) == Approx(ch.y()));
                CHECK(row(2) == Approx(-ch.dot(e * (q.p - q.c[i]))).margin(1e-12));
            }
            // Eq. (6): B_ii = (c_i - b_i)^T E (b_i - a_i) for an alpha-driven leg.
            CHECK(inverse_jacobian_entry(m, q, i, Actuation::Alpha) ==
                  Approx((q.c[i] - q.b[i]).dot(e * (q.b[i] - q.a[i]))));
        }
    }
}

TEST_CASE("singularity report distinguishes serial from parallel") {
    const Mechanism m;
    // Leg 1 stretched: A_1, B_1, C_1 aligned -> serial singularity in every mode.
    Posture q;
    REQUIRE(inverse_kinematics(m, test::stretched_leg_pose(m, 0), q));
    const SingularityReport r = singularity_report(m, q, ActuatingMode::from_number(1), 1.0);
    CHECK(r.serial == Approx(0.0).margin(1e-6));
    CHECK(r.serial_leg == 0);
    CHECK(r.nearest() == "serial");

    // P = O, phi = 0: every line A_iC_i passes through O, so mode 8 is parallel-singular.
    const Vec2 o = (m.geometry().base_points[0] + m.geometry().base_points[1] + m.geometry().base_points[2]) / 3.0;
    REQUIRE(inverse_kinematics(m, Pose{o.x(), o.y(), 0.0}, q));
    const SingularityReport s = singularity_report(m, q, ActuatingMode::from_number(8), 1.0);
    CHECK(s.parallel == Approx(0.0).margin(1e-12));
    CHECK(s.nearest() == "parallel");
}

}  // namespace test_jacobian
