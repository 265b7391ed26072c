// Energy balance along smooth motions, and what inverse dynamics reports where the
// torques do not exist.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dynamics_reference.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_dynamics_energy {

using namespace vam;

namespace {

// x(t) = x0 + d1 t + d2 t^2 + d3 t^3 on [0, 1] s, SI units.
struct Cubic {
    Eigen::Vector3d x0, d1, d2, d3;
    Eigen::Vector3d x(double t) const { return x0 + t * (d1 + t * (d2 + t * d3)); }
    Eigen::Vector3d xdot(double t) const { return d1 + t * (2.0 * d2 + 3.0 * t * d3); }
    Eigen::Vector3d xddot(double t) const { return 2.0 * d2 + 6.0 * t * d3; }
};

Cubic random_cubic(std::mt19937& rng, const Pose& start, double unit) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Eigen::Vector3d scale(0.05 * unit, 0.05 * unit, 0.02);
    auto coefficient = [&]() -> Eigen::Vector3d {
        const double a = u(rng), b = u(rng), c = u(rng);
        return Eigen::Vector3d(a, b, c).cwiseProduct(scale);
    };
    return {Eigen::Vector3d(start.x * unit, start.y * unit, start.phi), coefficient(), coefficient(), coefficient()};
}

// Actuator power tau . K xdot at time t in every mode; false if a mode is not valid there.
bool powers(const Mechanism& m, const DynamicsModel& model, DynamicsData& data, const Cubic& path, double t,
            const Eigen::Vector3d& w, std::array<double, 8>& out) {
    const double unit = model.length_unit();
    const Pose pose = test::pose_from_si(path.x(t), unit);
    const auto& all = inverse_dynamics(model, data, pose, path.xdot(t), path.xddot(t), w);
    Posture q;
    if (!inverse_kinematics(m, pose, q)) return false;
    for (ActuatingMode mode : all_actuating_modes()) {
        const auto k = actuated_rates_jacobian(m, q, mode);
        const ModeTorques& tau = all[mode.number() - 1];
        if (!k || !tau.valid() || singularity_report(m, q, mode, m.characteristic_length()).parallel < 0.05) return false;
        const Eigen::Vector3d qdot = *k * Eigen::Vector3d(1.0 / unit, 1.0 / unit, 1.0).asDiagonal() * path.xdot(t);
        out[mode.number() - 1] = tau.torque.dot(qdot);
    }
    return true;
}

void check_energy_balance(const Geometry& geometry, double unit, unsigned seed) {
    std::mt19937 rng(seed);
    const Mechanism m(geometry);
    const DynamicsParameters d = test::random_dynamics_parameters(rng, geometry.drive, unit);
    const DynamicsModel model(m, d);
    DynamicsData data;
    std::uniform_real_distribution<double> uw(-2.0, 2.0);
    int checked = 0;
    for (const Pose& start : test::interior_poses(m, 24, seed)) {
        const Cubic path = random_cubic(rng, start, unit);
        const Eigen::Vector3d w(uw(rng), uw(rng), 0.1 * uw(rng));
        // Simpson's rule on the actuator power, every mode at once.
        const int n = 1000;
        std::array<double, 8> work{}, magnitude{}, p{};
        bool valid = true;
        for (int s = 0; s <= n && valid; ++s) {
            valid = powers(m, model, data, path, double(s) / n, w, p);
            const double weight = (s == 0 || s == n ? 1.0 : s % 2 ? 4.0 : 2.0) / (3.0 * n);
            for (int k = 0; k < 8; ++k) {
                work[k] += weight * p[k];
                magnitude[k] += weight * std::abs(p[k]);
            }
        }
        if (!valid) continue;
        ++checked;
        const double dv = test::potential_energy(m, d, path.x(1.0)) - test::potential_energy(m, d, path.x(0.0));
        const double dw = w.dot(path.x(1.0) - path.x(0.0));  // work the platform delivers
        for (ActuatingMode mode : all_actuating_modes()) {
            const double dt = test::kinetic_energy_fd(m, d, mode, path.x(1.0), path.xdot(1.0)) -
                              test::kinetic_energy_fd(m, d, mode, path.x(0.0), path.xdot(0.0));
            INFO("mode " << mode.number() << " start " << start.x << ", " << start.y << ", " << start.phi);
            const double k = mode.number() - 1;
            CHECK(std::abs(work[k] - (dt + dv + dw)) <= 1e-7 * (magnitude[k] + std::abs(dt) + std::abs(dv)));
        }
    }
    INFO("paths checked: " << checked);
    CHECK(checked >= 4);
}

}  // namespace

