#include "vam/kinematics/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "joint_angle_formulas.hpp"

namespace vam {
namespace {

Vec2 platform_point(const Mechanism& m, const Pose& pose, double c, double s, int leg) {
    const Vec2& ci = m.geometry().platform_points[leg];
    return Vec2(pose.x + c * ci.x() - s * ci.y(), pose.y + s * ci.x() + c * ci.y());
}

bool leg_reachable(const Mechanism& m, int leg, double r) {
    return r > m.min_reach(leg) && r <= m.max_reach(leg) && r > 0.0;
}

}  // namespace

std::string Reachability::describe() const {
    if (reachable) return {};
    std::ostringstream ss;
    ss.precision(6);
    ss << "leg " << leg + 1 << " cannot reach: |A" << leg + 1 << "C" << leg + 1 << "| = " << distance
       << " is outside (" << min_reach << ", " << max_reach << "]";
    return ss.str();
}

Reachability reachability(const Mechanism& mechanism, const Pose& pose) {
    Reachability r;
    const double c = std::cos(pose.phi), s = std::sin(pose.phi);
    for (int i = 0; i < 3; ++i) {
        const double d = (platform_point(mechanism, pose, c, s, i) - mechanism.geometry().base_points[i]).norm();
        if (!std::isfinite(d) || !leg_reachable(mechanism, i, d)) {
            r.reachable = false;
            r.leg = i;
            r.distance = d;
            r.min_reach = mechanism.min_reach(i);
            r.max_reach = mechanism.max_reach(i);
            return r;
        }
    }
    return r;
}

bool inverse_kinematics(const Mechanism& mechanism, const Pose& pose, Posture& out) {
    return inverse_kinematics(mechanism, pose, mechanism.geometry().working_mode, out);
}

bool inverse_kinematics(const Mechanism& mechanism, const Pose& pose, const WorkingMode& working_mode, Posture& out) {
    const Geometry& g = mechanism.geometry();
    out.p = Vec2(pose.x, pose.y);
    out.phi = pose.phi;
    const double cphi = std::cos(pose.phi), sphi = std::sin(pose.phi);
    for (int i = 0; i < 3; ++i) {
        const Vec2 a = g.base_points[i];
        const Vec2 c = platform_point(mechanism, pose, cphi, sphi, i);
        const Vec2 v = c - a;
        const double r_sq = v.squaredNorm();
        const double r = std::sqrt(r_sq);
        if (!(std::isfinite(r) && leg_reachable(mechanism, i, r))) return false;
        // B_i = A_i + t v + h E v: the foot of B_i on A_iC_i at the fraction
        // t = |A_iB_i| cos g_i / r of v (law of cosines), and the height h = |A_iB_i| sin g_i / r.
        // One division and one square root, both from r^2, keep the chain short.
        const double l1_sq = g.proximal_lengths[i] * g.proximal_lengths[i];
        const double l2_sq = g.distal_lengths[i] * g.distal_lengths[i];
        const double inv_r_sq = 1.0 / r_sq;
        const double t = 0.5 * (l1_sq - l2_sq + r_sq) * inv_r_sq;
        const double h = working_mode.sign[i] * std::sqrt(std::max(0.0, l1_sq * inv_r_sq - t * t));
        out.a[i] = a;
        out.b[i] = Vec2(a.x() + t * v.x() - h * v.y(), a.y() + t * v.y() + h * v.x());
        out.c[i] = c;
    }
    return true;
}

std::array<double, 3> actuated_joints(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode) {
    const DriveModel drive = mechanism.geometry().drive;
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i)
        out[i] = mode.drives_delta(i) ? detail::delta_angle(drive, posture, i) : detail::alpha_angle(posture, i);
    return out;
}

}  // namespace vam
