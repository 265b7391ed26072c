#pragma once
// plan.json's "roadmap_repair" (docs/conventions.md section 6): what repairing a prepared
// roadmap for the plan's scene re-checked and dropped. Header-only, for the front ends
// that link vam::planner beside vam::io: vam::io itself stays free of the planner (and
// of OMPL).

#include <nlohmann/json.hpp>

#include "vam/planner/prepared_roadmap.hpp"

namespace vam::io {

/// The counts of planner::RoadmapRepair under its own names; `poses` is the number of
/// poses the roadmap held before the repair (what poses_checked is out of).
inline nlohmann::json roadmap_repair_document(const planner::RoadmapRepair& r, std::size_t poses) {
    return {{"obstacles_added", r.obstacles_added},
            {"obstacles_removed", r.obstacles_removed},
            {"full", r.full},
            {"poses", poses},
            {"poses_checked", r.poses_checked},
            {"poses_dropped", r.poses_dropped},
            {"nodes_dropped", r.nodes_dropped},
            {"edges_checked", r.edges_checked},
            {"motion_edges_dropped", r.motion_edges_dropped},
            {"time_s", r.time_s}};
}

}  // namespace vam::io
