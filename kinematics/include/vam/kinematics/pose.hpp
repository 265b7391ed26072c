#pragma once

#include <cmath>

namespace vam {

/// Platform pose: position of the operation point P in the base frame and the
/// orientation phi of the platform frame, in radians (the CLI and files use degrees).
struct Pose {
    double x = 0.0;
    double y = 0.0;
    double phi = 0.0;
};

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// The shortest signed angle from a to b, in (-pi, pi].
double shortest_angle(double from, double to);

/// Path metric (docs/conventions.md section 5): sqrt(dx^2 + dy^2 + (rho*dphi)^2), dphi along the shortest arc.
double pose_distance(const Pose& a, const Pose& b, double rho);

/// Point at fraction t in [0, 1] of the straight line in (x, y) and the shortest arc
/// in phi; t = 0 and t = 1 return a and b bit for bit.
Pose interpolate(const Pose& a, const Pose& b, double t);

}  // namespace vam
