// Time parameterisation: limits respected (by finite differences of the output), joints
// consistent with the pose through the IK, rest at switches and at both ends.

#include <catch2/catch.hpp>

#include <cmath>

#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_trajectory {

using namespace vam;

namespace {

// A short path around the centre: a motion in one mode, a switch, a motion in another,
// each pose checked valid in its modes.
ModePath hand_path(const Mechanism& m) {
    const ModeEvaluator ev(m);
    const Pose a{4.6, 2.6, deg_to_rad(12.0)}, b{5.2, 3.0, deg_to_rad(18.0)}, c{5.5, 2.7, deg_to_rad(22.0)};
    const ModeSet at_b = ev.valid_modes(b);
    ActuatingMode first = ActuatingMode::from_number(1), second = ActuatingMode::from_number(8);
    REQUIRE(ev.is_valid(a, first));
    REQUIRE(at_b.contains(first));
    REQUIRE(at_b.contains(second));
    REQUIRE(ev.is_valid(c, second));
    return ModePath{{{a, first}, {b, first}, {b, second}, {c, second}}};
}

PlanningSettings settings_of(const Mechanism& m) {
    PlanningSettings s;
    s.mechanism = m;
    return s;
}

}  // namespace

TEST_CASE("trajectory respects the joint limits and rests at switches and ends") {
    const Mechanism m;
    const ModePath path = hand_path(m);
    TrajectoryOptions o;
    o.dt = 0.005;
    o.max_velocity_deg_s = 30.0;
    o.max_acceleration_deg_s2 = 60.0;
    o.switch_duration_s = 0.4;
    const Trajectory tr = time_parameterize(settings_of(m), path, o);
    REQUIRE(tr.switches.size() == 1);
    CHECK(tr.switches[0].t_end - tr.switches[0].t_start == Approx(0.4));
    CHECK(tr.samples.front().t == 0.0);
    CHECK(tr.samples.back().t == Approx(tr.duration));
    CHECK(tr.samples.back().pose.x == path.waypoints.back().pose.x);

    const double vmax = deg_to_rad(o.max_velocity_deg_s), amax = deg_to_rad(o.max_acceleration_deg_s2);
    double peak_v = 0.0;
    for (std::size_t j = 1; j < tr.samples.size(); ++j) {
        const auto& p = tr.samples[j - 1];
        const auto& s = tr.samples[j];
        if (p.mode != s.mode) continue;  // q changes meaning at a switch
        const double dt = s.t - p.t;
        REQUIRE(dt > 0.0);
        for (int i = 0; i < 3; ++i) {
            const double v = std::abs(s.q[i] - p.q[i]) / dt;
            peak_v = std::max(peak_v, v);
            CHECK(v <= vmax * 1.01);
        }
    }
    CHECK(peak_v > 0.8 * vmax);  // near time-optimal: the velocity limit is reached

    // Second differences on the uniform part of the grid.
    for (std::size_t j = 2; j < tr.samples.size(); ++j) {
        const auto &a = tr.samples[j - 2], &b = tr.samples[j - 1], &c = tr.samples[j];
        if (a.mode != c.mode || std::abs((c.t - b.t) - (b.t - a.t)) > 1e-9) continue;
        const double h = c.t - b.t;
        for (int i = 0; i < 3; ++i) CHECK(std::abs(c.q[i] - 2 * b.q[i] + a.q[i]) / (h * h) <= amax * 1.05);
    }

    // Rest: within one sample of a rest instant the joints move by at most a dt^2 / 2.
    auto check_rest_at = [&](double t_rest) {
        for (std::size_t j = 1; j < tr.samples.size(); ++j) {
            const auto& p = tr.samples[j - 1];
            const auto& s = tr.samples[j];
            if (std::abs(s.t - t_rest) > 1e-9 && std::abs(p.t - t_rest) > 1e-9) continue;
            if (p.mode != s.mode) continue;
            const double dt = s.t - p.t;
            for (int i = 0; i < 3; ++i) CHECK(std::abs(s.q[i] - p.q[i]) <= 0.5 * amax * dt * dt * 1.05 + 1e-12);
        }
    };
    check_rest_at(0.0);
    check_rest_at(tr.switches[0].t_start);
    check_rest_at(tr.switches[0].t_end);
    check_rest_at(tr.duration);
    // During the switch the pose is still.
    for (const auto& s : tr.samples) {
        if (s.t > tr.switches[0].t_start && s.t < tr.switches[0].t_end) {
            CHECK(s.pose.x == tr.switches[0].pose.x);
            CHECK(s.pose.phi == tr.switches[0].pose.phi);
        }
    }
}

TEST_CASE("trajectory joints agree with the pose through the inverse kinematics") {
    const Mechanism m;
    const Trajectory tr = time_parameterize(settings_of(m), hand_path(m), TrajectoryOptions{});
    for (const auto& s : tr.samples) {
        Posture q;
        REQUIRE(inverse_kinematics(m, s.pose, q));
        const JointAngles ja = joint_angles(m, q);
        for (int i = 0; i < 3; ++i) {
            CHECK(std::remainder(s.alpha[i] - ja.alpha[i], 2 * kPi) == Approx(0.0).margin(1e-12));
            CHECK(std::remainder(s.delta[i] - ja.delta[i], 2 * kPi) == Approx(0.0).margin(1e-12));
            CHECK(s.q[i] == (s.mode.drives_delta(i) ? s.delta[i] : s.alpha[i]));
        }
    }
}

TEST_CASE("trajectory is reproducible and its torques follow J^T w") {
    const Mechanism m;
    const TrajectoryOptions o;
    const Eigen::Vector3d w(0.0, -10.0, 0.5);
    PlanningSettings settings = settings_of(m);
    settings.payload_wrench = w;
    const Trajectory a = time_parameterize(settings, hand_path(m), o);
    const Trajectory b = time_parameterize(settings, hand_path(m), o);
    CHECK(a.duration == b.duration);
    REQUIRE(a.samples.size() == b.samples.size());
    CHECK(a.peak_torque[0] > 0.0);
    // Virtual work on a small motion: tau . dq ~ w . dpose.
    for (std::size_t j = 1; j < a.samples.size(); ++j) {
        const auto& p = a.samples[j - 1];
        const auto& s = a.samples[j];
        if (p.mode != s.mode) continue;
        double work_q = 0.0;
        for (int i = 0; i < 3; ++i) work_q += 0.5 * (p.torque[i] + s.torque[i]) * (s.q[i] - p.q[i]);
        const double work_x =
            w.x() * (s.pose.x - p.pose.x) + w.y() * (s.pose.y - p.pose.y) + w.z() * (s.pose.phi - p.pose.phi);
        CHECK(work_q == Approx(work_x).epsilon(1e-4).margin(1e-9));
    }
}

TEST_CASE("trajectory options and paths are validated") {
    const Mechanism m;
    TrajectoryOptions o;
    o.max_velocity_deg_s = 0.0;
    CHECK_THROWS_AS(time_parameterize(settings_of(m), hand_path(m), o), Error);
    o = TrajectoryOptions{};
    o.dt = std::nan("");
    CHECK_THROWS_AS(time_parameterize(settings_of(m), hand_path(m), o), Error);
    CHECK_THROWS_AS(time_parameterize(settings_of(m), ModePath{}, TrajectoryOptions{}), Error);
    const ModePath unreachable{{{Pose{50, 50, 0}, ActuatingMode{}}, {Pose{51, 50, 0}, ActuatingMode{}}}};
    CHECK_THROWS_AS(time_parameterize(settings_of(m), unreachable, TrajectoryOptions{}), Error);
}

}  // namespace test_trajectory
