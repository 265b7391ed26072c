#include "vam/kinematics/jacobian.hpp"

#include <cmath>

#include <Eigen/Dense>


namespace vam {
namespace {

using detail::cross;

}  // namespace

ForceLine force_line(const Mechanism& mechanism, const Posture& posture, int leg, Actuation actuation) {
    const Vec2& a = posture.a[leg];
    const Vec2& b = posture.b[leg];
    const Vec2& c = posture.c[leg];
    if (actuation == Actuation::Alpha) return {c, c - b};  // h_i = b_i, Eq. (5)
    if (mechanism.geometry().drive == DriveModel::Relative) return {c, c - a};  // h_i = a_i
    // Parallelogram: B_iC_i keeps its absolute direction, so C_i moves only
    // perpendicular to A_iB_i and the force line through C_i is parallel to A_iB_i.
    return {c, b - a};
}

Eigen::RowVector3d direct_jacobian_row(const Mechanism& mechanism, const Posture& posture, int leg,
                                       Actuation actuation) {
    const Vec2 d = force_line(mechanism, posture, leg, actuation).direction;
    // -d^T E (p - c_i) = d x (p - c_i)
    return {d.x(), d.y(), cross(d, posture.p - posture.c[leg])};
}

double inverse_jacobian_entry(const Mechanism&, const Posture& posture, int leg, Actuation actuation) {
    // (c_i - b_i)^T E (b_i - a_i) = (b_i - a_i) x (c_i - b_i); the delta-driven leg,
    // whose idle rate alpha_i is eliminated instead, gets the opposite sign.
    const double s = cross(posture.b[leg] - posture.a[leg], posture.c[leg] - posture.b[leg]);
    return actuation == Actuation::Alpha ? s : -s;
}

Eigen::Matrix3d direct_jacobian(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 3; ++i) a.row(i) = direct_jacobian_row(mechanism, posture, i, mode.actuation(i));
    return a;
}

Eigen::Vector3d inverse_jacobian_diagonal(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode) {
    Eigen::Vector3d b;
    for (int i = 0; i < 3; ++i) b[i] = inverse_jacobian_entry(mechanism, posture, i, mode.actuation(i));
    return b;
}

std::optional<Eigen::Matrix3d> actuated_rates_jacobian(const Mechanism& mechanism, const Posture& posture,
                                                       ActuatingMode mode) {
    const Eigen::Vector3d b = inverse_jacobian_diagonal(mechanism, posture, mode);
    if ((b.array() == 0.0).any()) return std::nullopt;
    return b.cwiseInverse().asDiagonal() * direct_jacobian(mechanism, posture, mode);
}

std::optional<Eigen::Matrix3d> kinematic_jacobian(const Mechanism& mechanism, const Posture& posture,
                                                  ActuatingMode mode) {
    const Eigen::Matrix3d a = direct_jacobian(mechanism, posture, mode);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
    if (!lu.isInvertible()) return std::nullopt;
    return Eigen::Matrix3d(lu.inverse() * inverse_jacobian_diagonal(mechanism, posture, mode).asDiagonal());
}

std::string SingularityReport::nearest(double threshold) const {
    if (serial >= threshold && parallel >= threshold) return "none";
    return serial <= parallel ? "serial" : "parallel";
}

SingularityReport singularity_report(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode,
                                     double normalizing_length) {
    SingularityReport r;
    const Geometry& g = mechanism.geometry();
    r.serial = 2.0;
    for (int i = 0; i < 3; ++i) {
        const double s = std::abs(inverse_jacobian_entry(mechanism, posture, i, mode.actuation(i))) /
                         (g.proximal_lengths[i] * g.distal_lengths[i]);
        if (s < r.serial) {
            r.serial = s;
            r.serial_leg = i;
        }
    }
    Eigen::Matrix3d a = direct_jacobian(mechanism, posture, mode);
    a.col(0) *= normalizing_length;
    a.col(1) *= normalizing_length;
    const double norms = a.row(0).norm() * a.row(1).norm() * a.row(2).norm();
    r.parallel = norms > 0.0 ? std::min(1.0, std::abs(a.determinant()) / norms) : 0.0;
    return r;
}

}  // namespace vam
