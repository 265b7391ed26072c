#pragma once
// A pose in messages, its numbers as number_text writes them (vam/base/number_text.hpp).

#include <string>

#include "vam/base/number_text.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

/// "(x, y, phi deg)" with phi in degrees.
inline std::string pose_text(const Pose& p) {
    return "(" + number_text(p.x) + ", " + number_text(p.y) + ", " + number_text(rad_to_deg(p.phi)) + " deg)";
}

}  // namespace vam
