#pragma once
// Joint angles and joint limits (docs/conventions.md section 7). The paper's mechanism has none; a
// real one has a limited parallelogram range, elbows that must not fold onto their
// link and platform joints that turn only so far. A pose outside a limit is
// infeasible in every actuating mode. The geometry carries the limits; the checks
// of a posture against them are vam/collision/joint_limit_checks.hpp.

#include <array>
#include <optional>
#include <string>

namespace vam {

class Mechanism;
struct Posture;

/// A closed interval of angles in degrees, compared modulo 360: lo < hi, hi - lo <= 360.
/// [170, 190] holds 180 and -175; [-180, 180] holds every angle.
struct AngleInterval {
    double lo_deg = -180.0, hi_deg = 180.0;

    /// (angle - lo) mod 360 <= hi - lo.
    bool contains_deg(double angle_deg) const;
    /// How far (degrees, >= 0) the angle is inside the interval: the distance to the
    /// nearer end, modulo 360; negative (minus the distance to the nearer end) outside.
    double margin_deg(double angle_deg) const;
    /// Throws vam::Error naming `field` unless finite, lo < hi and hi - lo <= 360.
    void validate(const std::string& field) const;
};

/// Limits per leg (index 0-2 = legs 1-3); std::nullopt is an unlimited joint.
struct JointLimits {
    std::array<std::optional<AngleInterval>, 3> alpha;            ///< alpha_i: direction of A_iB_i
    std::array<std::optional<AngleInterval>, 3> elbow;            ///< delta_i = theta_i - alpha_i
    std::array<std::optional<AngleInterval>, 3> absolute_distal;  ///< theta_i: direction of B_iC_i
    std::array<std::optional<AngleInterval>, 3> platform;         ///< gamma_i: direction of C_iP - theta_i

    bool empty() const;  ///< no limit at all
    /// Throws vam::Error naming the field, e.g. "joint_limits.elbow[1]".
    void validate() const;
};

/// The joint angles of a posture, radians in (-pi, pi], as docs/conventions.md section 7
/// defines them (alpha, elbow, absolute_distal, platform), plus `delta`: the second joint as the
/// drive model actuates it (the elbow for the relative drive, the absolute distal
/// angle for the parallelogram drive).
struct JointAngles {
    std::array<double, 3> alpha{}, elbow{}, absolute_distal{}, platform{};
    std::array<double, 3> delta{};
};
JointAngles joint_angles(const Mechanism& mechanism, const Posture& posture);

}  // namespace vam
