#include "vam/kinematics/pose.hpp"

#include <cmath>

namespace vam {

double shortest_angle(double from, double to) {
    double d = std::remainder(to - from, 2.0 * kPi);  // in [-pi, pi]
    if (d <= -kPi) d += 2.0 * kPi;
    return d;
}

double pose_distance(const Pose& a, const Pose& b, double rho) {
    const double dx = b.x - a.x, dy = b.y - a.y, da = rho * shortest_angle(a.phi, b.phi);
    return std::sqrt(dx * dx + dy * dy + da * da);
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
    if (t <= 0.0) return a;
    if (t >= 1.0) return b;
    return Pose{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.phi + t * shortest_angle(a.phi, b.phi)};
}

}  // namespace vam
