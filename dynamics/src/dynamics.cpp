#include "vam/dynamics/dynamics.hpp"

#include <cmath>

#include <Eigen/Geometry>  // cross products

#include "dynamics_state.hpp"


// Derivation (docs/dynamics.md). Leg i: r1 = B - A, r2 = C - B, alpha and theta the
// absolute directions of r1 and r2, u = C - P, E the rotation by +90 degrees.
//   C_dot = p_dot + phi_dot E u = alpha_dot E r1 + theta_dot E r2.
// Dotting with r2 and r1 eliminates one rate each (r2 . E r1 = r1 x r2 = s):
//   alpha_dot = r2 . C_dot / s,   theta_dot = -r1 . C_dot / s,
// the paper's Eqs. (1)-(3) with the idle rate eliminated. Differentiating once more,
//   C_ddot = alpha_ddot E r1 + theta_ddot E r2 - alpha_dot^2 r1 - theta_dot^2 r2,
// C_ddot = p_ddot + phi_ddot E u - phi_dot^2 u, so the joint accelerations at zero task
// acceleration (the velocity-product terms) are those rows applied to
// w0 = -phi_dot^2 u + alpha_dot^2 r1 + theta_dot^2 r2.
// Every body's centre of mass moves with v = V xdot and a = V xddot + kappa, its angle
// with omega = W xdot and omega_dot = W xddot + kappa_w. Lagrange's equations of
// T = 1/2 sum (m |v|^2 + I omega^2) give M = sum (m V^T V + I W^T W) and
// c = sum (m V^T kappa + I W^T kappa_w); grad V = -sum m V^T g.

namespace vam {
namespace {

// Exact singularities only: near one the values are large but finite.
constexpr double kSingularTolerance = 1e-12;

using detail::cross;
Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }  // E v

using Matrix23 = Eigen::Matrix<double, 2, 3>;

// Which sums a pass over the bodies adds to: grad V alone (the static torques), all three
// (M, c and grad V), or c alone (update_dynamics_twist: the twist changed, not the pose).
// Each sum accumulates in the same order whichever pass adds to it.
enum class BodyTerms { Potential, All, Bias };

void add_body(DynamicsData& data, const Eigen::Vector2d& gravity, double mass, double inertia, const Matrix23& v,
              const Eigen::Vector2d& kappa, const Eigen::RowVector3d& w, double kappa_w, BodyTerms terms) {
    if (terms == BodyTerms::All) data.body_mass.noalias() += mass * v.transpose() * v + inertia * w.transpose() * w;
    if (terms != BodyTerms::Potential)
        data.body_bias.noalias() += mass * v.transpose() * kappa + inertia * w.transpose() * kappa_w;
    if (terms != BodyTerms::Bias) data.potential_gradient.noalias() -= mass * v.transpose() * gravity;
}

void add_leg_body(DynamicsData& data, const Eigen::Vector2d& gravity, const LegBody& body, int i, BodyTerms terms) {
    if (body.mass == 0.0 && body.inertia == 0.0) return;
    const Eigen::Vector2d er1 = perp(data.r1[i]), er2 = perp(data.r2[i]);
    const Matrix23 v = body.beta * er1 * data.a_row[i] + body.gamma * er2 * data.t_row[i];
    if (terms == BodyTerms::Potential) {
        add_body(data, gravity, body.mass, body.inertia, v, Eigen::Vector2d::Zero(), Eigen::RowVector3d::Zero(), 0.0,
                 terms);
        return;
    }
    const double ad = data.alpha_rate[i], td = data.theta_rate[i];
    const Eigen::Vector2d kappa = body.beta * (data.alpha_bias[i] * er1 - ad * ad * data.r1[i]) +
                                  body.gamma * (data.theta_bias[i] * er2 - td * td * data.r2[i]);
    const Eigen::RowVector3d w = body.mu * data.a_row[i] + body.nu * data.t_row[i];
    add_body(data, gravity, body.mass, body.inertia, v, kappa, w, body.mu * data.alpha_bias[i] + body.nu * data.theta_bias[i],
             terms);
}

// The platform at P and the payload at P + R(phi) offset, both turning with phi.
void add_platform_bodies(const DynamicsModel& model, DynamicsData& data, const Eigen::Vector3d& twist, BodyTerms terms) {
    const Eigen::RowVector3d w(0.0, 0.0, 1.0);
    Matrix23 v = Matrix23::Zero();
    v.leftCols<2>().setIdentity();
    add_body(data, model.gravity(), model.platform_mass(), model.platform_inertia(), v, Eigen::Vector2d::Zero(), w, 0.0,
             terms);
    const PayloadInertia& payload = model.payload();
    if (payload.mass == 0.0 && payload.inertia == 0.0) return;
    const double c = std::cos(data.posture.phi), s = std::sin(data.posture.phi);
    const Eigen::Vector2d uo = model.length_unit() * Eigen::Vector2d(c * payload.offset.x() - s * payload.offset.y(),
                                                                     s * payload.offset.x() + c * payload.offset.y());
    v.col(2) = perp(uo);
    add_body(data, model.gravity(), payload.mass, payload.inertia, v, -twist[2] * twist[2] * uo, w, 0.0, terms);
}

// The joint rates and velocity-product terms of each leg for `twist`, from the leg's
// vectors and rows in `data`.
void fill_leg_rates(DynamicsData& data, const Eigen::Vector3d& twist) {
    const double phid = twist[2];
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d &r1 = data.r1[i], &r2 = data.r2[i], &u = data.u[i];
        const double s = data.s[i];
        const double ad = data.a_row[i].dot(twist.transpose()), td = data.t_row[i].dot(twist.transpose());
        data.alpha_rate[i] = ad;
        data.theta_rate[i] = td;
        const Eigen::Vector2d w0 = -phid * phid * u + ad * ad * r1 + td * td * r2;
        data.alpha_bias[i] = r2.dot(w0) / s;
        data.theta_bias[i] = -r1.dot(w0) / s;
    }
}

