#include "reference.hpp"

#include <algorithm>
#include <cmath>

namespace vam::bench::reference {

bool inverse_kinematics(const Geometry& g, const Pose& pose, Posture& out) {
    Eigen::MatrixXd rot(2, 2);
    rot << std::cos(pose.phi), -std::sin(pose.phi), std::sin(pose.phi), std::cos(pose.phi);
    out.p = Eigen::VectorXd(2);
    out.p << pose.x, pose.y;
    out.a = Eigen::MatrixXd(2, 3);
    out.b = Eigen::MatrixXd(2, 3);
    out.c = Eigen::MatrixXd(2, 3);
    for (int i = 0; i < 3; ++i) {
        const Eigen::VectorXd a = g.base_points[i];
        const Eigen::VectorXd local = g.platform_points[i];
        const Eigen::VectorXd c = out.p + rot * local;
        const Eigen::VectorXd v = c - a;
        const double r = v.norm();
        const double l1 = g.proximal_lengths[i], l2 = g.distal_lengths[i];
        if (!(r > std::abs(l1 - l2) && r <= l1 + l2 && r > 0.0)) return false;
        const double theta = std::atan2(v(1), v(0));
        const double gamma = std::acos(std::clamp((l1 * l1 + r * r - l2 * l2) / (2.0 * l1 * r), -1.0, 1.0));
        const double angle = theta + g.working_mode.sign[i] * gamma;
        Eigen::VectorXd b(2);
        b << a(0) + l1 * std::cos(angle), a(1) + l1 * std::sin(angle);
        out.a.col(i) = a;
        out.b.col(i) = b;
        out.c.col(i) = c;
    }
    return true;
}

namespace {

double cross(const Eigen::VectorXd& u, const Eigen::VectorXd& v) { return u(0) * v(1) - u(1) * v(0); }

// Force-line direction of leg i (docs/conventions.md section 3).
Eigen::VectorXd direction(const Geometry& g, const Posture& q, int i, bool delta) {
    if (!delta) return q.c.col(i) - q.b.col(i);
    if (g.drive == DriveModel::Relative) return q.c.col(i) - q.a.col(i);
    return q.b.col(i) - q.a.col(i);
}

}  // namespace

Indices evaluate(const Geometry& g, const Posture& q, ActuatingMode mode, const IndexOptions& index, double length,
                 const Thresholds& thresholds) {
    Eigen::MatrixXd a(3, 3);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(3, 3);
    Eigen::MatrixXd d(2, 3);
    for (int i = 0; i < 3; ++i) {
        d.col(i) = direction(g, q, i, mode.drives_delta(i));
        const Eigen::VectorXd pc = q.p - q.c.col(i);
        a.row(i) << d(0, i), d(1, i), cross(d.col(i), pc);  // Eq. (5)
        const double s = cross(q.b.col(i) - q.a.col(i), q.c.col(i) - q.b.col(i));
        b(i, i) = mode.drives_delta(i) ? -s : s;  // Eq. (6)
    }
    Eigen::MatrixXd m;
    Eigen::MatrixXd n = Eigen::MatrixXd::Identity(3, 3);
    if (index.index == ConditionIndex::J) {
        n(0, 0) = n(1, 1) = length;
        m = b.partialPivLu().solve(a) * n;  // K = B^-1 A, normalised
    } else {
        n(2, 2) = 1.0 / length;
        m = a * n;
    }
    Indices r;
    const double kappa = m.norm() * m.partialPivLu().inverse().norm() / 3.0;  // Eq. (9)
    r.inv_kappa = std::isfinite(kappa) && kappa > 0.0 ? std::min(1.0, 1.0 / kappa) : 0.0;

    r.psi_deg = 0.0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        Eigen::MatrixXd s(2, 2);
        s.col(0) = d.col(j);
        s.col(1) = -d.col(k);
        const Eigen::VectorXd tu = s.partialPivLu().solve(q.c.col(k) - q.c.col(j));
        const Eigen::VectorXd meet = q.c.col(j) + tu(0) * d.col(j);  // I_i
        const Eigen::VectorXd arm = q.c.col(i) - meet;
        Eigen::VectorXd velocity(2);
        velocity << -arm(1), arm(0);
        const double cosine = std::abs(d.col(i).dot(velocity)) / (d.col(i).norm() * velocity.norm());
        const double psi = std::isfinite(cosine) ? rad_to_deg(std::acos(std::min(1.0, cosine))) : 90.0;
        r.psi_deg = std::max(r.psi_deg, psi);
    }
    r.valid = r.inv_kappa > thresholds.min_inv_kappa && r.psi_deg < thresholds.max_psi_deg;
    return r;
}

unsigned valid_modes(const Geometry& g, const Pose& pose, const IndexOptions& index, double length,
                     const Thresholds& thresholds) {
    Posture q;
    if (!inverse_kinematics(g, pose, q)) return 0;
    unsigned bits = 0;
    for (const ActuatingMode& mode : all_actuating_modes()) {
        if (evaluate(g, q, mode, index, length, thresholds).valid) bits |= 1u << (mode.number() - 1);
    }
    return bits;
}

}  // namespace vam::bench::reference
