// Limits per actuated joint: each joint's velocity, acceleration and jerk limit binds on
// that joint alone (its sampled peak reaches the limit and stays within it, the other
// joints within theirs, the motion no faster than with the looser limit); three equal
// per-joint values time exactly as the one scalar; bad per-joint values are named.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_joint_rate_limits {

using namespace vam;

namespace {

// One motion in mode 1 along which every joint moves.
ModePath motion(const Mechanism& m) {
    const ModeEvaluator ev(m);
    const Pose a{4.6, 2.6, deg_to_rad(12.0)}, b{5.3, 3.1, deg_to_rad(20.0)};
    const ActuatingMode mode = ActuatingMode::from_number(1);
    REQUIRE(ev.is_valid(a, mode));
    REQUIRE(ev.is_valid(b, mode));
    return ModePath{{{a, mode}, {b, mode}}};
}

PlanningSettings settings_of(const Mechanism& m) {
    PlanningSettings s;
    s.mechanism = m;
    return s;
}

// The largest |k-th divided difference| of each joint over the uniform samples of one
// mode (rad/s^k), degrees out.
std::array<double, 3> peaks(const Trajectory& tr, int k) {
    std::array<double, 3> out{};
    const auto& s = tr.samples;
    for (std::size_t j = static_cast<std::size_t>(k); j < s.size(); ++j) {
        bool uniform = true;
        const double h = s[j].t - s[j - 1].t;
        for (int r = 1; r <= k; ++r) {
            const auto& a = s[j - static_cast<std::size_t>(r)];
            const auto& b = s[j - static_cast<std::size_t>(r) + 1];
            if (a.mode != b.mode || std::abs((b.t - a.t) - h) > 1e-9) uniform = false;
        }
        if (!uniform || !(h > 0.0)) continue;
        for (int i = 0; i < 3; ++i) {
            double d = 0.0;
            const auto q = [&](int back) { return s[j - static_cast<std::size_t>(back)].q[static_cast<std::size_t>(i)]; };
            if (k == 1) d = q(0) - q(1);
            else if (k == 2) d = q(0) - 2.0 * q(1) + q(2);
            else d = q(0) - 3.0 * q(1) + 3.0 * q(2) - q(3);
            out[static_cast<std::size_t>(i)] = std::max(out[static_cast<std::size_t>(i)], rad_to_deg(std::abs(d) / std::pow(h, k)));
        }
    }
    return out;
}

TrajectoryOptions fine_options() {
    TrajectoryOptions o;
    o.dt = 0.002;
    o.limit_fraction = 1.0;  // the full limits, so that a binding limit is reached
    o.grid_step = 0.0005;
    o.grid_per_motion = 2000;
    return o;
}

// Limits of kind `k` (1 velocity, 2 acceleration, 3 jerk) of `o`: all three, or per joint.
void set_limits(TrajectoryOptions& o, int k, const std::array<double, 3>& limits) {
    if (k == 1) o.max_joint_velocity_deg_s = limits;
    else if (k == 2) o.max_joint_acceleration_deg_s2 = limits;
    else o.max_joint_jerk_deg_s3 = limits;
}

// The other limits loose, so that the kind k binds: velocity under a high acceleration,
// acceleration under a high velocity, jerk under both high.
TrajectoryOptions options_for(int k, double limit) {
    TrajectoryOptions o = fine_options();
    o.max_velocity_deg_s = k == 1 ? limit : 2000.0;
    o.max_acceleration_deg_s2 = k == 2 ? limit : 20000.0;
    if (k == 3) o.max_jerk_deg_s3 = limit;
    return o;
}

}  // namespace

TEST_CASE("each joint's own limit binds on that joint alone") {
    const Mechanism m;
    const ModePath path = motion(m);
    struct Kind {
        int k;
        double limit;
    };
    for (const Kind kind : {Kind{1, 60.0}, Kind{2, 200.0}, Kind{3, 2000.0}}) {
        const TrajectoryOptions equal = options_for(kind.k, kind.limit);
        const Trajectory base = time_parameterize(settings_of(m), path, equal);
        const std::array<double, 3> p0 = peaks(base, kind.k);
        // The velocity and acceleration limits are reached within 1 %. The jerk-limited
        // timing is conservative (docs/planner.md, "Jerk": bounds per piece), so its
        // binding joint reaches only a share of the limit: a joint's own limit must bind
        // as tightly as the shared one does, within 5 % of that share.
        const double shared = std::max({p0[0], p0[1], p0[2]}) / kind.limit;
        const double reach = kind.k == 3 ? 0.95 * shared : 0.99;
        CAPTURE(shared);
        if (kind.k < 3) CHECK(shared >= 0.99);
        for (int joint = 0; joint < 3; ++joint) {
            CAPTURE(kind.k, joint, p0[0], p0[1], p0[2]);
            REQUIRE(p0[static_cast<std::size_t>(joint)] > 0.2 * kind.limit);  // the joint moves enough to bind
            // Half of what this joint reached: only its own limit is lowered.
            std::array<double, 3> limits{kind.limit, kind.limit, kind.limit};
            limits[static_cast<std::size_t>(joint)] = 0.5 * p0[static_cast<std::size_t>(joint)];
            TrajectoryOptions o = equal;
            set_limits(o, kind.k, limits);
            const Trajectory tr = time_parameterize(settings_of(m), path, o);
            const std::array<double, 3> p = peaks(tr, kind.k);
            CAPTURE(limits[0], limits[1], limits[2], p[0], p[1], p[2], base.duration, tr.duration);
            for (int i = 0; i < 3; ++i) CHECK(p[static_cast<std::size_t>(i)] <= 1.01 * limits[static_cast<std::size_t>(i)]);
            CHECK(p[static_cast<std::size_t>(joint)] >= reach * limits[static_cast<std::size_t>(joint)]);
            // It is this joint that binds: the others stay further from their limits.
            for (int i = 0; i < 3; ++i)
                if (i != joint)
                    CHECK(p[static_cast<std::size_t>(i)] / limits[static_cast<std::size_t>(i)] <
                          p[static_cast<std::size_t>(joint)] / limits[static_cast<std::size_t>(joint)]);
            CHECK(tr.duration >= base.duration);
        }
    }
}