// tau = J^T f = K^-T f: with k_i the rows of K, K^-1 = [k1 x k2, k2 x k0, k0 x k1] / det K.
DynamicsStatus solve_transposed(const std::array<Eigen::RowVector3d, 3>& k, double rho, const Eigen::Vector3d& f,
                                Eigen::Vector3d& tau) {
    const Eigen::Vector3d k0 = k[0].transpose(), k1 = k[1].transpose(), k2 = k[2].transpose();
    const Eigen::Vector3d c0 = k1.cross(k2), c1 = k2.cross(k0), c2 = k0.cross(k1);
    const double det = k0.dot(c0);
    // Scale-free test on K diag(rho, rho, 1), as the kinematic singularity report does.
    const Eigen::Vector3d scale(rho, rho, 1.0);
    const double norms = k0.cwiseProduct(scale).norm() * k1.cwiseProduct(scale).norm() * k2.cwiseProduct(scale).norm();
    if (!(std::abs(det) * rho * rho > kSingularTolerance * norms)) return DynamicsStatus::ParallelSingularity;
    tau = Eigen::Vector3d(c0.dot(f), c1.dot(f), c2.dot(f)) / det;
    return DynamicsStatus::Ok;
}

std::array<Eigen::RowVector3d, 3> mode_rows(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode,
                                            std::array<double, 3>* bias = nullptr) {
    std::array<Eigen::RowVector3d, 3> rows;
    for (int i = 0; i < 3; ++i) {
        const ActuatedRow r = actuated_row(model, data, i, mode.actuation(i));
        rows[i] = r.row;
        if (bias) (*bias)[i] = r.bias;
    }
    return rows;
}

// One mode's torques for the generalised force f (inverse_dynamics and mode_inverse_dynamics).
void torques_in_mode(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode, double rho,
                     const Eigen::Vector3d& f, const Eigen::Vector3d& accel, ModeTorques& out) {
    std::array<double, 3> bias{};
    const auto rows = mode_rows(model, data, mode, &bias);
    out.status = solve_transposed(rows, rho, f, out.torque);
    if (!out.valid()) {
        out.torque.setZero();
        return;
    }
    // The rotor on coordinate q_i adds J^T k_i^T I_r q_i_ddot = I_r q_i_ddot e_i, since K J = 1.
    for (int i = 0; i < 3; ++i) out.torque[i] += model.rotor_inertia(i) * (rows[i].dot(accel.transpose()) + bias[i]);
}

void fill_status(DynamicsData& data, DynamicsStatus status) {
    for (ModeTorques& t : data.torques) t = ModeTorques{Eigen::Vector3d::Zero(), status};
}

}  // namespace

