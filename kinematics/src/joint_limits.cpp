#include "vam/base/number_text.hpp"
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

using LegLimits = std::array<std::optional<AngleInterval>, 3>;
using LegAngles = std::array<double, 3>;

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
    if (!(lo_deg < hi_deg)) throw_invalid(field, "lower end " + short_number_text(lo_deg) + " must be below the upper end " + short_number_text(hi_deg));
    if (hi_deg - lo_deg > 360.0) throw_invalid(field, "spans " + short_number_text(hi_deg - lo_deg) + " degrees, more than 360");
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

}  // namespace vam
