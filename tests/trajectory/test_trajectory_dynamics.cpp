// The platform's velocity and acceleration and the full torques of a timed trajectory,
// checked against the samples themselves: finite differences of the poses, and the
// energy balance work of the torques = kinetic + potential energy + work on the payload.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "vam/io/trajectory_document.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_trajectory_dynamics {

using namespace vam;

namespace {

constexpr double kUnit = 0.05;

Geometry massive_geometry(std::optional<double> max_torque) {
    Geometry g;
    DynamicsParameters d;
    d.length_unit_m = kUnit;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.proximal.com = {{0.64, 0.64, 0.64}};
    d.distal.mass = {{0.2, 0.2, 0.2}};
    d.platform.mass = 0.5;
    d.payload.mass = 0.2;
    d.payload.offset = Eigen::Vector2d(0.5, 0.0);
    d.rotor_inertia = {{4.5e-4, 4.5e-4, 4.5e-4}};
    d.gravity = Eigen::Vector2d(0.0, -9.81);
    if (max_torque) d.max_torque = LegValues{{*max_torque, *max_torque, *max_torque}};
    g.dynamics = d;
    return g;
}

// A motion in mode 1, a switch, a motion in mode 8 (as test_trajectory.cpp's path).
ModePath hand_path(const Mechanism& m) {
    const ModeEvaluator ev(m);
    const Pose a{4.6, 2.6, deg_to_rad(12.0)}, b{5.2, 3.0, deg_to_rad(18.0)}, c{5.5, 2.7, deg_to_rad(22.0)};
    const ActuatingMode first = ActuatingMode::from_number(1), second = ActuatingMode::from_number(8);
    REQUIRE(ev.is_valid(a, first));
    REQUIRE(ev.is_valid(b, first));
    REQUIRE(ev.is_valid(b, second));
    REQUIRE(ev.is_valid(c, second));
    return ModePath{{{a, first}, {b, first}, {b, second}, {c, second}}};
}

TrajectoryOptions fast_options() {
    TrajectoryOptions o;
    o.dt = 0.002;
    o.max_velocity_deg_s = 200.0;
    o.max_acceleration_deg_s2 = 3000.0;
    o.switch_duration_s = 0.1;
    return o;
}

/// The payload wrench the trajectories below deliver.
const Eigen::Vector3d kWrench(0.5, -1.0, 0.02);

Trajectory timed(const Mechanism& m, const TrajectoryOptions& o) {
    PlanningSettings s;
    s.mechanism = m;
    s.payload_wrench = kWrench;
    return time_parameterize(s, hand_path(m), o);
}

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
Eigen::Vector3d pose_vec(const Pose& p) { return {p.x, p.y, p.phi}; }

}  // namespace

TEST_CASE("trajectory velocity and acceleration follow the sampled poses", "[trajectory][dynamics]") {
    const Mechanism m(massive_geometry(std::nullopt));
    const Trajectory tr = timed(m, fast_options());
    double peak_v = 0.0, peak_a = 0.0;
    for (const auto& s : tr.samples) {
        peak_v = std::max(peak_v, vec(s.velocity).cwiseAbs().maxCoeff());
        peak_a = std::max(peak_a, vec(s.acceleration).cwiseAbs().maxCoeff());
    }
    REQUIRE(peak_v > 0.0);
    REQUIRE(tr.samples.front().velocity == std::array<double, 3>{});
    REQUIRE(tr.samples.back().velocity == std::array<double, 3>{});
    int checked = 0, close_a = 0;
    for (std::size_t j = 1; j + 1 < tr.samples.size(); ++j) {
        const auto &a = tr.samples[j - 1], &b = tr.samples[j], &c = tr.samples[j + 1];
        const double h = c.t - b.t;
        if (a.mode != c.mode || std::abs(h - (b.t - a.t)) > 1e-9) continue;
        // x is C^1 along the curve: a central difference is within h * (sddot jump) of xdot.
        const Eigen::Vector3d v_fd = (pose_vec(c.pose) - pose_vec(a.pose)) / (2.0 * h);
        REQUIRE((v_fd - vec(b.velocity)).cwiseAbs().maxCoeff() <= h * peak_a + 1e-9);
        // xdot has kinks where sddot jumps: most samples agree closely, none grossly.
        const Eigen::Vector3d a_fd = (vec(c.velocity) - vec(a.velocity)) / (2.0 * h);
        const double err = (a_fd - vec(b.acceleration)).cwiseAbs().maxCoeff();
        REQUIRE(err <= 1.01 * peak_a);
        if (err <= 0.02 * peak_a) ++close_a;
        ++checked;
    }
    REQUIRE(checked > 100);
    REQUIRE(close_a > 0.9 * checked);
}

