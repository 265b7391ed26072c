#include "vam/base/number_text.hpp"
#include "vam/collision/joint_limit_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {
namespace {

// Angle in (-180, 180], degrees.
double wrap_deg(double angle_deg) {
    double a = std::remainder(angle_deg, 360.0);
    return a == -180.0 ? 180.0 : a;
}

using LegLimits = std::array<std::optional<AngleInterval>, 3>;
using LegAngles = std::array<double, 3>;

// The four joints in the order of docs/conventions.md section 7, so that every loop over
// them reads the same list.
template <class F>
void for_each_joint(const JointLimits& limits, const JointAngles& angles, F&& f) {
    const std::array<std::pair<const char*, std::pair<const LegLimits*, const LegAngles*>>, 4> joints{{
        {"alpha", {&limits.alpha, &angles.alpha}},
        {"elbow", {&limits.elbow, &angles.elbow}},
        {"absolute_distal", {&limits.absolute_distal, &angles.absolute_distal}},
        {"platform", {&limits.platform, &angles.platform}},
    }};
    for (const auto& j : joints)
        for (int leg = 0; leg < 3; ++leg)
            if ((*j.second.first)[leg] && !f(j.first, leg, *(*j.second.first)[leg], (*j.second.second)[leg])) return;
}

}  // namespace

std::string LimitViolation::describe() const {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.1f", angle_deg);
    return joint + " of leg " + std::to_string(leg + 1) + " at " + angle + "\xC2\xB0 is outside [" +
           short_number_text(limit.lo_deg) + ", " + short_number_text(limit.hi_deg) + "]";
}

std::optional<LimitViolation> first_limit_violation(const JointLimits& limits, const JointAngles& angles) {
    std::optional<LimitViolation> out;
    for_each_joint(limits, angles, [&](const char* joint, int leg, const AngleInterval& limit, double angle) {
        const double deg = rad_to_deg(angle);
        if (limit.contains_deg(deg)) return true;
        out = LimitViolation{joint, leg, wrap_deg(deg), limit};
        return false;
    });
    return out;
}

std::optional<LimitViolation> first_limit_violation(const Mechanism& mechanism, const Posture& posture) {
    const JointLimits& limits = mechanism.geometry().joint_limits;
    if (limits.empty()) return std::nullopt;
    return first_limit_violation(limits, joint_angles(mechanism, posture));
}

bool within_joint_limits(const Mechanism& mechanism, const Posture& posture) {
    return !first_limit_violation(mechanism, posture).has_value();
}

double joint_limit_margin(const JointLimits& limits, const JointAngles& angles) {
    double margin = std::numeric_limits<double>::infinity();
    for_each_joint(limits, angles, [&](const char*, int, const AngleInterval& limit, double angle) {
        margin = std::min(margin, deg_to_rad(limit.margin_deg(rad_to_deg(angle))));
        return true;
    });
    return margin;
}

}  // namespace vam
