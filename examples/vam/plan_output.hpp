#pragma once
// What `vam plan` writes: plan.json (docs/conventions.md section 6) and the plan.svg picture.

#include <string>

#include <nlohmann/json.hpp>

#include "vam/planner/planner.hpp"

namespace vam::cli {

/// plan.json: status, cost, length, switches, clutch_changes, timings, planner, seed,
/// switch_cost, the extreme indices with where they occur, and the waypoints (start
/// first, goal last, phi in degrees); no waypoints unless solved.
std::string plan_json(const planner::PlanResult& result);
/// The same document as JSON, for callers that add to it (e.g. the trajectory summary).
nlohmann::json plan_document(const planner::PlanResult& result);

/// The workspace validity map at the start's orientation (union over the modes), the
/// path coloured by mode with a legend, the switches marked, and the mechanism drawn
/// at the start, the goal and every switch.
std::string plan_svg(const planner::PlanResult& result, const planner::PlanRequest& request);

}  // namespace vam::cli