TEST_CASE("trajectory torques balance the energy of the sampled motion", "[trajectory][dynamics]") {
    const Mechanism m(massive_geometry(std::nullopt));
    TrajectoryOptions o = fast_options();
    // The torques jump where sddot does: the trapezoid rule's error there is O(dt) per jump.
    o.dt = 0.0005;
    const Trajectory tr = timed(m, o);
    REQUIRE(tr.dynamic_torques);
    REQUIRE_FALSE(tr.max_torque);
    const DynamicsModel model(m);
    DynamicsData data;
    const Eigen::Vector3d si(kUnit, kUnit, 1.0);
    // E_j = T_j + V_j + w . x_j; the torques' work from sample 0 to j must equal E_j - E_0.
    // V is the library's grad V integrated along the samples; T = 1/2 xdot^T M xdot.
    double work = 0.0, potential = 0.0, peak_t = 0.0, worst = 0.0, peak_energy = 0.0;
    for (std::size_t j = 1; j < tr.samples.size(); ++j) {
        const auto &p = tr.samples[j - 1], &s = tr.samples[j];
        const Eigen::Vector3d dx = (pose_vec(s.pose) - pose_vec(p.pose)).cwiseProduct(si);
        const Eigen::Vector3d g0 = *potential_gradient(model, data, p.pose), g1 = *potential_gradient(model, data, s.pose);
        potential += 0.5 * (g0 + g1).dot(dx);
        // q changes meaning at a switch, where the pose is still: no work there.
        if (p.mode == s.mode)
            for (int i = 0; i < 3; ++i) work += 0.5 * (p.torque[i] + s.torque[i]) * (s.q[i] - p.q[i]);
        const Eigen::Vector3d xd = vec(s.velocity).cwiseProduct(si);
        const double kinetic = 0.5 * xd.dot(*mass_matrix(model, data, s.pose, s.mode) * xd);
        const double payload = kWrench.dot((pose_vec(s.pose) - pose_vec(tr.samples.front().pose)).cwiseProduct(si));
        worst = std::max(worst, std::abs(work - (kinetic + potential + payload)));
        peak_energy = std::max({peak_energy, kinetic, std::abs(work)});
        peak_t = std::max(peak_t, vec(s.torque).cwiseAbs().maxCoeff());
    }
    REQUIRE(peak_t > 0.05);  // inertial torques dominate the static ones here
    REQUIRE(peak_energy > 0.0);
    INFO("worst " << worst << " of " << peak_energy);
    CHECK(worst <= 0.01 * peak_energy);

    // plan.json's summary: the peak |tau| of the samples, and the (absent) limit.
    const nlohmann::json j = io::trajectory_summary(tr, o);
    for (int i = 0; i < 3; ++i) {
        double peak = 0.0;
        for (const auto& s : tr.samples) peak = std::max(peak, std::abs(s.torque[i]));
        CHECK(j.at("max_abs_torque")[i].get<double>() == peak);
    }
    CHECK(j.at("limits").at("max_torque").is_null());
}

TEST_CASE("trajectory CSV: the new columns follow the old ones", "[trajectory][dynamics]") {
    const Mechanism plain;
    TrajectoryOptions o;
    PlanningSettings s;
    s.mechanism = plain;
    const Trajectory tr = time_parameterize(s, hand_path(plain), o);
    REQUIRE_FALSE(tr.dynamic_torques);
    REQUIRE_FALSE(tr.has_torques());
    const std::string csv = io::trajectory_csv(plain, tr);
    CHECK(csv.substr(0, csv.find('\n')) ==
          "t,x,y,phi_deg,mode,q1,q2,q3,alpha1,alpha2,alpha3,delta1,delta2,delta3,xd,yd,phid_deg_s,xdd,ydd,phidd_deg_s2,"
          "drive1,drive2,drive3");
    const nlohmann::json j = io::trajectory_summary(tr, o);
    CHECK_FALSE(j.contains("max_abs_torque"));
    CHECK_FALSE(j.at("limits").contains("max_torque"));
    for (const auto& sample : tr.samples) CHECK(sample.torque == std::array<double, 3>{});

    const Mechanism massive(massive_geometry(3.0));
    s.mechanism = massive;
    const Trajectory td = time_parameterize(s, hand_path(massive), o);
    const std::string with = io::trajectory_csv(massive, td);
    CHECK(with.substr(0, with.find('\n')) == "t,x,y,phi_deg,mode,q1,q2,q3,alpha1,alpha2,alpha3,delta1,delta2,delta3,"
                                             "tau1,tau2,tau3,xd,yd,phid_deg_s,xdd,ydd,phidd_deg_s2,drive1,drive2,drive3");
    CHECK(io::trajectory_summary(td, o).at("limits").at("max_torque") == nlohmann::json({3.0, 3.0, 3.0}));
}

}  // namespace test_trajectory_dynamics
