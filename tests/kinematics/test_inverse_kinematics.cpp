#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace test_inverse_kinematics {

using namespace vam;

namespace {

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

void check_postures(const Mechanism& m, unsigned seed) {
    const Geometry& g = m.geometry();
    for (const Pose& pose : test::random_reachable_poses(m, 300, seed, 0.0)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        for (int i = 0; i < 3; ++i) {
            CHECK((q.b[i] - q.a[i]).norm() == Approx(g.proximal_lengths[i]).epsilon(1e-12));
            CHECK((q.c[i] - q.b[i]).norm() == Approx(g.distal_lengths[i]).epsilon(1e-12));
            // C_i = P + R(phi) c_i
            const Vec2& ci = g.platform_points[i];
            const Vec2 expected(pose.x + std::cos(pose.phi) * ci.x() - std::sin(pose.phi) * ci.y(),
                                pose.y + std::sin(pose.phi) * ci.x() + std::cos(pose.phi) * ci.y());
            CHECK((q.c[i] - expected).norm() == Approx(0.0).margin(1e-12));
            // Working mode: "+" means det[C - A, B - A] > 0.
            const double det = cross(q.c[i] - q.a[i], q.b[i] - q.a[i]);
            CHECK(det * g.working_mode.sign[i] >= 0.0);
        }
    }
}

}  // namespace

TEST_CASE("inverse kinematics satisfies the link lengths and the working mode") {
    check_postures(Mechanism{}, 1);
    Geometry g;
    g.working_mode = WorkingMode::parse("-+-");
    g.proximal_lengths = {{3.0, 2.5, 3.5}};
    g.distal_lengths = {{3.2, 3.0, 2.8}};
    check_postures(Mechanism{g}, 2);
}

TEST_CASE("reachability: the leg's distance must exceed |l1 - l2| and be at most l1 + l2") {
    const Mechanism m;
    // P far from every base point.
    const Reachability far = reachability(m, Pose{50.0, 50.0, 0.0});
    CHECK_FALSE(far.reachable);
    CHECK(far.distance > 6.0);
    CHECK_THAT(far.describe(), Catch::Contains("leg"));
    Posture q;
    CHECK_FALSE(inverse_kinematics(m, Pose{50.0, 50.0, 0.0}, q));
    CHECK_FALSE(inverse_kinematics(m, Pose{NAN, 1.0, 0.0}, q));

    // A folded leg (C_1 at A_1) has no defined elbow.
    const Vec2 c1 = m.geometry().platform_points[0];
    const Pose folded{-c1.x(), -c1.y(), 0.0};
    const Reachability r = reachability(m, folded);
    CHECK_FALSE(r.reachable);
    CHECK(r.leg == 0);

    // Exactly stretched: |A_1C_1| = 6 is reachable (closed upper bound).
    const Vec2 c = Vec2(6.0 * std::cos(0.5), 6.0 * std::sin(0.5)) - c1;
    const Pose stretched{c.x(), c.y(), 0.0};
    const Reachability s = reachability(m, stretched);
    if (!s.reachable) CHECK(s.leg != 0);
}

TEST_CASE("joint angles are consistent with the posture") {
    const Mechanism m;
    Geometry pg;
    pg.drive = DriveModel::Parallelogram;
    const Mechanism mp(pg);
    for (const Pose& pose : test::random_reachable_poses(m, 50, 3)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        const JointAngles rel = joint_angles(m, q);
        const JointAngles par = joint_angles(mp, q);
        for (int i = 0; i < 3; ++i) {
            const Vec2 b = q.a[i] + 3.0 * Vec2(std::cos(rel.alpha[i]), std::sin(rel.alpha[i]));
            CHECK((b - q.b[i]).norm() == Approx(0.0).margin(1e-12));
            const double t = rel.alpha[i] + rel.delta[i];
            const Vec2 c = q.b[i] + 3.0 * Vec2(std::cos(t), std::sin(t));
            CHECK((c - q.c[i]).norm() == Approx(0.0).margin(1e-12));
            CHECK(par.delta[i] == Approx(rel.absolute_distal[i]));
        }
        const auto act = actuated_joints(m, q, ActuatingMode::from_number(2));
        CHECK(act[0] == rel.alpha[0]);
        CHECK(act[2] == rel.delta[2]);
    }
}

}  // namespace test_inverse_kinematics
