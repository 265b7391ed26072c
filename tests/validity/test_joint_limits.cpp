#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "input_errors.hpp"
#include "test_support.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/joint_limit_checks.hpp"

namespace test_joint_limits {

using namespace vam;

namespace {

const auto field_of = test::geometry_error_field;

Vec2 dir(double a) { return Vec2(std::cos(a), std::sin(a)); }

}  // namespace

TEST_CASE("angle intervals compare modulo 360 and may wrap around 180") {
    const AngleInterval plain{-170.0, 170.0};
    CHECK(plain.contains_deg(0.0));
    CHECK(plain.contains_deg(170.0));
    CHECK(plain.contains_deg(-170.0));
    CHECK(plain.contains_deg(530.0));  // 170 + 360
    CHECK_FALSE(plain.contains_deg(171.2));
    CHECK_FALSE(plain.contains_deg(-175.0));
    CHECK_FALSE(plain.contains_deg(180.0));
    const AngleInterval wrapping{170.0, 190.0};
    CHECK(wrapping.contains_deg(180.0));
    CHECK(wrapping.contains_deg(-175.0));
    CHECK(wrapping.contains_deg(-170.0));
    CHECK_FALSE(wrapping.contains_deg(0.0));
    CHECK_FALSE(wrapping.contains_deg(-169.0));
    const AngleInterval full{-180.0, 180.0};
    for (double a = -720.0; a <= 720.0; a += 7.3) CHECK(full.contains_deg(a));
    CHECK(std::isinf(full.margin_deg(3.0)));
    CHECK(plain.margin_deg(160.0) == Approx(10.0));
    CHECK(plain.margin_deg(-165.0) == Approx(5.0));
    CHECK(plain.margin_deg(175.0) == Approx(-5.0));
    CHECK(plain.margin_deg(-178.0) == Approx(-8.0));
    CHECK(wrapping.margin_deg(-175.0) == Approx(5.0));
}

TEST_CASE("angle interval margins agree with contains_deg on random angles") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-400.0, 400.0), w(0.5, 359.5);
    for (int k = 0; k < 2000; ++k) {
        const double lo = u(rng);
        const AngleInterval l{lo, lo + w(rng)};
        const double a = u(rng);
        CHECK((l.margin_deg(a) >= 0.0) == l.contains_deg(a));
    }
}

TEST_CASE("joint limits in the geometry file: one pair for all legs or three, round trip") {
    const Geometry g = Geometry::from_json(R"({"joint_limits": {"elbow": [-170, 170],
        "alpha": [[0, 90], null, [170, 190]], "platform": [[-90, 90], [-80, 80], [-70, 70]]}})");
    const JointLimits& l = g.joint_limits;
    CHECK_FALSE(l.empty());
    for (int i = 0; i < 3; ++i) {
        REQUIRE(l.elbow[i]);
        CHECK(l.elbow[i]->lo_deg == -170.0);
        CHECK(l.elbow[i]->hi_deg == 170.0);
        CHECK_FALSE(l.absolute_distal[i]);
    }
    CHECK_FALSE(l.alpha[1]);
    CHECK(l.alpha[2]->hi_deg == 190.0);
    CHECK(l.platform[2]->lo_deg == -70.0);
    const Geometry back = Geometry::from_json(g.to_json());
    for (int i = 0; i < 3; ++i) {
        CHECK(back.joint_limits.alpha[i].has_value() == l.alpha[i].has_value());
        CHECK(back.joint_limits.elbow[i]->lo_deg == -170.0);
        CHECK(back.joint_limits.platform[i]->hi_deg == l.platform[i]->hi_deg);
        CHECK_FALSE(back.joint_limits.absolute_distal[i]);
    }
    CHECK(Geometry{}.joint_limits.empty());
    // Without limits the file keeps its former keys.
    CHECK(Geometry{}.to_json().find("joint_limits") == std::string::npos);
}

TEST_CASE("joint limits: bad values name their field") {
    CHECK(field_of(R"({"joint_limits": {"knee": [0, 1]}})") == "g.joint_limits.knee");
    CHECK(field_of(R"({"joint_limits": []})") == "g.joint_limits");
    CHECK(field_of(R"({"joint_limits": {"elbow": [10, -10]}})") == "g.joint_limits.elbow[0]");
    CHECK(field_of(R"({"joint_limits": {"elbow": [-200, 170]}})") == "g.joint_limits.elbow[0]");
    CHECK(field_of(R"({"joint_limits": {"elbow": [[0, 10], [0, 10]]}})") == "g.joint_limits.elbow");
    CHECK(field_of(R"({"joint_limits": {"elbow": [[0, 10], [5, 5], [0, 10]]}})") == "g.joint_limits.elbow[1]");
    CHECK(field_of(R"({"joint_limits": {"alpha": [[0, 10], "x", null]}})") == "g.joint_limits.alpha[1]");
    CHECK(field_of(R"({"joint_limits": {"platform": [0]}})") == "g.joint_limits.platform");
    CHECK(field_of(R"({"joint_limits": {"alpha": [-180, 180]}})") == "(accepted)");
    CHECK(field_of(R"({"joint_limits": {"alpha": [100, 460]}})") == "(accepted)");
}

