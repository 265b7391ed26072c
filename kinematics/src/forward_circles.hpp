#pragma once
// What the forward kinematics and its tracking share: the three circles a reading puts
// the platform joints on, Newton's method on their equations, and the working mode a
// pose on them belongs to (docs/forward-kinematics.md).

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam::detail {

/// |C_i - M_i| = r_i for the three legs.
struct ReadingCircles {
    std::array<Vec2, 3> center;
    std::array<double, 3> radius_sq{};
};

inline ReadingCircles reading_circles(const Geometry& g, const Reading& reading) {
    ReadingCircles out;
    for (int i = 0; i < 3; ++i) {
        const double l1 = g.proximal_lengths[i], l2 = g.distal_lengths[i];
        const double cq = std::cos(reading.q[i]), sq = std::sin(reading.q[i]);
        const Vec2& a = g.base_points[i];
        if (!reading.mode.drives_delta(i)) {
            // alpha_i fixes B_i = A_i + l1 u(alpha_i); C_i is l2 from it.
            out.center[i] = Vec2(a.x() + l1 * cq, a.y() + l1 * sq);
            out.radius_sq[i] = l2 * l2;
        } else if (g.drive == DriveModel::Relative) {
            // The elbow angle fixes |A_iC_i| = |l1 + l2 e^{j delta_i}|, written without the
            // cancellation of l1^2 + l2^2 + 2 l1 l2 cos(delta_i) near delta_i = pi.
            const double ch = std::cos(0.5 * reading.q[i]);
            out.center[i] = a;
            out.radius_sq[i] = (l1 - l2) * (l1 - l2) + 4.0 * l1 * l2 * ch * ch;
        } else {
            // The parallelogram fixes the direction theta_i of B_iC_i, so C_i - l2 u(theta_i)
            // lies l1 from A_i.
            out.center[i] = Vec2(a.x() + l2 * cq, a.y() + l2 * sq);
            out.radius_sq[i] = l1 * l1;
        }
    }
    return out;
}

/// Half the circle equations, e_i = (|C_i - M_i|^2 - r_i^2) / 2, and their Jacobian in
/// (x, y, phi): row i is [d_i^T, (R c_i) x d_i] with d_i = C_i - M_i.
inline void circle_equations(const Geometry& g, const ReadingCircles& k, const Pose& pose, Eigen::Vector3d& e,
                             Eigen::Matrix3d& jac) {
    const double c = std::cos(pose.phi), s = std::sin(pose.phi);
    for (int i = 0; i < 3; ++i) {
        const Vec2& p = g.platform_points[i];
        const double rx = c * p.x() - s * p.y(), ry = s * p.x() + c * p.y();
        const double dx = pose.x + rx - k.center[i].x(), dy = pose.y + ry - k.center[i].y();
        e[i] = 0.5 * (dx * dx + dy * dy - k.radius_sq[i]);
        jac(i, 0) = dx;
        jac(i, 1) = dy;
        jac(i, 2) = rx * dy - ry * dx;
    }
}

/// The inverse of a 3x3 matrix by its adjugate; false when singular or not finite.
inline bool invert3(const Eigen::Matrix3d& m, Eigen::Matrix3d& inv) {
    const double c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    const double c01 = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
    const double c02 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
    const double det = m(0, 0) * c00 + m(0, 1) * c01 + m(0, 2) * c02;
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
    const double r = 1.0 / det;
    inv(0, 0) = c00 * r;
    inv(1, 0) = c01 * r;
    inv(2, 0) = c02 * r;
    inv(0, 1) = (m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2)) * r;
    inv(1, 1) = (m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)) * r;
    inv(2, 1) = (m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1)) * r;
    inv(0, 2) = (m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1)) * r;
    inv(1, 2) = (m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2)) * r;
    inv(2, 2) = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) * r;
    return inv.allFinite();
}

