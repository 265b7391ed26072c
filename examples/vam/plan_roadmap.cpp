#include "plan_roadmap.hpp"

#include <cstdio>
#include <iostream>

#include "cli_output.hpp"
#include "vam/kinematics/error.hpp"

namespace vam::cli {

RoadmapForScene roadmap_for(const planner::PreparedRoadmap& file, const PlanningSettings& settings,
                            const std::string& source) {
    // Any difference but the scene's is named first, as when the scenes agree.
    PlanningSettings same_scene = settings;
    same_scene.scene = file.settings().scene;
    const std::string other = file.difference(same_scene);
    if (!other.empty()) throw_invalid("--roadmap", source + ": " + other);
    RoadmapForScene r{file, std::nullopt, file.stats().poses};
    if (file.difference(settings).empty()) return r;
    planner::RoadmapRepair report;
    r.roadmap = file.repaired(settings, &report);
    r.repair = report;
    if (!quiet()) std::cerr << "roadmap: " << source << " " << describe_repair(report, r.poses) << "\n";
    return r;
}

std::string describe_repair(const planner::RoadmapRepair& r, std::size_t poses) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "repaired in %.2f s: %zu obstacles added, %zu removed%s; re-checked %zu of %zu poses (%zu dropped, "
                  "%zu nodes) and %zu motions (%zu pose-mode motions dropped)",
                  r.time_s, r.obstacles_added, r.obstacles_removed,
                  r.full ? " (a scene value besides the obstacles changed, or the roadmap had none: everything re-checked)" : "", r.poses_checked, poses,
                  r.poses_dropped, r.nodes_dropped, r.edges_checked, r.motion_edges_dropped);
    return line;
}

}  // namespace vam::cli
