#pragma once
// The API's requests, read strictly (docs/conventions.md section 12): the project's bounded
// JSON reader, unknown keys and wrong types are errors naming the key, every value
// checked by the validator the CLI uses.

#include <map>
#include <string>
#include <vector>

#include "vam/kinematics/pose.hpp"
#include "vam/planner/planner.hpp"
#include "vam/server/server.hpp"

namespace vam::server {

struct IndicesRequest {
    std::vector<Pose> poses;  ///< phi in radians
    int mode = 0;             ///< 1-8, or 0 for all eight
};
/// {"poses": [[x, y, phi_deg], ...], "mode": 0..8}; throws vam::Error naming the key.
IndicesRequest parse_indices_request(const std::string& body, const ServerSettings& settings);

struct MapRequest {
    double phi = 0.0;  ///< radians
    int grid = 101;
};
/// ?phi_deg=F&grid=N, both optional; a grid over settings.max_grid names the cap.
MapRequest parse_map_request(const std::multimap<std::string, std::string>& query, const ServerSettings& settings);

/// {"start", "goal", "time", "iterations", "seed", "switch_cost", "scene"}; the request's
/// settings are the server's mechanism and scene (the body's scene replaces it), the
/// CLI's defaults otherwise; a time over settings.max_plan_time_s names the cap.
planner::PlanRequest parse_plan_request(const std::string& body, const ServerSettings& settings);

}  // namespace vam::server
