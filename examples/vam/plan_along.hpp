#pragma once
// `vam plan --along`: actuating modes scheduled along a given pose path.

#include <string>

#include "vam/planner/planner.hpp"

namespace vam::cli {

/// Reads the pose path (CSV header x,y,phi_deg), schedules the modes along it under
/// the request's settings, switch cost and start / goal modes, re-checks the result
/// and reports it like plan(). Throws vam::Error naming the file and line for bad
/// input; NoPath when no schedule keeps every pose valid.
vam::PlanResult plan_along(const std::string& csv_path, const planner::PlanRequest& request);

}  // namespace vam::cli
