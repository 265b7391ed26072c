#include "vam/path/angle.hpp"

#include <cmath>

#include "vam/kinematics/pose.hpp"

namespace vam {

double wrap_angle(double phi) {
    if (phi >= -kPi && phi <= kPi) return phi;
    double r = std::fmod(phi + kPi, 2.0 * kPi);
    if (r < 0.0) r += 2.0 * kPi;
    return r - kPi;
}

}  // namespace vam