TEST_CASE("dynamics: actuator work equals the change of kinetic and potential energy (relative drive)", "[dynamics]") {
    check_energy_balance(Geometry{}, 0.05, 31);
}

TEST_CASE("dynamics: actuator work equals the change of kinetic and potential energy (parallelogram drive)",
          "[dynamics]") {
    Geometry g;
    g.drive = DriveModel::Parallelogram;
    check_energy_balance(g, 0.05, 32);
    g.working_mode = WorkingMode::parse("-+-");
    check_energy_balance(g, 1.0, 33);
}

TEST_CASE("dynamics: a parallel singularity is reported in its mode, never as NaN", "[dynamics]") {
    // At P = O, phi = 0 each C_i lies on the line O A_i: the three force lines A_iC_i of
    // mode 8 under the relative drive meet at O.
    std::mt19937 rng(41);
    const Mechanism m;
    const DynamicsModel model(m, test::random_dynamics_parameters(rng, DriveModel::Relative, 0.05));
    DynamicsData data;
    const Pose centre{5.0, 5.0 / std::sqrt(3.0), 0.0};
    const auto& all = inverse_dynamics(model, data, centre, Eigen::Vector3d(0.01, 0.02, 0.3),
                                       Eigen::Vector3d(0.1, 0.0, 1.0), Eigen::Vector3d(1.0, 2.0, 0.1));
    CHECK(all[7].status == DynamicsStatus::ParallelSingularity);
    CHECK(all[7].torque == Eigen::Vector3d::Zero());
    CHECK(all[0].valid());
    for (const ModeTorques& t : all) CHECK(t.torque.allFinite());
    CHECK(static_torques(model, data, centre, ActuatingMode::from_number(8), Eigen::Vector3d(1.0, 0.0, 0.0)).status ==
          DynamicsStatus::ParallelSingularity);
    // M exists there: only J does not.
    CHECK(mass_matrix(model, data, centre, ActuatingMode::from_number(8)).has_value());
}

TEST_CASE("dynamics: serial singularities and unreachable poses are reported in every mode", "[dynamics]") {
    std::mt19937 rng(42);
    const Mechanism m;
    const DynamicsModel model(m, test::random_dynamics_parameters(rng, DriveModel::Relative, 1.0));
    DynamicsData data;
    // Leg 1 fully stretched: C_1 = (6, 0) exactly.
    const Pose stretched{8.5, 5.0 / (2.0 * std::sqrt(3.0)), 0.0};
    Posture q;
    REQUIRE(inverse_kinematics(m, stretched, q));
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    for (const ModeTorques& t : inverse_dynamics(model, data, stretched, zero, zero, Eigen::Vector3d(1.0, 0.0, 0.0))) {
        CHECK(t.status == DynamicsStatus::SerialSingularity);
        CHECK(t.torque == zero);
    }
    CHECK_FALSE(mass_matrix(model, data, stretched, ActuatingMode{}));
    for (const Pose& far : {Pose{100.0, 0.0, 0.0}, Pose{std::nan(""), 1.0, 0.0}}) {
        for (const ModeTorques& t : inverse_dynamics(model, data, far, zero, zero, zero)) {
            CHECK(t.status == DynamicsStatus::Unreachable);
            CHECK(t.torque == zero);
        }
        CHECK_FALSE(coriolis_vector(model, data, far, zero, ActuatingMode{}));
        CHECK_FALSE(potential_gradient(model, data, far));
    }
}

TEST_CASE("dynamics: without a dynamics object the model is massless", "[dynamics]") {
    const Mechanism m;
    const DynamicsModel model(m);
    DynamicsData data;
    const Pose pose{5.0, 3.0, 0.2};
    const auto mm = mass_matrix(model, data, pose, ActuatingMode{});
    REQUIRE(mm);
    CHECK(mm->isZero(0.0));
    const Eigen::Vector3d w(1.0, -2.0, 0.5);
    Posture q;
    REQUIRE(inverse_kinematics(m, pose, q));
    const Eigen::Vector3d expected = kinematic_jacobian(m, q, ActuatingMode{})->transpose() * w;
    const ModeTorques t = static_torques(model, data, pose, ActuatingMode{}, w);
    REQUIRE(t.valid());
    CHECK((t.torque - expected).norm() <= 1e-12 * expected.norm());
}

}  // namespace test_dynamics_energy
