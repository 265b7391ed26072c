#pragma once
// What every plan request shares, and a plan along a given pose path without the planner
// (`vam plan --along FILE` in a tree built with -DVAM_BUILD_PLANNER=OFF): the options
// (values.hpp) read into the settings, the query and the timing, checked, with the
// warnings about options that have no effect; the modes scheduled along the poses
// (vam::plan_along), rescheduled by time or stiffness when asked, timed, and written as
// the plan.json document a planned path has (docs/conventions.md sections 5, 6, 8 and 13).
// No planner: plan.hpp builds the planning job on these.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/path/plan_query.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/schedule.hpp"
#include "vam/path/settings.hpp"
#include "vam/requests/values.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::planner {
class PreparedRoadmap;
}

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

/// The timing options of `values` (command "plan"): the joint limits, the switch
/// duration, the sample rate or period and the blend (0.1 by default along a given pose
/// path); checked, errors naming the options. A joint limit not given is the `geometry`'s
/// actuator limit when it has one (docs/dynamics.md, "Actuator limits"), else the
/// option's default.
TrajectoryOptions read_timing(const OptionValues& values, bool along, const Geometry* geometry = nullptr);

/// A planned (or scheduled) path and what was made of it.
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

/// A checked plan along a given pose path, ready to run without a planner. The fields
/// a planning job (plan.hpp, PlanJob) has too are named as there.
struct AlongJob {
    PlanQuery query;  ///< along, its start and goal, the end modes, the seed
    PlanningSettings settings;
    /// The plan's memory budget, reported in plan.json as a planned path's (no planner
    /// uses it here).
    double max_memory_mb = kDefaultMemoryBudgetMb;
    TrajectoryOptions timing;
    bool timed = false;         ///< a trajectory is made for a solved plan
    bool by_time = false;       ///< the modes are rescheduled by timed duration (schedule "time")
    bool by_stiffness = false;  ///< ... by the smallest peak deflection (schedule "stiffness")
    std::string sample_option = "rate";  ///< "dt" or "rate": the option named when the period is refused
    std::vector<OptionWarning> warnings;
    /// The pose path's file and each pose's line (for messages); empty for an inline path.
    std::string along_file;
    std::vector<int> along_lines;
    Spelling spelling = Spelling::Cli;
};

/// Reads and checks `values` (command "plan") as read_plan_job does a plan with `along`,
/// for `context`: the model, the pose path, the end modes and seed, the timing and the
/// schedule, the stiffness options; the planner's options (planner, time, iterations,
/// max_memory, objective) are warned about as having no effect, as with the planner;
/// objective "duration", a prepared roadmap and planner_params are refused as there.
/// Without `along` (a start and goal, or the demonstration) it is vam::Error(InvalidInput)
/// naming the option: only a given pose path is planned without the planner. Throws
/// vam::Error naming the option as the caller spelled it.
AlongJob read_along_job(const OptionValues& values, const PlanContext& context);

/// Schedules `job`'s modes (vam::plan_along), reschedules and times it when asked and
/// assembles plan.json, as run_plan_job does a plan with `along`. Errors name the
/// options, and a pose of the path its file's line, as run_plan_job's do. Thread-safe.
PlanOutcome run_along_job(const AlongJob& job);

}  // namespace vam::requests