DynamicsModel::DynamicsModel(const Mechanism& mechanism)
    : DynamicsModel(mechanism, mechanism.geometry().dynamics.value_or(DynamicsParameters{})) {}

DynamicsModel::DynamicsModel(const Mechanism& mechanism, const DynamicsParameters& parameters)
    : mechanism_(mechanism), parameters_(parameters) {
    const Geometry& g = mechanism.geometry();
    parameters_.validate(g.drive);
    const double unit = parameters_.length_unit_m;
    for (int i = 0; i < 3; ++i) {
        const double l1 = unit * g.proximal_lengths[i], l2 = unit * g.distal_lengths[i];
        auto inertia = [i](const LinkInertia& link, double l) {
            return link.inertia ? (*link.inertia)[i] : link.mass[i] * l * l / 12.0;
        };
        auto& bodies = leg_bodies_[i];
        bodies[0] = {parameters_.proximal.mass[i], inertia(parameters_.proximal, l1), parameters_.proximal.com[i], 0.0, 1.0, 0.0};
        bodies[1] = {parameters_.distal.mass[i], inertia(parameters_.distal, l2), 1.0, parameters_.distal.com[i], 0.0, 1.0};
        if (const auto& p = parameters_.parallelogram) {
            // Crank A_iE_i along theta_i + 180 degrees: centre at A_i - (lc / 2) r2 / l2, turning with theta.
            // Coupler E_iD_i = r1 translated by -lc r2 / l2: centre at A_i + r1 / 2 - lc r2 / l2, turning with alpha.
            const double lc = p->crank_length ? unit * (*p->crank_length)[i] : 0.5 * l1;
            bodies[2] = {p->crank_mass[i], p->crank_mass[i] * lc * lc / 12.0, 0.0, -0.5 * lc / l2, 0.0, 1.0};
            bodies[3] = {p->coupler_mass[i], p->coupler_mass[i] * l1 * l1 / 12.0, 0.5, -lc / l2, 1.0, 0.0};
        }
    }
    const double rho = unit * mechanism.characteristic_length();
    platform_inertia_ = parameters_.platform.inertia ? *parameters_.platform.inertia
                                                     : parameters_.platform.mass * rho * rho / 4.0;
}

ActuatedRow actuated_row(const DynamicsModel& model, const DynamicsData& data, int leg, Actuation actuation) {
    if (actuation == Actuation::Alpha) return {data.a_row[leg], data.alpha_bias[leg]};
    if (model.mechanism().geometry().drive == DriveModel::Parallelogram) return {data.t_row[leg], data.theta_bias[leg]};
    // Relative drive: delta = theta - alpha.
    return {data.t_row[leg] - data.a_row[leg], data.theta_bias[leg] - data.alpha_bias[leg]};
}

DynamicsStatus compute_dynamics_state(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                      const Eigen::Vector3d& twist) {
    return detail::fill_dynamics_state(model, data, pose, twist, true);
}

DynamicsStatus detail::fill_dynamics_state(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                           const Eigen::Vector3d& twist, bool inertial) {
    const Mechanism& mech = model.mechanism();
    if (!inverse_kinematics(mech, pose, data.posture)) return DynamicsStatus::Unreachable;
    const double unit = model.length_unit();
    const Posture& q = data.posture;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d r1 = unit * (q.b[i] - q.a[i]), r2 = unit * (q.c[i] - q.b[i]), u = unit * (q.c[i] - q.p);
        const double s = cross(r1, r2);
        if (!(std::abs(s) > kSingularTolerance * r1.norm() * r2.norm())) return DynamicsStatus::SerialSingularity;
        data.r1[i] = r1;
        data.r2[i] = r2;
        data.u[i] = u;
        data.s[i] = s;
        // C_dot = [I, E u] xdot and r . E u = u x r.
        data.a_row[i] = Eigen::RowVector3d(r2.x(), r2.y(), cross(u, r2)) / s;
        data.t_row[i] = -Eigen::RowVector3d(r1.x(), r1.y(), cross(u, r1)) / s;
    }
    fill_leg_rates(data, twist);
    data.body_mass.setZero();
    data.body_bias.setZero();
    data.potential_gradient.setZero();
    const BodyTerms terms = inertial ? BodyTerms::All : BodyTerms::Potential;
    for (int i = 0; i < 3; ++i)
        for (const LegBody& body : model.leg_bodies(i)) add_leg_body(data, model.gravity(), body, i, terms);
    add_platform_bodies(model, data, twist, terms);
    return DynamicsStatus::Ok;
}

