// plan()'s bridges to the lattice baseline, the mode scheduler and the simplifier.

#include <ompl/util/Time.h>

#include "planner_internal.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/schedule.hpp"
#include "vam/planner/simplify.hpp"

namespace vam::planner::detail {

namespace {
// plan_along() switches between the given poses too, at this spacing (path metric).
constexpr double kScheduleSegment = 0.05;
}  // namespace

PlannerRun run_lattice(const PlanRequest& request, ModeSet, ModeSet) {
    LatticeOptions options;
    options.start_mode = request.start_mode;
    options.goal_mode = request.goal_mode;
    // The lattice is deterministic; a work budget bounds its search instead of samples.
    if (request.iterations > 0) options.max_expansions = request.iterations;
    options.max_memory_mb = request.max_memory_mb;
    const ompl::time::point t0 = ompl::time::now();
    const LatticeResult lattice = plan_lattice(request.settings, request.start, request.goal, options);
    PlannerRun run;
    run.planning_time_s = ompl::time::seconds(ompl::time::now() - t0);
    run.solved = lattice.solved;
    run.memory_mb = static_cast<double>(lattice.memory_bytes) / 1e6;
    if (run.solved) {
        run.path = lattice.path;
        run.time_to_first_s = run.planning_time_s;
    } else {
        run.reason = "lattice: " + lattice.reason;
    }
    return run;
}

PlannerRun run_schedule(const PlanRequest& request, const std::vector<Pose>& poses) {
    ScheduleOptions options;
    options.max_segment = kScheduleSegment;
    options.start_mode = request.start_mode;
    options.goal_mode = request.goal_mode;
    const ompl::time::point t0 = ompl::time::now();
    const ScheduleResult schedule = schedule_modes(request.settings, poses, options);
    PlannerRun run;
    run.planning_time_s = ompl::time::seconds(ompl::time::now() - t0);
    run.solved = schedule.ok;
    if (run.solved) {
        run.path = schedule.path;
        run.time_to_first_s = run.planning_time_s;
    } else {
        run.reason = schedule.failure.reason;
    }
    return run;
}

ModePath simplify_for_plan(const ModePath& path, const PlanningSettings& settings, unsigned seed) {
    SimplifyOptions options;
    options.seed = seed;
    return simplify_path(settings, path, options);
}

}  // namespace vam::planner::detail
