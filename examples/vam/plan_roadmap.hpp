#pragma once
// The prepared roadmap `vam plan --roadmap` and `vam serve --roadmap` plan on: the file's,
// or the file's repaired in memory for another scene (docs/conventions.md section 13).

#include <cstddef>
#include <optional>
#include <string>

#include "vam/planner/prepared_roadmap.hpp"

namespace vam::cli {

struct RoadmapForScene {
    planner::PreparedRoadmap roadmap;
    /// Set when the settings' scene was not the file's and the roadmap was repaired for it.
    std::optional<planner::RoadmapRepair> repair;
    std::size_t poses = 0;  ///< poses of the file's roadmap (what poses_checked is out of)
};

/// `file` (read from `source`) for `settings`: as it is when they are its settings;
/// repaired for their scene when they differ from its in the scene alone (a line on
/// stderr says so, unless --quiet); any other difference is vam::Error(InvalidInput) on
/// --roadmap naming it.
RoadmapForScene roadmap_for(const planner::PreparedRoadmap& file, const PlanningSettings& settings,
                            const std::string& source);

/// "repaired in 0.12 s: 2 obstacles added, 3 removed; re-checked 40 of 2900 poses (...)":
/// the counts of a repair of a roadmap of `poses` poses, for a line of output.
std::string describe_repair(const planner::RoadmapRepair& repair, std::size_t poses);

}  // namespace vam::cli