enum class NewtonOutcome {
    Failed,     ///< a singular Jacobian, or steps that diverge
    Unsettled,  ///< the iterations ran out (slow convergence at a double root)
    Settled,    ///< a step fell below the stopping size
};

/// Newton's method on the circle equations from `pose`, at most `iterations` steps,
/// stopping after a step below stop * (rho + |x| + |y|) in the path metric (rho
/// scaling phi). `inverse` is the Jacobian's inverse at the pose before the last step
/// and `last_step` that step's length: Newton converges quadratically, so with
/// stop = 1e-7 the pose is then within about 1e-14 of the mechanism's size of the root,
/// unless the Jacobian is nearly singular (which the caller's checks catch).
inline NewtonOutcome newton_on_circles(const Geometry& g, const ReadingCircles& k, double rho, Pose& pose,
                                       int iterations, double stop, Eigen::Matrix3d& inverse, double& last_step) {
    Eigen::Vector3d e;
    Eigen::Matrix3d jac;
    const double scale = rho + std::abs(pose.x) + std::abs(pose.y);
    const double stop_sq = stop * stop * scale * scale;
    for (int it = 0; it < iterations; ++it) {
        circle_equations(g, k, pose, e, jac);
        if (!invert3(jac, inverse)) return NewtonOutcome::Failed;
        const Eigen::Vector3d step = inverse * e;
        pose.x -= step[0];
        pose.y -= step[1];
        pose.phi -= step[2];
        const double step_sq = step[0] * step[0] + step[1] * step[1] + rho * rho * step[2] * step[2];
        if (!(step_sq <= 1e6 * scale * scale)) return NewtonOutcome::Failed;  // diverging or not finite
        last_step = std::sqrt(step_sq);
        if (step_sq <= stop_sq) return NewtonOutcome::Settled;
    }
    return NewtonOutcome::Unsettled;
}

/// The working mode whose elbows put each B_i where the reading does, for a pose on
/// the reading's circles: "+" means det[C_i - A_i, B_i - A_i] > 0 (docs/conventions.md
/// section 1), with B_i = M_i for an alpha-driven leg, B_i - A_i = C_i - M_i under the
/// parallelogram, and det = -l1 l2 sin(delta_i) for the relative drive.
inline WorkingMode working_mode_on_circles(const Geometry& g, const Reading& reading, const ReadingCircles& k,
                                           const Pose& pose) {
    WorkingMode w;
    const double c = std::cos(pose.phi), s = std::sin(pose.phi);
    for (int i = 0; i < 3; ++i) {
        const Vec2& p = g.platform_points[i];
        const Vec2 ci(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y());
        const Vec2 ac = ci - g.base_points[i];
        double det;
        if (!reading.mode.drives_delta(i)) {
            const Vec2 ab = k.center[i] - g.base_points[i];
            det = ac.x() * ab.y() - ac.y() * ab.x();
        } else if (g.drive == DriveModel::Relative) {
            det = -std::sin(reading.q[i]);
        } else {
            const Vec2 ab = ci - k.center[i];
            det = ac.x() * ab.y() - ac.y() * ab.x();
        }
        w.sign[i] = det >= 0.0 ? +1 : -1;
    }
    return w;
}

/// The check every returned pose passes: reachable in working mode `w`, its inverse
/// kinematics gives the reading back within `tolerance` (radians, modulo 2 pi);
/// `posture` and `residual` (the largest difference) are then filled.
inline bool reproduces(const Mechanism& m, const Reading& reading, const Pose& pose, const WorkingMode& w,
                       double tolerance, Posture& posture, double& residual) {
    if (!inverse_kinematics(m, pose, w, posture)) return false;
    const std::array<double, 3> q = actuated_joints(m, posture, reading.mode);
    residual = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double d = q[i] - reading.q[i];  // modulo 2 pi, as shortest_angle without its exact remainder
        residual = std::max(residual, std::abs(d - 2.0 * kPi * std::nearbyint(d / (2.0 * kPi))));
    }
    return residual <= tolerance;
}

}  // namespace vam::detail