TEST_CASE("joint angles follow the definitions of docs/conventions.md section 7") {
    const Mechanism m;
    for (const Pose& pose : test::random_reachable_poses(m, 100, 11)) {
        Posture q;
        REQUIRE(inverse_kinematics(m, pose, q));
        const JointAngles ja = joint_angles(m, q);
        for (int i = 0; i < 3; ++i) {
            // Rebuild the leg from its angles: alpha, then theta = alpha + elbow, then
            // the direction C_i -> P = theta + gamma.
            const Vec2 b = q.a[i] + 3.0 * dir(ja.alpha[i]);
            CHECK((b - q.b[i]).norm() == Approx(0.0).margin(1e-12));
            const Vec2 c = q.b[i] + 3.0 * dir(ja.alpha[i] + ja.elbow[i]);
            CHECK((c - q.c[i]).norm() == Approx(0.0).margin(1e-12));
            CHECK(std::remainder(ja.absolute_distal[i] - ja.alpha[i] - ja.elbow[i], 2 * kPi) ==
                  Approx(0.0).margin(1e-12));
            const double r = (q.p - q.c[i]).norm();
            const Vec2 p = q.c[i] + r * dir(ja.absolute_distal[i] + ja.platform[i]);
            CHECK((p - q.p).norm() == Approx(0.0).margin(1e-12));
            for (double v : {ja.alpha[i], ja.elbow[i], ja.absolute_distal[i], ja.platform[i]}) {
                CHECK(v > -kPi);
                CHECK(v <= kPi);
            }
        }
    }
}

TEST_CASE("a pose outside a joint limit is named and invalid in every mode") {
    const Mechanism free_mech;
    const Pose pose{5.0, 2.8867513459481287, deg_to_rad(10.0)};
    Posture q;
    REQUIRE(inverse_kinematics(free_mech, pose, q));
    const JointAngles ja = joint_angles(free_mech, q);
    const double elbow1 = rad_to_deg(ja.elbow[0]);
    CHECK(within_joint_limits(free_mech, q));

    // A limit that excludes leg 1's elbow by 1 degree and admits the others.
    Geometry g;
    g.joint_limits.elbow[0] = AngleInterval{elbow1 + 1.0, elbow1 + 181.0};
    const Mechanism limited(g);
    const auto v = first_limit_violation(limited, q);
    REQUIRE(v);
    CHECK(v->joint == "elbow");
    CHECK(v->leg == 0);
    CHECK(v->angle_deg == Approx(elbow1));
    char expected[128];
    std::snprintf(expected, sizeof expected, "elbow of leg 1 at %.1f\xC2\xB0 is outside [%g, %g]", elbow1,
                  elbow1 + 1.0, elbow1 + 181.0);
    CHECK(v->describe() == expected);
    CHECK(joint_limit_margin(g.joint_limits, ja) == Approx(deg_to_rad(-1.0)));

    const ModeEvaluator free_eval(free_mech), limited_eval(limited);
    PoseEvaluation fe, le;
    free_eval.evaluate(pose, fe);
    limited_eval.evaluate(pose, le);
    REQUIRE_FALSE(fe.valid.empty());
    CHECK(fe.within_limits);
    CHECK_FALSE(le.within_limits);
    CHECK(le.reachable);
    CHECK(le.valid.empty());
    CHECK(limited_eval.valid_modes(pose).empty());
    for (ActuatingMode mode : all_actuating_modes()) {
        CHECK_FALSE(limited_eval.is_valid(pose, mode));
        CHECK_FALSE(limited_eval.evaluate(pose, mode).valid);
        // The indices themselves do not change.
        CHECK(le.modes[mode.number() - 1].inv_kappa == fe.modes[mode.number() - 1].inv_kappa);
    }

    // Inside every limit: the same answer as without limits.
    Geometry wide;
    wide.joint_limits.elbow.fill(AngleInterval{elbow1 - 1.0, elbow1 + 1.0});
    wide.joint_limits.elbow[1] = wide.joint_limits.elbow[2] = std::nullopt;
    const ModeEvaluator wide_eval{Mechanism(wide)};
    CHECK(wide_eval.valid_modes(pose) == free_eval.valid_modes(pose));
}

}  // namespace test_joint_limits
