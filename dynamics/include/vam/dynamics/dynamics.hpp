#pragma once
// Rigid-body dynamics of the VAM (docs/conventions.md section 11; docs/dynamics.md):
// an immutable DynamicsModel, a DynamicsData scratch, and free functions.
//
// Units: the pose is a vam::Pose as everywhere in the library (geometry units, radians);
// every rate, acceleration, force, torque and matrix below is SI, in the task
// coordinates x = (x, y, phi) in metres and radians (x = pose.x * length_unit_m).
// tau = J^T (M xddot + c(x, xdot) + grad V + w), with J = K^-1 in these units and w the
// wrench (Fx, Fy, Mz at P) that the platform delivers.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/dynamics_parameters.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam {

/// Why a mode's torques are, or are not, defined at a state.
enum class DynamicsStatus {
    Ok,
    Unreachable,          ///< the pose is not reachable
    SerialSingularity,    ///< some leg has A_i, B_i, C_i aligned: its joint rates do not exist (every mode)
    ParallelSingularity,  ///< det K = 0 in this mode: J does not exist, torques are unbounded
};

/// Torques on the three actuated coordinates of one mode, N m, counter-clockwise
/// positive; zero (never NaN) unless status is Ok.
struct ModeTorques {
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    DynamicsStatus status = DynamicsStatus::Unreachable;
    bool valid() const noexcept { return status == DynamicsStatus::Ok; }
};

/// One body of a leg: a point A_i + beta r1 + gamma r2 (r1 = B_i - A_i, r2 = C_i - B_i)
/// carrying `mass`, and an angular velocity mu alpha_dot + nu theta_dot carrying `inertia`.
struct LegBody {
    double mass = 0.0, inertia = 0.0;
    double beta = 0.0, gamma = 0.0;
    double mu = 0.0, nu = 0.0;
};

/// The mechanism with its inertial parameters resolved (defaults applied) in SI units.
/// Immutable and cheap to copy; built once, used by every call.
class DynamicsModel {
public:
    /// The geometry's dynamics object, or all-zero parameters when it has none.
    explicit DynamicsModel(const Mechanism& mechanism);
    /// Validates `parameters` against the mechanism's drive; throws vam::Error.
    DynamicsModel(const Mechanism& mechanism, const DynamicsParameters& parameters);

    const Mechanism& mechanism() const noexcept { return mechanism_; }
    const DynamicsParameters& parameters() const noexcept { return parameters_; }
    double length_unit() const noexcept { return parameters_.length_unit_m; }

    /// Per leg: the proximal rod, the distal rod, the parallelogram's crank and coupler.
    static constexpr int kBodiesPerLeg = 4;
    const std::array<LegBody, kBodiesPerLeg>& leg_bodies(int leg) const noexcept { return leg_bodies_[leg]; }
    double platform_mass() const noexcept { return parameters_.platform.mass; }  ///< kg
    double platform_inertia() const noexcept { return platform_inertia_; }        ///< kg m^2, default applied
    const PayloadInertia& payload() const noexcept { return parameters_.payload; }
    double rotor_inertia(int leg) const noexcept { return parameters_.rotor_inertia[leg]; }
    const Eigen::Vector2d& gravity() const noexcept { return parameters_.gravity; }

private:
    Mechanism mechanism_;
    DynamicsParameters parameters_;
    std::array<std::array<LegBody, kBodiesPerLeg>, 3> leg_bodies_{};
    double platform_inertia_ = 0.0;
};

