#pragma once
// A plan request of any front end: the options (values.hpp) read into the library's
// PlanRequest and TrajectoryOptions, checked, with the warnings about options that have
// no effect; then planned (from scratch, along a given pose path, or on a prepared
// roadmap repaired for the scene), rescheduled by time when asked, timed, and written
// as the plan.json document (docs/conventions.md sections 5, 6, 8 and 13). Built with the
// planner; what a plan along a given pose path needs alone is along.hpp, which is not.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/requests/along.hpp"
#include "vam/requests/values.hpp"

namespace vam::requests {

/// A prepared roadmap for the settings of a request: the given one when they are its
/// settings, or repaired for their scene when they differ in the scene alone (any
/// other difference is vam::Error(InvalidInput) naming `what`).
struct RoadmapForScene {
    std::shared_ptr<const planner::PreparedRoadmap> roadmap;
    /// Set when the scene was not the roadmap's: what the repair re-checked and dropped.
    std::optional<planner::RoadmapRepair> repair;
    std::size_t poses = 0;  ///< poses of the given roadmap (what poses_checked is out of)
};
RoadmapForScene roadmap_for_scene(const std::shared_ptr<const planner::PreparedRoadmap>& roadmap,
                                  const PlanningSettings& settings, const std::string& what, const std::string& source);

/// What a roadmap holds and how it was built: samples, poses, nodes, motion_edges,
/// switch_edges, build_time_s, memory_mb, memory_limited, repairs, seed, neighbours.
nlohmann::json roadmap_stats_document(const planner::PreparedRoadmap& roadmap);

/// "repaired in 0.12 s: 2 obstacles added, 3 removed; re-checked 40 of 2900 poses (...)".
std::string describe_repair(const planner::RoadmapRepair& repair, std::size_t poses);

/// A checked plan request, ready to run.
struct PlanJob {
    planner::PlanRequest request;
    bool demonstration = false;  ///< the built-in query (no start, goal or pose path given)
    /// The timing options; used when the path is timed or rescheduled by time.
    TrajectoryOptions timing;
    bool timed = false;    ///< a trajectory is made for a solved plan
    bool by_time = false;  ///< the modes are rescheduled by timed duration (schedule "time")
    /// The modes are rescheduled by the smallest peak deflection (schedule "stiffness",
    /// docs/elastostatics.md); needs the process wrench.
    bool by_stiffness = false;
    /// The option that set the sample period ("dt", or "rate" by default), named when
    /// the period is refused.
    std::string sample_option = "rate";
    /// The roadmap planned on (repaired for the request's scene), when there is one.
    std::optional<RoadmapForScene> roadmap;
    std::vector<OptionWarning> warnings;
    /// A pose path read from a file: its name and each pose's line (for messages).
    std::string along_file;
    std::vector<int> along_lines;
    Spelling spelling = Spelling::Cli;
};

/// Reads and checks `values` (command "plan") for `context`. Throws vam::Error naming
/// the option as the caller spelled it.
PlanJob read_plan_job(const OptionValues& values, const PlanContext& context);

/// Plans `job` and assembles its document. Not thread-safe from scratch (planner::plan
/// seeds OMPL's generator): a front end runs one at a time; roadmap queries may run at
/// once. Errors name the options as read_plan_job's do.
PlanOutcome run_plan_job(const PlanJob& job);

/// A prepared roadmap to build (`vam roadmap build`, vam.Roadmap.build): the model and the
/// build's budget, read from the option table's "build" entries.
struct RoadmapBuildJob {
    PlanningSettings settings;
    planner::RoadmapBuildOptions options;
};

/// Reads a roadmap build: geometry, scene, index, length and thresholds as a plan's,
/// then time (or samples, which replaces it), seed, neighbours and max_memory, each
/// within the table's bounds and named as the caller spells it. Unusual thresholds are
/// added to `warnings`. Giving both time and samples is invalid input.
RoadmapBuildJob read_roadmap_build(const OptionValues& values, std::vector<OptionWarning>& warnings);

}  // namespace vam::requests
