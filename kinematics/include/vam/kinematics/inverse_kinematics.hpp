#pragma once
// Inverse kinematics of each leg for the mechanism's working mode (docs/conventions.md section 1).

#include <array>
#include <string>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

/// Joint positions at a pose: a_i (base), b_i (elbow), c_i (platform), p.
struct Posture {
    std::array<Vec2, 3> a, b, c;
    Vec2 p;
    double phi = 0.0;
};

/// Why a pose is not reachable, leg by leg.
struct Reachability {
    bool reachable = true;
    int leg = -1;             ///< first failing leg (0-based), -1 when reachable
    double distance = 0.0;    ///< |A_iC_i| of that leg
    double min_reach = 0.0;   ///< the open lower bound |l1 - l2|
    double max_reach = 0.0;   ///< the closed upper bound l1 + l2
    std::string describe() const;  ///< human-readable reason; empty when reachable
};

Reachability reachability(const Mechanism& mechanism, const Pose& pose);

/// Computes the posture in the mechanism's working mode; returns false (leaving `out`
/// unspecified) when the pose is not reachable. Allocates nothing.
bool inverse_kinematics(const Mechanism& mechanism, const Pose& pose, Posture& out);
/// The same in another working mode (each leg's elbow branch), e.g. the one of a forward
/// kinematics solution (forward_kinematics.hpp).
bool inverse_kinematics(const Mechanism& mechanism, const Pose& pose, const WorkingMode& working_mode, Posture& out);

// joint_angles() and the joint limits: joint_limits.hpp.

/// The three actuated joint values of a mode (alpha_i or delta_i per leg), radians.
std::array<double, 3> actuated_joints(const Mechanism& mechanism, const Posture& posture,
                                      ActuatingMode mode);

}  // namespace vam
