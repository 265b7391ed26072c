#pragma once
// One call from a query to a checked path: validate the start and goal, plan with the
// project's planners or OMPL's, simplify, re-check against the exact thresholds
// (docs/conventions.md section 5) and report. A path that fails the re-check is never returned.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vam/kinematics/indices.hpp"
#include "vam/path/path.hpp"
#include "vam/planner/objective_kind.hpp"
#include "vam/path/plan_query.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/planner/plan_report.hpp"
#include "vam/path/settings.hpp"
#include "vam/path/verify.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::planner {

/// The planners plan() can run.
enum class PlannerKind { Vamrm, Lattice, RRTConnect, RRTstar, InformedRRTstar, PRM, PRMstar, LazyPRMstar, BITstar };

/// What the registry knows of a planner.
struct PlannerInfo {
    PlannerKind kind;
    std::string name;         ///< as users write it ("vamrm", "RRTConnect", ...)
    std::string description;  ///< one line
    /// Whether it plans mode switches itself (vamrm, the lattice); OMPL's stock planners
    /// switch only through the switch-proposing sampler plan() gives them.
    bool plans_switches = false;
};

/// Every planner, the default (vamrm) first.
const std::vector<PlannerInfo>& planners();
const PlannerInfo& planner_info(PlannerKind kind);
/// The planner named `name`; throws vam::Error(InvalidInput) naming "planner" and
/// listing the known names otherwise.
PlannerKind parse_planner(const std::string& name);
const std::string& to_string(PlannerKind kind);
/// Planner names plan() accepts, the default ("vamrm") first.
const std::vector<std::string>& planner_names();
/// One line on what the named planner is; throws vam::Error for an unknown name.
std::string planner_description(const std::string& name);

/// A parameter a planner accepts through PlanRequest::planner_params (OMPL's declared
/// parameters for vamrm and OMPL's planners; the lattice's resolution and budget).
struct PlannerParameter {
    std::string name;
    std::string value;  ///< its default
    std::string range;  ///< OMPL's range suggestion ("lo:step:hi" or a list); may be empty
};
std::vector<PlannerParameter> planner_parameters(PlannerKind kind);

/// What OMPL prints while planning (progress at Info, warnings, errors), process-wide.
enum class LogLevel { Debug, Info, Warn, Error, None };
void set_log_level(LogLevel level);

/// What every plan answers, whoever makes it (plan() from scratch, a prepared roadmap's
/// PreparedRoadmap::plan(), or the modes scheduled along a given pose path): the query
/// of the path layer (vam/path/plan_query.hpp), which plans along a given pose path
/// without a planner too (vam::plan_along, vam/path/along.hpp).
using vam::PlanQuery;

/// A plan request: the query, the planner and its budget, and the settings every check
/// uses (PlanningSettings: the mechanism, the index, the thresholds, the allowed modes,
/// the payload wrench, the switch cost). Each fact has one field.
struct PlanRequest : PlanQuery {
    PlannerKind planner = PlannerKind::Vamrm;
    Objective objective = Objective::Length;
    /// Planner parameters by name (planner_parameters()); values as text, parsed by the
    /// planner. An unknown name or a bad value is invalid input naming it.
    std::map<std::string, std::string> planner_params;
    /// Wall-clock budget in seconds; used only when iterations is 0.
    double time_limit_s = 1.0;
    /// When positive, the budget is this many planner iterations (for vamrm: roadmap
    /// samples) and no clock is consulted, so the result depends on the seed alone.
    std::size_t iterations = 0;
    /// A wall-clock cap in seconds that holds whatever the budget, with `iterations` too
    /// (a server's --max-plan-time); planning stops there as when its budget runs out
    /// (the best path found so far, or NoPath). 0: no cap, the budget alone.
    double max_wall_time_s = 0.0;
    /// Set by another thread to stop the planning (a server shutting down): checked
    /// where the budget is, it ends the search as a spent budget does. Null: only the
    /// budget and the cap end it.
    std::shared_ptr<const std::atomic<bool>> cancel;
    /// Budget of the planner's own data in megabytes (10^6 bytes): vamrm's roadmap
    /// prunes itself to stay within it (roadmap.hpp), the lattice stops its search
    /// before its graph would exceed it. OMPL's stock planners ignore it.
    double max_memory_mb = kDefaultMemoryBudgetMb;
    /// Mechanism, index, exact thresholds, planning margins, allowed modes, payload
    /// wrench, switch cost, check step.
    PlanningSettings settings;
    /// How a path is timed (time_parameterize): required by Objective::Duration, which
    /// returns the candidate whose trajectory under these options is shortest; ignored
    /// by the other objectives.
    std::optional<TrajectoryOptions> timing;

    /// Throws vam::Error naming the field ("start.x", "time_limit_s", "along", "timing",
    /// a timing option's own name, ...). Checks values only; whether start and goal are valid poses is plan()'s job.
    void validate() const;
};

/// Plans `request`: from scratch, or along request.along when it is given. Throws
/// vam::Error(InvalidInput) for a bad request and for a start or goal that is
/// unreachable, valid in no mode (the message lists, mode by mode, the kappa_F^-1 and
/// psi values against the thresholds), valid only inside the planning margins, or not
/// valid in the requested mode. Returns NoPath when the budget ran out.
/// If the simplified path fails the exact re-check the planner's own path is returned
/// when it passes; when neither passes, throws vam::Error(Internal) with the re-check's
/// reason: no unchecked path ever leaves this function.
/// Not thread-safe: it seeds OMPL's process-wide generator (that is what makes a
/// seed reproduce a run), so run one plan() at a time per process.
PlanResult plan(const PlanRequest& request);

/// The built-in demonstration query (`vam plan` without --start and --goal), default
/// settings otherwise: start (4.2, 0.25, 10 deg), valid only in modes {4, 7}, low in
/// the workspace near the base line A1A2; goal (7.65, 3.6, 10 deg), valid only in
/// {3, 6}, at the right beside A2A3. No single mode is valid at both ends, so every
/// path switches at least once; the VAM joins them across the middle of the workspace.
PlanRequest demonstration_request();

/// Why a pose cannot be a start or goal, in the words of plan()'s errors: the path
/// layer's (vam/path/plan_query.hpp), which every planner and plan_along() share.
using vam::describe_endpoint_problem;

}  // namespace vam::planner
