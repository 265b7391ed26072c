// Torque-limited timing: every sample within the limit (by the library's torques and by
// torques recomputed here from finite differences of the samples), the duration against
// an independent forward-backward integration on a straight line, a heavier payload never
// faster, and a clear error where the static load alone exceeds the limit.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace test_torque_timing {

using namespace vam;

namespace {

constexpr double kUnit = 0.05;

Geometry massive_geometry(double max_torque, double payload_mass, Eigen::Vector2d gravity) {
    Geometry g;
    DynamicsParameters d;
    d.length_unit_m = kUnit;
    d.proximal.mass = {{0.25, 0.25, 0.25}};
    d.distal.mass = {{0.2, 0.2, 0.2}};
    d.platform.mass = 0.5;
    d.payload.mass = payload_mass;
    d.payload.offset = Eigen::Vector2d(0.5, 0.0);
    d.rotor_inertia = {{4.5e-4, 4.5e-4, 4.5e-4}};
    d.gravity = gravity;
    d.max_torque = LegValues{{max_torque, max_torque, max_torque}};
    g.dynamics = d;
    return g;
}

const Pose kA{4.6, 2.6, deg_to_rad(12.0)}, kB{5.2, 3.0, deg_to_rad(18.0)}, kC{5.5, 2.7, deg_to_rad(22.0)};
const ActuatingMode kMode1 = ActuatingMode::from_number(1), kMode8 = ActuatingMode::from_number(8);

// Joint limits far beyond what the torques allow: the torque limit alone binds.
TrajectoryOptions torque_bound_options() {
    TrajectoryOptions o;
    o.dt = 0.001;
    o.max_velocity_deg_s = 1e5;
    o.max_acceleration_deg_s2 = 1e7;
    o.switch_duration_s = 0.05;
    return o;
}

Trajectory timed(const Mechanism& m, const ModePath& path, const TrajectoryOptions& o,
                 const std::optional<Eigen::Vector3d>& wrench = std::nullopt) {
    PlanningSettings s;
    s.mechanism = m;
    s.payload_wrench = wrench;
    return time_parameterize(s, path, o);
}

Eigen::Vector3d pose_si(const Pose& p) { return {p.x * kUnit, p.y * kUnit, p.phi}; }

// Minimum time along the straight line a -> b in one mode under |tau_i| <= limit, by
// forward-backward integration of sigma on a fine grid (sigma in [0, 1], x = a + sigma (b - a)):
// -f (limit + C) <= A u + B v <= f (limit - C), tau = A u + B v + C with v = sigmadot^2, u = sigmaddot, from three inverse-dynamics calls.
double line_time(const Mechanism& m, const Pose& a, const Pose& b, ActuatingMode mode, double limit, double fraction,
                 int n) {
    const DynamicsModel model(m);
    DynamicsData data;
    const Eigen::Vector3d d = pose_si(b) - pose_si(a), zero = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> A(n + 1), B(n + 1), C(n + 1);
    for (int k = 0; k <= n; ++k) {
        const double sg = double(k) / n;
        const Pose p{a.x + sg * (b.x - a.x), a.y + sg * (b.y - a.y), a.phi + sg * (b.phi - a.phi)};
        C[k] = inverse_dynamics(model, data, p, zero, zero, zero)[mode.number() - 1].torque;
        A[k] = inverse_dynamics(model, data, p, zero, d, zero)[mode.number() - 1].torque - C[k];
        B[k] = inverse_dynamics(model, data, p, d, zero, zero)[mode.number() - 1].torque - C[k];
    }
    // The extreme u allowed at grid point k with sigmadot^2 = v; NaN-free: empty sets give lo > hi.
    auto bounds = [&](int k, double v, double& lo, double& hi) {
        lo = -1e30;
        hi = 1e30;
        for (int i = 0; i < 3; ++i) {
            // The safety fraction of what the static load leaves, as the timing applies it.
            const double r0 = -fraction * (limit + C[k][i]) - B[k][i] * v;
            const double r1 = fraction * (limit - C[k][i]) - B[k][i] * v;
            if (A[k][i] > 0) lo = std::max(lo, r0 / A[k][i]), hi = std::min(hi, r1 / A[k][i]);
            else lo = std::max(lo, r1 / A[k][i]), hi = std::min(hi, r0 / A[k][i]);
        }
    };
    const double h = 1.0 / n;
    std::vector<double> back(n + 1, 0.0), fwd(n + 1, 0.0);
    for (int k = n; k > 0; --k) {  // decelerate as hard as allowed into the end
        double lo, hi;
        bounds(k, back[k], lo, hi);
        back[k - 1] = lo <= hi ? std::max(0.0, back[k] - 2.0 * h * lo) : 0.0;
    }
    for (int k = 0; k < n; ++k) {  // accelerate as hard as allowed, below the backward curve
        double lo, hi;
        bounds(k, fwd[k], lo, hi);
        fwd[k + 1] = std::min(back[k + 1], std::max(0.0, fwd[k] + 2.0 * h * hi));
    }
    double t = 0.0;
    for (int k = 0; k < n; ++k) t += 2.0 * h / (std::sqrt(fwd[k]) + std::sqrt(fwd[k + 1]));
    return t;
}

}  // namespace