/// Per-state workspace, filled by the functions below. Reuse one per thread: no call allocates.
struct DynamicsData {
    Posture posture;
    /// Per leg, SI: r1 = B - A, r2 = C - B, u = C - P; s = r1 x r2.
    std::array<Eigen::Vector2d, 3> r1, r2, u;
    std::array<double, 3> s{};
    /// Rows of the leg's velocity equations: alpha_dot = a_row xdot, theta_dot = t_row xdot,
    /// theta the absolute direction of B_iC_i.
    std::array<Eigen::RowVector3d, 3> a_row, t_row;
    /// Joint rates, and the joint accelerations when xddot = 0 (the velocity-product terms).
    std::array<double, 3> alpha_rate{}, theta_rate{}, alpha_bias{}, theta_bias{};
    /// Every body but the rotors: mass matrix, Coriolis/centrifugal vector, grad V.
    Eigen::Matrix3d body_mass = Eigen::Matrix3d::Zero();
    Eigen::Vector3d body_bias = Eigen::Vector3d::Zero(), potential_gradient = Eigen::Vector3d::Zero();
    std::array<ModeTorques, 8> torques;  ///< inverse_dynamics() results, index = mode number - 1
};

/// The row k with q_a_dot = k xdot of leg i's actuated coordinate in `mode` (a row of
/// K in SI units) and that coordinate's acceleration when xddot = 0; needs the state
/// of DynamicsData already computed.
struct ActuatedRow {
    Eigen::RowVector3d row;
    double bias = 0.0;
};
ActuatedRow actuated_row(const DynamicsModel& model, const DynamicsData& data, int leg, Actuation actuation);

/// Fills data for the state (pose, twist); returns Ok, Unreachable or SerialSingularity.
DynamicsStatus compute_dynamics_state(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                      const Eigen::Vector3d& twist);
/// `data`, filled by compute_dynamics_state (which returned Ok) at some pose and twist, set
/// to the same pose at `twist`: only the twist's terms are computed again (the joint rates,
/// the velocity-product terms, body_bias), and every value is the one
/// compute_dynamics_state(model, data, pose, twist) gives. About half its cost: no inverse
/// kinematics, no mass matrix.
void update_dynamics_twist(const DynamicsModel& model, DynamicsData& data, const Eigen::Vector3d& twist);

/// M(x): T = 1/2 xdot^T M xdot over every body and the mode's three rotors. Empty when
/// the pose is unreachable or at a serial singularity.
std::optional<Eigen::Matrix3d> mass_matrix(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                           ActuatingMode mode);
/// c(x, xdot) = d/dt(dT/dxdot) - dT/dx - M xddot (Coriolis and centrifugal terms).
std::optional<Eigen::Vector3d> coriolis_vector(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                               const Eigen::Vector3d& twist, ActuatingMode mode);
/// grad V, V = -sum m g . r_com.
std::optional<Eigen::Vector3d> potential_gradient(const DynamicsModel& model, DynamicsData& data,
                                                  const Pose& pose);
/// tau = J^T (grad V + w): the torques that hold the pose still against gravity and the wrench.
ModeTorques static_torques(const DynamicsModel& model, DynamicsData& data, const Pose& pose, ActuatingMode mode,
                           const Eigen::Vector3d& wrench);
/// tau = J^T (M xddot + c + grad V + w) in all eight modes (index = mode number - 1);
/// the result lives in data.torques.
const std::array<ModeTorques, 8>& inverse_dynamics(const DynamicsModel& model, DynamicsData& data,
                                                   const Pose& pose, const Eigen::Vector3d& twist,
                                                   const Eigen::Vector3d& accel, const Eigen::Vector3d& wrench);

/// What inverse_dynamics gives for one mode, at the state `data` already holds (filled by
/// compute_dynamics_state for the pose and twist, which returned Ok), at task acceleration
/// `accel`: the same numbers, without recomputing the state or the seven other modes.
ModeTorques mode_inverse_dynamics(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode,
                                  const Eigen::Vector3d& accel, const Eigen::Vector3d& wrench);
/// What static_torques gives, at the state `data` already holds (filled by
/// compute_dynamics_state for the pose and any twist, which returned Ok): grad V and the
/// mode's rows depend on the pose alone.
ModeTorques mode_static_torques(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode,
                                const Eigen::Vector3d& wrench);

}  // namespace vam
