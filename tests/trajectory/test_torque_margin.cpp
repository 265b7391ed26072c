// The torque limit between the grid points of the torque-limited timing, on two paths the
// planner gives for the table-top geometry stood upright (docs/dynamics.md, "Figures on the
// committed queries"): every sample within the limit by torques recomputed here from the
// sample's state and from finite differences of the poses, a duration close to that of a
// much finer timing grid, the exact 1 / lambda^2 scaling of the dynamic torques the time
// dilation relies on, and a clear refusal where the path's static torque exceeds the limit.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_torque_margin {

using namespace vam;

namespace {

// The table-top geometry stood upright with a 0.5 kg payload, as
// benchmarks/dynamics_figures.cpp builds it.
Mechanism upright() {
    Geometry g = Geometry::load(std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop.json");
    g.dynamics->gravity = Eigen::Vector2d(0.0, -9.81);
    g.dynamics->payload.mass = 0.5;
    return Mechanism(g);
}

ModePath path_of(const std::vector<std::pair<std::array<double, 3>, int>>& w) {
    ModePath p;
    for (const auto& [x, mode] : w) p.waypoints.push_back({Pose{x[0], x[1], deg_to_rad(x[2])}, ActuatingMode::from_number(mode)});
    return p;
}

// vamrm's path (seed 1, 300 samples) from (8.143, 2.009, 0.2 deg) to (5.045, 5.897, 9.5 deg):
// TOPP-RA alone put samples over the limit between its grid points.
ModePath between_grid_points() {
    return path_of({{{8.143, 2.009, 0.2}, 7},
                    {{7.4856619629212995, 2.7662867931714374, -5.007244277040828}, 7},
                    {{7.413275540673887, 2.8389612488527893, -4.760280876922538}, 7},
                    {{7.409118876369651, 2.8431171711021404, -4.743853799327527}, 7},
                    {{7.391469144174441, 2.860763725176987, -4.674097157937908}, 7},
                    {{5.9894022706978625, 4.579232446947527, 5.007085997296751}, 7},
                    {{5.162269954978861, 5.59306438042055, 10.718888871387275}, 7},
                    {{5.162269954978861, 5.59306438042055, 10.718888871387275}, 8},
                    {{5.045, 5.897, 9.5}, 8}});
}

// vamrm's path from (3.446, 0.296, 6.2 deg) to (7.423, 3.863, 22.3 deg): its second motion
// passes a pose whose static torque exceeds the limit between the planner's checks.
ModePath grazing_static_limit() {
    return path_of({{{3.446, 0.296, 6.2}, 8},
                    {{5.955273768228202, 2.7942292718700616, 15.072789325627992}, 8},
                    {{6.360225536357431, 3.197398643528255, 16.504698405946876}, 8},
                    {{7.27246618731499, 4.036012862509254, 20.091712564565402}, 8},
                    {{7.27246618731499, 4.036012862509254, 20.091712564565402}, 3},
                    {{7.423, 3.863, 22.3}, 3}});
}

Trajectory timed(const Mechanism& m, const ModePath& path, const TrajectoryOptions& o) {
    PlanningSettings s;
    s.mechanism = m;
    return time_parameterize(s, path, o);
}

Eigen::Vector3d si(const Eigen::Vector3d& v, double unit) { return {v[0] * unit, v[1] * unit, v[2]}; }
Eigen::Vector3d pose_si(const Pose& p, double unit) { return {p.x * unit, p.y * unit, p.phi}; }
Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

TEST_CASE("torque-limited timing keeps the limit between its grid points", "[trajectory][dynamics][torque]") {
    const Mechanism m = upright();
    const double limit = (*m.geometry().dynamics->max_torque)[0];
    const double unit = m.geometry().dynamics->length_unit_m;
    const DynamicsModel model(m);
    DynamicsData data;
    for (const double dt : {0.01, 0.001}) {
        TrajectoryOptions o;
        o.dt = dt;
        const Trajectory tr = timed(m, between_grid_points(), o);
        INFO("dt " << dt << " s: duration " << tr.duration << " s");
        REQUIRE(tr.samples.size() > 500);
        // Each sample's torques recomputed from its pose and rates, in its mode.
        double peak = 0.0;
        for (const TrajectorySample& s : tr.samples) {
            const ModeTorques& t = inverse_dynamics(model, data, s.pose, si(vec(s.velocity), unit),
                                                    si(vec(s.acceleration), unit), Eigen::Vector3d::Zero())[s.mode.number() - 1];
            REQUIRE(t.valid());
            for (int i = 0; i < 3; ++i) {
                REQUIRE(std::abs(t.torque[i]) <= limit * (1.0 + 1e-9));
                CHECK(t.torque[i] == Approx(s.torque[i]).margin(1e-9));
            }
            peak = std::max(peak, t.torque.cwiseAbs().maxCoeff());
        }
        CHECK(peak > 0.99 * limit);  // the limit binds
        if (dt > 0.005) continue;
        // The rates are those of the poses: central differences at 1 ms, away from the
        // switch and the stops, and the torques they give within the limit but for the
        // difference error (samples astride a jump of sddot excepted).
        int checked = 0, within = 0;
        for (std::size_t j = 1; j + 1 < tr.samples.size(); ++j) {
            const auto &a = tr.samples[j - 1], &b = tr.samples[j], &c = tr.samples[j + 1];
            const double h = c.t - b.t;
            if (a.mode != c.mode || std::abs(h - (b.t - a.t)) > 1e-9) continue;
            const Eigen::Vector3d v = (pose_si(c.pose, unit) - pose_si(a.pose, unit)) / (2 * h);
            const Eigen::Vector3d acc =
                (pose_si(c.pose, unit) - 2 * pose_si(b.pose, unit) + pose_si(a.pose, unit)) / (h * h);
            CHECK((v - si(vec(b.velocity), unit)).norm() <= 1e-3 * (1.0 + v.norm()));
            const ModeTorques& t = inverse_dynamics(model, data, b.pose, v, acc, Eigen::Vector3d::Zero())[b.mode.number() - 1];
            REQUIRE(t.valid());
            if (t.torque.cwiseAbs().maxCoeff() <= limit * 1.005) ++within;
            ++checked;
        }
        REQUIRE(checked > 5000);
        CHECK(within >= 0.99 * checked);
    }
}

TEST_CASE("keeping the torque limit between grid points costs little time", "[trajectory][dynamics][torque]") {
    const Mechanism m = upright();
    TrajectoryOptions o;
    const double duration = timed(m, between_grid_points(), o).duration;
    // A grid 8 times finer, on which the grid points themselves come close to the limit's
    // narrowest places.
    TrajectoryOptions fine = o;
    fine.grid_step /= 8.0;
    fine.grid_per_motion *= 8;
    const double reference = timed(m, between_grid_points(), fine).duration;
    INFO("duration " << duration << " s, on the finer grid " << reference << " s");
    CHECK(duration <= 1.03 * reference);
    CHECK(duration >= 0.97 * reference);
}

TEST_CASE("the dynamic torques scale as 1 / lambda^2 under a time dilation by lambda",
          "[trajectory][dynamics][torque]") {
    // xdot -> xdot / lambda, xddot -> xddot / lambda^2 (a uniform dilation of any timed
    // curve): tau - tau_static -> (tau - tau_static) / lambda^2, gravity and wrench kept.
    const Mechanism m = upright();
    const DynamicsModel model(m);
    DynamicsData data;
    const Pose p{5.5, 3.0, deg_to_rad(8.0)};
    const Eigen::Vector3d v(0.03, -0.02, 0.4), a(0.2, 0.35, -3.0), w(0.3, -1.0, 0.02), zero = Eigen::Vector3d::Zero();
    for (const ActuatingMode& mode : all_actuating_modes()) {
        const ModeTorques st = inverse_dynamics(model, data, p, zero, zero, w)[mode.number() - 1];
        const ModeTorques full = inverse_dynamics(model, data, p, v, a, w)[mode.number() - 1];
        if (!st.valid() || !full.valid()) continue;
        for (const double lambda : {1.3, 2.0, 7.5}) {
            const ModeTorques slow = inverse_dynamics(model, data, p, v / lambda, a / (lambda * lambda), w)[mode.number() - 1];
            REQUIRE(slow.valid());
            const Eigen::Vector3d expected = st.torque + (full.torque - st.torque) / (lambda * lambda);
            CHECK((slow.torque - expected).norm() <= 1e-9 * (1.0 + full.torque.norm()));
        }
    }
}

TEST_CASE("a path whose static torque exceeds the limit between the planner's checks is refused, naming the pose",
          "[trajectory][dynamics][torque]") {
    const Mechanism m = upright();
    const double limit = (*m.geometry().dynamics->max_torque)[0];
    try {
        timed(m, grazing_static_limit(), TrajectoryOptions{});
        FAIL("accepted");
    } catch (const Error& e) {
        INFO(e.what());
        REQUIRE(e.kind() == Error::Kind::InvalidInput);
        const std::string r = e.reason();
        CHECK(r.find("not slow-feasible") != std::string::npos);
        CHECK(r.find("mode 8") != std::string::npos);
        CHECK(r.find("actuator 1") != std::string::npos);
        // The named pose really needs more than the limit at rest: no timing keeps it.
        double x = 0, y = 0, phi = 0;
        REQUIRE(std::sscanf(r.c_str() + r.find("at (") + 4, "%lf, %lf, %lf", &x, &y, &phi) == 3);
        const DynamicsModel model(m);
        DynamicsData data;
        const ModeTorques st = static_torques(model, data, Pose{x, y, deg_to_rad(phi)}, ActuatingMode::from_number(8),
                                              Eigen::Vector3d::Zero());
        REQUIRE(st.valid());
        CHECK(std::abs(st.torque[0]) > limit);
    }
}

}  // namespace test_torque_margin
