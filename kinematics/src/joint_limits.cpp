#include "vam/kinematics/joint_limits.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "joint_angle_formulas.hpp"

namespace vam {
namespace {

// (angle - lo) mod 360, in [0, 360).
double offset_from_lo(double lo_deg, double angle_deg) {
    double a = std::fmod(angle_deg - lo_deg, 360.0);
    if (a < 0.0) a += 360.0;
    return a >= 360.0 ? 0.0 : a;
}

// Angle in (-180, 180], degrees.
double wrap_deg(double angle_deg) {
    double a = std::remainder(angle_deg, 360.0);
    return a == -180.0 ? 180.0 : a;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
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

bool AngleInterval::contains_deg(double angle_deg) const {
    return offset_from_lo(lo_deg, angle_deg) <= hi_deg - lo_deg;
}

double AngleInterval::margin_deg(double angle_deg) const {
    const double width = hi_deg - lo_deg;
    if (width >= 360.0) return std::numeric_limits<double>::infinity();
    const double a = offset_from_lo(lo_deg, angle_deg);
    if (a <= width) return std::min(a, width - a);
    return -std::min(a - width, 360.0 - a);
}

void AngleInterval::validate(const std::string& field) const {
    require_finite(field + "[0]", lo_deg);
    require_finite(field + "[1]", hi_deg);
    if (!(lo_deg < hi_deg)) throw_invalid(field, "lower end " + number(lo_deg) + " must be below the upper end " + number(hi_deg));
    if (hi_deg - lo_deg > 360.0) throw_invalid(field, "spans " + number(hi_deg - lo_deg) + " degrees, more than 360");
}

bool JointLimits::empty() const {
    for (const LegLimits* l : {&alpha, &elbow, &absolute_distal, &platform})
        for (const auto& leg : *l)
            if (leg) return false;
    return true;
}

void JointLimits::validate() const {
    const std::array<std::pair<const char*, const LegLimits*>, 4> joints{
        {{"alpha", &alpha}, {"elbow", &elbow}, {"absolute_distal", &absolute_distal}, {"platform", &platform}}};
    for (const auto& j : joints)
        for (int leg = 0; leg < 3; ++leg)
            if ((*j.second)[leg])
                (*j.second)[leg]->validate(std::string("joint_limits.") + j.first + "[" + std::to_string(leg) + "]");
}

JointAngles joint_angles(const Mechanism& mechanism, const Posture& posture) {
    JointAngles q;
    for (int i = 0; i < 3; ++i) {
        const Vec2 w = posture.c[i] - posture.b[i];
        const Vec2 r = posture.p - posture.c[i];
        q.alpha[i] = detail::alpha_angle(posture, i);
        q.absolute_distal[i] = detail::absolute_distal_angle(posture, i);
        q.elbow[i] = detail::elbow_angle(posture, i);
        q.platform[i] = std::atan2(w.x() * r.y() - w.y() * r.x(), w.dot(r));
        q.delta[i] = mechanism.geometry().drive == DriveModel::Relative ? q.elbow[i] : q.absolute_distal[i];
    }
    return q;
}

std::string LimitViolation::describe() const {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.1f", angle_deg);
    return joint + " of leg " + std::to_string(leg + 1) + " at " + angle + "\xC2\xB0 is outside [" +
           number(limit.lo_deg) + ", " + number(limit.hi_deg) + "]";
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
