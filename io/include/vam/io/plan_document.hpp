#pragma once
// plan.json, the document every planning front end writes (docs/conventions.md section 6).

#include <string>

#include <nlohmann/json.hpp>

#include "vam/path/plan_result.hpp"

namespace vam::io {

/// plan.json: status, cost, length, switches, clutch_changes, timings, planner, seed,
/// switch_cost, the extreme indices with where they occur, and the waypoints (start
/// first, goal last, phi in degrees); no waypoints unless solved; for the lattice
/// planner, "lattice": the spacing it searched.
std::string plan_json(const PlanResult& result);
/// The same document as JSON, for callers that add to it (e.g. the trajectory summary).
nlohmann::json plan_document(const PlanResult& result);

}  // namespace vam::io