TEST_CASE("a torque-limited trajectory stays within the limit, by its torques and by finite differences",
          "[trajectory][dynamics][torque]") {
    const double limit = 2.5;
    const Mechanism m(massive_geometry(limit, 0.2, Eigen::Vector2d(0.0, -9.81)));
    const ModePath path{{{kA, kMode1}, {kB, kMode1}, {kB, kMode8}, {kC, kMode8}}};
    const Trajectory tr = timed(m, path, torque_bound_options());
    REQUIRE(tr.max_torque);
    double peak = 0.0;
    for (const auto& s : tr.samples)
        for (double t : s.torque) {
            REQUIRE(std::abs(t) <= limit);
            peak = std::max(peak, std::abs(t));
        }
    CHECK(peak > 0.9 * limit);  // the limit binds: near time-optimal

    // Independent: torques from central differences of the sampled poses.
    const DynamicsModel model(m);
    DynamicsData data;
    int checked = 0, within = 0;
    double fd_peak = 0.0;
    for (std::size_t j = 1; j + 1 < tr.samples.size(); ++j) {
        const auto &a = tr.samples[j - 1], &b = tr.samples[j], &c = tr.samples[j + 1];
        const double h = c.t - b.t;
        if (a.mode != c.mode || std::abs(h - (b.t - a.t)) > 1e-9) continue;
        const Eigen::Vector3d v = (pose_si(c.pose) - pose_si(a.pose)) / (2 * h);
        const Eigen::Vector3d acc = (pose_si(c.pose) - 2 * pose_si(b.pose) + pose_si(a.pose)) / (h * h);
        const ModeTorques& t = inverse_dynamics(model, data, b.pose, v, acc, Eigen::Vector3d::Zero())[b.mode.number() - 1];
        REQUIRE(t.valid());
        const double worst = t.torque.cwiseAbs().maxCoeff();
        fd_peak = std::max(fd_peak, worst);
        if (worst <= 1.02 * limit) ++within;
        ++checked;
    }
    REQUIRE(checked > 100);
    CHECK(within >= 0.97 * checked);  // the rest: samples astride a jump of sddot
    CHECK(fd_peak > 0.9 * limit);
}

TEST_CASE("torque-limited timing is time-optimal against forward-backward integration",
          "[trajectory][dynamics][torque]") {
    const double limit = 0.3;
    const Mechanism m(massive_geometry(limit, 0.2, Eigen::Vector2d::Zero()));
    const Pose b{5.3, 3.1, deg_to_rad(20.0)};
    const TrajectoryOptions o = torque_bound_options();
    const Trajectory tr = timed(m, ModePath{{{kA, kMode1}, {b, kMode1}}}, o);
    const double reference = line_time(m, kA, b, kMode1, limit, o.limit_fraction, 20000);
    INFO("tool " << tr.duration << " s, reference " << reference << " s");
    REQUIRE(reference > 0.0);
    CHECK(tr.duration == Approx(reference).epsilon(0.03));
    CHECK(tr.duration >= 0.99 * reference);
}

TEST_CASE("a heavier payload never gives a shorter torque-limited trajectory", "[trajectory][dynamics][torque]") {
    const ModePath path{{{kA, kMode1}, {kB, kMode1}, {kB, kMode8}, {kC, kMode8}}};
    double previous = 0.0;
    for (const double mass : {0.0, 0.2, 0.4, 0.6}) {
        const Trajectory tr = timed(Mechanism(massive_geometry(2.5, mass, Eigen::Vector2d(0.0, -9.81))), path,
                                    torque_bound_options());
        INFO("payload " << mass << " kg: " << tr.duration << " s");
        CHECK(tr.duration >= previous);
        previous = tr.duration;
    }
}

TEST_CASE("a path whose static load exceeds the torque limit is invalid input naming it",
          "[trajectory][dynamics][torque]") {
    const Mechanism m(massive_geometry(0.4, 0.2, Eigen::Vector2d::Zero()));
    const TrajectoryOptions o = torque_bound_options();
    try {
        timed(m, ModePath{{{kA, kMode1}, {kB, kMode1}}}, o, Eigen::Vector3d(0.0, -200.0, 0.0));
        FAIL("accepted");
    } catch (const Error& e) {
        INFO(e.what());
        CHECK(e.kind() == Error::Kind::InvalidInput);
        // The payload wrench is the settings' own, so the curve check names the static torques.
        CHECK(e.reason().find("static torques") != std::string::npos);
        CHECK(e.reason().find("mode 1") != std::string::npos);
        CHECK(e.reason().find("actuators' limit") != std::string::npos);
    }
}

TEST_CASE("with a jerk limit too, every sample stays within the torque limit", "[trajectory][dynamics][torque][sweep]") {
    const double limit = 2.5;
    const Mechanism m(massive_geometry(limit, 0.2, Eigen::Vector2d(0.0, -9.81)));
    TrajectoryOptions o = torque_bound_options();
    o.max_jerk_deg_s3 = 2e5;
    const Trajectory tr = timed(m, ModePath{{{kA, kMode1}, {kB, kMode1}, {kB, kMode8}, {kC, kMode8}}}, o);
    double peak = 0.0;
    for (const auto& s : tr.samples)
        for (double t : s.torque) peak = std::max(peak, std::abs(t));
    CHECK(peak <= limit);
    CHECK(peak > 0.2 * limit);  // the jerk limit binds first here
}

}  // namespace test_torque_timing
