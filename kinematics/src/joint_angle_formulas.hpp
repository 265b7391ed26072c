#pragma once
// The joint angles of one leg of a posture (docs/conventions.md section 7), one formula
// each, shared by joint_angles() (every joint) and actuated_joints() (the three a mode
// drives), so that the two cannot disagree.

#include <cmath>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam::detail {

/// alpha_i: the direction of A_iB_i.
inline double alpha_angle(const Posture& q, int leg) {
    const Vec2 u = q.b[leg] - q.a[leg];
    return std::atan2(u.y(), u.x());
}

/// theta_i: the direction of B_iC_i.
inline double absolute_distal_angle(const Posture& q, int leg) {
    const Vec2 w = q.c[leg] - q.b[leg];
    return std::atan2(w.y(), w.x());
}

/// theta_i - alpha_i, from the cross and dot products: exact in (-pi, pi] without unwrapping.
inline double elbow_angle(const Posture& q, int leg) {
    const Vec2 u = q.b[leg] - q.a[leg];
    const Vec2 w = q.c[leg] - q.b[leg];
    return std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
}

/// The second joint as the drive model actuates it.
inline double delta_angle(DriveModel drive, const Posture& q, int leg) {
    return drive == DriveModel::Relative ? elbow_angle(q, leg) : absolute_distal_angle(q, leg);
}

}  // namespace vam::detail
