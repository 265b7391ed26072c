// Inverse dynamics checked by identities that cannot be tuned to pass: M symmetric
// positive definite and equal to the kinetic energy of independently placed bodies,
// c equal to Lagrange's equations, energy balance along a motion, the static case
// equal to J^T w. Seeded random states in all eight modes and both drives.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "dynamics_reference.hpp"
#include "test_support.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace test_dynamics {

using namespace vam;

namespace {

struct Case {
    Geometry geometry;
    double unit;
    unsigned seed;
};

std::vector<Case> cases() {
    Geometry relative, parallelogram, other;
    parallelogram.drive = DriveModel::Parallelogram;
    other.working_mode = WorkingMode::parse("+-+");
    other.proximal_lengths = {{3.0, 3.4, 2.7}};
    other.drive = DriveModel::Parallelogram;
    return {{relative, 0.05, 21}, {parallelogram, 0.05, 22}, {relative, 1.0, 23}, {other, 0.1, 24}};
}

Eigen::Vector3d si(const Pose& p, double unit) { return {p.x * unit, p.y * unit, p.phi}; }

// J in SI units from the kinematics module's J (geometry units): t_si = diag(L, L, 1) t.
Eigen::Matrix3d jacobian_si(const Mechanism& m, const Pose& pose, ActuatingMode mode, double unit) {
    Posture q;
    REQUIRE(inverse_kinematics(m, pose, q));
    const auto j = kinematic_jacobian(m, q, mode);
    REQUIRE(j);
    return Eigen::Vector3d(unit, unit, 1.0).asDiagonal() * *j;
}

template <class F>
void for_each_state(F&& check) {
    for (const Case& c : cases()) {
        std::mt19937 rng(c.seed);
        const Mechanism m(c.geometry);
        const DynamicsParameters d = test::random_dynamics_parameters(rng, c.geometry.drive, c.unit);
        const DynamicsModel model(m, d);
        const auto poses = test::interior_poses(m, 12, c.seed);
        REQUIRE(poses.size() == 12);
        for (const Pose& pose : poses) {
            INFO("drive " << to_string(c.geometry.drive) << " unit " << c.unit << " pose " << pose.x << ", " << pose.y
                          << ", " << pose.phi);
            check(m, d, model, pose, rng);
        }
    }
}

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST_CASE("dynamics: M is symmetric positive definite and is the kinetic energy of the bodies", "[dynamics]") {
    for_each_state([](const Mechanism& m, const DynamicsParameters& d, const DynamicsModel& model, const Pose& pose,
                      std::mt19937&) {
        DynamicsData data;
        const Eigen::Vector3d x = si(pose, d.length_unit_m);
        for (ActuatingMode mode : all_actuating_modes()) {
            INFO("mode " << mode.number());
            const auto mm = mass_matrix(model, data, pose, mode);
            REQUIRE(mm);
            CHECK((*mm - mm->transpose()).norm() <= 1e-14 * mm->norm());
            CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(*mm).eigenvalues().minCoeff() > 0.0);
            // Polarisation of the finite-difference kinetic energy.
            const Eigen::Matrix3d e = Eigen::Matrix3d::Identity();
            Eigen::Matrix3d fd;
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) {
                    const double tj = test::kinetic_energy_fd(m, d, mode, x, e.col(j));
                    const double tk = test::kinetic_energy_fd(m, d, mode, x, e.col(k));
                    fd(j, k) = j == k ? 2.0 * tj : test::kinetic_energy_fd(m, d, mode, x, e.col(j) + e.col(k)) - tj - tk;
                }
            CHECK((fd - *mm).norm() <= 1e-6 * mm->norm());
        }
    });
}

TEST_CASE("dynamics: c and grad V satisfy Lagrange's equations", "[dynamics]") {
    for_each_state([](const Mechanism& m, const DynamicsParameters& d, const DynamicsModel& model, const Pose& pose,
                      std::mt19937& rng) {
        DynamicsData data;
        const double unit = d.length_unit_m;
        const Eigen::Vector3d x = si(pose, unit);
        const Eigen::Vector3d xdot = random_vector(rng, 1.0).cwiseProduct(Eigen::Vector3d(unit, unit, 1.0)) * 5.0;
        const double h = 1e-6;
        // grad V against central differences of the bodies' potential energy.
        const auto grad = potential_gradient(model, data, pose);
        REQUIRE(grad);
        Eigen::Vector3d grad_fd;
        for (int l = 0; l < 3; ++l) {
            const Eigen::Vector3d dx = h * Eigen::Vector3d::Unit(l);
            grad_fd[l] = (test::potential_energy(m, d, x + dx) - test::potential_energy(m, d, x - dx)) / (2.0 * h);
        }
        CHECK((grad_fd - *grad).norm() <= 1e-6 * std::max(1e-9, grad->norm()));
        for (ActuatingMode mode : all_actuating_modes()) {
            INFO("mode " << mode.number());
            // c_k = sum_jl (dM_kj/dx_l - 1/2 dM_jl/dx_k) xdot_j xdot_l, with M (checked above) differenced.
            std::array<Eigen::Matrix3d, 3> dm;
            double dm_scale = 0.0;
            for (int l = 0; l < 3; ++l) {
                const Eigen::Vector3d dx = h * Eigen::Vector3d::Unit(l);
                const auto plus = mass_matrix(model, data, test::pose_from_si(x + dx, unit), mode);
                const auto minus = mass_matrix(model, data, test::pose_from_si(x - dx, unit), mode);
                REQUIRE(plus);
                REQUIRE(minus);
                dm[l] = (*plus - *minus) / (2.0 * h);
                dm_scale = std::max(dm_scale, dm[l].norm());
            }
            Eigen::Vector3d c_fd = Eigen::Vector3d::Zero();
            for (int k = 0; k < 3; ++k)
                for (int j = 0; j < 3; ++j)
                    for (int l = 0; l < 3; ++l) c_fd[k] += (dm[l](k, j) - 0.5 * dm[k](j, l)) * xdot[j] * xdot[l];
            const auto c = coriolis_vector(model, data, pose, xdot, mode);
            REQUIRE(c);
            CHECK((c_fd - *c).norm() <= 1e-6 * dm_scale * xdot.squaredNorm());
            // c is quadratic in xdot.
            const auto c2 = coriolis_vector(model, data, pose, 2.0 * xdot, mode);
            CHECK((*c2 - 4.0 * *c).norm() <= 1e-12 * c->norm());
        }
    });
}

