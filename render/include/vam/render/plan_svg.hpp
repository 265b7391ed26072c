#pragma once
// The picture of a plan (`vam plan --svg`, the demonstration's plan.svg).

#include <string>

#include "vam/kinematics/pose.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"

namespace vam {

/// The workspace validity map at the start's orientation (union over the modes), the
/// path coloured by mode with a legend, the switches marked, and the mechanism drawn
/// at the start, the goal and every switch. `start` and `goal` are the query's (drawn
/// when the result has no path).
std::string plan_svg(const PlanResult& result, const PlanningSettings& settings, const Pose& start, const Pose& goal);

}  // namespace vam
