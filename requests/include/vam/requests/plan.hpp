#pragma once
// A plan request of any front end: the options (values.hpp) read into the library's
// PlanRequest and TrajectoryOptions, checked, with the warnings about options that have
// no effect; then planned (from scratch, along a given pose path, or on a prepared
// roadmap repaired for the scene), rescheduled by time when asked, timed, and written
// as the plan.json document (docs/conventions.md sections 5, 6, 8 and 13).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/path/schedule.hpp"
#include "vam/requests/values.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::requests {

/// What a front end knows beyond the options.
struct PlanContext {
    FrontEnd front_end = kCli;
    /// The settings a plan starts from before the options (the server's: the served
    /// mechanism and scene); empty: the defaults.
    std::optional<PlanningSettings> base;
    /// A prepared roadmap to plan on (the server's --roadmap), named `roadmap_source`
    /// in messages. The vam program's --roadmap option names a file instead.
    std::shared_ptr<const planner::PreparedRoadmap> roadmap;
    std::string roadmap_source;
    /// Caps of a server: a time over max_time_s (named by max_time_flag) or iterations
    /// over max_iterations are refused naming the cap.
    std::optional<double> max_time_s;
    std::string max_time_flag;
    std::optional<std::size_t> max_iterations;
    /// Without start and goal: the demonstration query (the program and Python), or an
    /// error (the server).
    bool demonstration_without_ends = true;
    /// Whether a solved plan is timed whatever the options say (the server's page plays it).
    bool always_timed = false;
};

/// A warning about the options; `ineffective` for an option with no effect in the
/// run, else one that makes little sense (Python's IneffectiveOptionWarning / OptionWarning).
struct OptionWarning {
    std::string text;
    bool ineffective = true;
};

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

/// The timing options of `values` (command "plan"): the joint limits, the switch
/// duration, the sample rate or period and the blend (0.1 by default along a given pose
/// path); checked, errors naming the options. A joint limit not given is the `geometry`'s
/// actuator limit when it has one (docs/dynamics.md, "Actuator limits"), else the
/// option's default.
TrajectoryOptions read_timing(const OptionValues& values, bool along, const Geometry* geometry = nullptr);

/// Reads and checks `values` (command "plan") for `context`. Throws vam::Error naming
/// the option as the caller spelled it.
PlanJob read_plan_job(const OptionValues& values, const PlanContext& context);

struct PlanOutcome {
    PlanResult result;
    std::optional<TimeSchedule> by_time;
    std::optional<StiffnessSchedule> by_stiffness;
    std::optional<Trajectory> trajectory;  ///< with job.timed and a solved plan
    /// plan.json: io::plan_document, with "roadmap_repair", "schedule", "deflection" (with a
    /// process wrench, io::path_deflection_document) and the trajectory's summary as
    /// "trajectory".
    nlohmann::json document;
};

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