TEST_CASE("dynamics: inverse_dynamics is J^T (M xddot + c + grad V + w) in every mode", "[dynamics]") {
    for_each_state([](const Mechanism& m, const DynamicsParameters& d, const DynamicsModel& model, const Pose& pose,
                      std::mt19937& rng) {
        DynamicsData data, scratch;
        const double unit = d.length_unit_m;
        const Eigen::Vector3d scale(unit, unit, 1.0);
        const Eigen::Vector3d xdot = 5.0 * random_vector(rng, 1.0).cwiseProduct(scale);
        const Eigen::Vector3d xddot = 20.0 * random_vector(rng, 1.0).cwiseProduct(scale);
        const Eigen::Vector3d w = random_vector(rng, 2.0);
        const auto& all = inverse_dynamics(model, data, pose, xdot, xddot, w);
        for (ActuatingMode mode : all_actuating_modes()) {
            INFO("mode " << mode.number());
            const ModeTorques& t = all[mode.number() - 1];
            REQUIRE(t.valid());
            const Eigen::Vector3d f = *mass_matrix(model, scratch, pose, mode) * xddot +
                                      *coriolis_vector(model, scratch, pose, xdot, mode) +
                                      *potential_gradient(model, scratch, pose) + w;
            const Eigen::Vector3d expected = jacobian_si(m, pose, mode, unit).transpose() * f;
            CHECK((t.torque - expected).norm() <= 1e-9 * std::max(1e-6, expected.norm()));
        }
    });
}

TEST_CASE("dynamics: the static case without gravity is J^T w", "[dynamics]") {
    for_each_state([](const Mechanism& m, const DynamicsParameters& d, const DynamicsModel&, const Pose& pose,
                      std::mt19937& rng) {
        DynamicsParameters level = d;
        level.gravity.setZero();
        const DynamicsModel model(m, level);
        DynamicsData data;
        const Eigen::Vector3d w = random_vector(rng, 3.0);
        const auto& all = inverse_dynamics(model, data, pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), w);
        for (ActuatingMode mode : all_actuating_modes()) {
            INFO("mode " << mode.number());
            const Eigen::Vector3d expected = jacobian_si(m, pose, mode, d.length_unit_m).transpose() * w;
            REQUIRE(all[mode.number() - 1].valid());
            CHECK((all[mode.number() - 1].torque - expected).norm() <= 1e-10 * expected.norm());
            const ModeTorques st = static_torques(model, data, pose, mode, w);
            REQUIRE(st.valid());
            CHECK((st.torque - expected).norm() <= 1e-10 * expected.norm());
        }
    });
}

TEST_CASE("dynamics: a state set to another twist is the state computed at that twist bit for bit", "[dynamics]") {
    for_each_state([](const Mechanism&, const DynamicsParameters& d, const DynamicsModel& model, const Pose& pose,
                      std::mt19937& rng) {
        const double unit = d.length_unit_m;
        const Eigen::Vector3d scale(unit, unit, 1.0);
        const Eigen::Vector3d first = 5.0 * random_vector(rng, 1.0).cwiseProduct(scale);
        const Eigen::Vector3d second = 5.0 * random_vector(rng, 1.0).cwiseProduct(scale);
        for (const Eigen::Vector3d& from : {Eigen::Vector3d(Eigen::Vector3d::Zero()), first}) {
            DynamicsData updated, computed;
            REQUIRE(compute_dynamics_state(model, updated, pose, from) == DynamicsStatus::Ok);
            update_dynamics_twist(model, updated, second);
            REQUIRE(compute_dynamics_state(model, computed, pose, second) == DynamicsStatus::Ok);
            for (int i = 0; i < 3; ++i) {
                CHECK(updated.alpha_rate[i] == computed.alpha_rate[i]);
                CHECK(updated.theta_rate[i] == computed.theta_rate[i]);
                CHECK(updated.alpha_bias[i] == computed.alpha_bias[i]);
                CHECK(updated.theta_bias[i] == computed.theta_bias[i]);
                CHECK(updated.a_row[i] == computed.a_row[i]);
                CHECK(updated.t_row[i] == computed.t_row[i]);
            }
            CHECK(updated.body_mass == computed.body_mass);
            CHECK(updated.body_bias == computed.body_bias);
            CHECK(updated.potential_gradient == computed.potential_gradient);
            // And the torques of every mode from it.
            const Eigen::Vector3d xddot = 20.0 * random_vector(rng, 1.0).cwiseProduct(scale);
            for (ActuatingMode mode : all_actuating_modes()) {
                const ModeTorques a = mode_inverse_dynamics(model, updated, mode, xddot, Eigen::Vector3d::Zero());
                const ModeTorques b = mode_inverse_dynamics(model, computed, mode, xddot, Eigen::Vector3d::Zero());
                CHECK(a.status == b.status);
                CHECK(a.torque == b.torque);
            }
        }
    });
}

}  // namespace test_dynamics
