#pragma once
// A posture against the geometry's joint limits (docs/conventions.md section 7): the first
// joint outside its limit and the margin to the nearest limit. A pose outside a limit is
// infeasible in every actuating mode (feasibility.hpp).

#include <optional>
#include <string>

#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/joint_limits.hpp"

namespace vam {

/// One joint outside its limit.
struct LimitViolation {
    std::string joint;   ///< "alpha", "elbow", "absolute_distal" or "platform"
    int leg = 0;         ///< 0-based; messages number legs from 1
    double angle_deg = 0.0;  ///< in (-180, 180]
    AngleInterval limit;
    /// e.g. "elbow of leg 1 at 171.2° is outside [-170, 170]".
    std::string describe() const;
};

/// The first joint (alpha, elbow, absolute_distal, platform; legs in order) outside
/// its limit, or nothing.
std::optional<LimitViolation> first_limit_violation(const JointLimits& limits, const JointAngles& angles);
std::optional<LimitViolation> first_limit_violation(const Mechanism& mechanism, const Posture& posture);
bool within_joint_limits(const Mechanism& mechanism, const Posture& posture);

/// The smallest margin_deg() over every limited joint, in radians (+infinity without
/// limits): how far the nearest joint can turn before it leaves its interval.
double joint_limit_margin(const JointLimits& limits, const JointAngles& angles);

}  // namespace vam