TEST_CASE("three equal per-joint limits time exactly as the one scalar") {
    const Mechanism m;
    const ModePath path = motion(m);
    for (const double jerk : {0.0, 800.0}) {
        TrajectoryOptions scalar;
        scalar.max_velocity_deg_s = 50.0;
        scalar.max_acceleration_deg_s2 = 120.0;
        scalar.max_jerk_deg_s3 = jerk;
        TrajectoryOptions per_joint = scalar;
        per_joint.max_velocity_deg_s = per_joint.max_acceleration_deg_s2 = 1.0;  // unused beside the per-joint values
        per_joint.max_jerk_deg_s3 = 0.0;
        per_joint.max_joint_velocity_deg_s = std::array<double, 3>{50.0, 50.0, 50.0};
        per_joint.max_joint_acceleration_deg_s2 = std::array<double, 3>{120.0, 120.0, 120.0};
        per_joint.max_joint_jerk_deg_s3 = std::array<double, 3>{jerk, jerk, jerk};
        const Trajectory a = time_parameterize(settings_of(m), path, scalar);
        const Trajectory b = time_parameterize(settings_of(m), path, per_joint);
        CAPTURE(jerk);
        REQUIRE(a.samples.size() == b.samples.size());
        CHECK(a.duration == b.duration);
        for (std::size_t j = 0; j < a.samples.size(); ++j) {
            CHECK(a.samples[j].t == b.samples[j].t);
            CHECK(a.samples[j].q == b.samples[j].q);
        }
    }
}

TEST_CASE("the limits in force and the helper that sets all three") {
    TrajectoryOptions o;
    CHECK(o.velocity_limits_deg_s() == std::array<double, 3>{45.0, 45.0, 45.0});
    CHECK_FALSE(o.has_jerk_limit());
    o.max_joint_velocity_deg_s = std::array<double, 3>{10.0, 20.0, 30.0};
    CHECK(o.velocity_limits_deg_s() == std::array<double, 3>{10.0, 20.0, 30.0});
    o.set_velocity_limit(70.0);
    CHECK_FALSE(o.max_joint_velocity_deg_s.has_value());
    CHECK(o.velocity_limits_deg_s() == std::array<double, 3>{70.0, 70.0, 70.0});
    o.set_jerk_limit(500.0);
    CHECK(o.has_jerk_limit());
    o.max_joint_jerk_deg_s3 = std::array<double, 3>{0.0, 0.0, 0.0};
    CHECK_FALSE(o.has_jerk_limit());
}

TEST_CASE("bad per-joint limits are named with their joint") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto field_of = [](const TrajectoryOptions& o) {
        try {
            o.validate();
        } catch (const Error& e) {
            return e.field();
        }
        return std::string("(accepted)");
    };
    for (const double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
        TrajectoryOptions v;
        v.max_joint_velocity_deg_s = std::array<double, 3>{45.0, 45.0, bad};
        CHECK(field_of(v) == "max_joint_velocity_deg_s[2]");
        TrajectoryOptions a;
        a.max_joint_acceleration_deg_s2 = std::array<double, 3>{bad, 90.0, 90.0};
        CHECK(field_of(a) == "max_joint_acceleration_deg_s2[0]");
    }
    TrajectoryOptions j;
    j.max_joint_jerk_deg_s3 = std::array<double, 3>{100.0, -1.0, 100.0};
    CHECK(field_of(j) == "max_joint_jerk_deg_s3[1]");
    j.max_joint_jerk_deg_s3 = std::array<double, 3>{100.0, nan, 100.0};
    CHECK(field_of(j) == "max_joint_jerk_deg_s3[1]");
    // 0 is "none" for the three joints at once: not beside a limit on another joint.
    j.max_joint_jerk_deg_s3 = std::array<double, 3>{100.0, 100.0, 0.0};
    CHECK(field_of(j) == "max_joint_jerk_deg_s3[2]");
    j.max_joint_jerk_deg_s3 = std::array<double, 3>{0.0, 0.0, 0.0};
    CHECK(field_of(j) == "(accepted)");
    // A per-joint value replaces its scalar, which is then not judged.
    TrajectoryOptions replaced;
    replaced.max_velocity_deg_s = -1.0;
    replaced.max_joint_velocity_deg_s = std::array<double, 3>{10.0, 20.0, 30.0};
    CHECK(field_of(replaced) == "(accepted)");
}

}  // namespace test_joint_rate_limits