void update_dynamics_twist(const DynamicsModel& model, DynamicsData& data, const Eigen::Vector3d& twist) {
    fill_leg_rates(data, twist);
    data.body_bias.setZero();
    for (int i = 0; i < 3; ++i)
        for (const LegBody& body : model.leg_bodies(i)) add_leg_body(data, model.gravity(), body, i, BodyTerms::Bias);
    add_platform_bodies(model, data, twist, BodyTerms::Bias);
}

std::optional<Eigen::Matrix3d> mass_matrix(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                           ActuatingMode mode) {
    if (compute_dynamics_state(model, data, pose, Eigen::Vector3d::Zero()) != DynamicsStatus::Ok) return std::nullopt;
    Eigen::Matrix3d m = data.body_mass;
    const auto rows = mode_rows(model, data, mode);
    for (int i = 0; i < 3; ++i) m.noalias() += model.rotor_inertia(i) * rows[i].transpose() * rows[i];
    return m;
}

std::optional<Eigen::Vector3d> coriolis_vector(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                               const Eigen::Vector3d& twist, ActuatingMode mode) {
    if (compute_dynamics_state(model, data, pose, twist) != DynamicsStatus::Ok) return std::nullopt;
    Eigen::Vector3d c = data.body_bias;
    std::array<double, 3> bias{};
    const auto rows = mode_rows(model, data, mode, &bias);
    for (int i = 0; i < 3; ++i) c.noalias() += model.rotor_inertia(i) * bias[i] * rows[i].transpose();
    return c;
}

std::optional<Eigen::Vector3d> potential_gradient(const DynamicsModel& model, DynamicsData& data, const Pose& pose) {
    if (compute_dynamics_state(model, data, pose, Eigen::Vector3d::Zero()) != DynamicsStatus::Ok) return std::nullopt;
    return data.potential_gradient;
}

ModeTorques static_torques(const DynamicsModel& model, DynamicsData& data, const Pose& pose, ActuatingMode mode,
                           const Eigen::Vector3d& wrench) {
    ModeTorques out;
    out.status = detail::fill_dynamics_state(model, data, pose, Eigen::Vector3d::Zero(), false);  // grad V alone
    if (out.status != DynamicsStatus::Ok) return out;
    return mode_static_torques(model, data, mode, wrench);
}

ModeTorques mode_static_torques(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode,
                                const Eigen::Vector3d& wrench) {
    ModeTorques out;
    const double rho = model.length_unit() * model.mechanism().characteristic_length();
    out.status = solve_transposed(mode_rows(model, data, mode), rho, data.potential_gradient + wrench, out.torque);
    if (!out.valid()) out.torque.setZero();
    return out;
}

ModeTorques mode_inverse_dynamics(const DynamicsModel& model, const DynamicsData& data, ActuatingMode mode,
                                  const Eigen::Vector3d& accel, const Eigen::Vector3d& wrench) {
    const Eigen::Vector3d f = data.body_mass * accel + data.body_bias + data.potential_gradient + wrench;
    const double rho = model.length_unit() * model.mechanism().characteristic_length();
    ModeTorques out;
    torques_in_mode(model, data, mode, rho, f, accel, out);
    return out;
}

const std::array<ModeTorques, 8>& inverse_dynamics(const DynamicsModel& model, DynamicsData& data, const Pose& pose,
                                                   const Eigen::Vector3d& twist, const Eigen::Vector3d& accel,
                                                   const Eigen::Vector3d& wrench) {
    const DynamicsStatus state = compute_dynamics_state(model, data, pose, twist);
    if (state != DynamicsStatus::Ok) {
        fill_status(data, state);
        return data.torques;
    }
    const Eigen::Vector3d f = data.body_mass * accel + data.body_bias + data.potential_gradient + wrench;
    const double rho = model.length_unit() * model.mechanism().characteristic_length();
    for (ActuatingMode mode : all_actuating_modes()) torques_in_mode(model, data, mode, rho, f, accel, data.torques[mode.number() - 1]);
    return data.torques;
}

}  // namespace vam
