// Validation of plan requests (the query's own, and its start and goal poses, are the path
// layer's: vam/path/plan_query.hpp).

#include <cstdio>
#include <string>

#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/objective.hpp"
#include "vam/planner/planner.hpp"

namespace vam::planner {
namespace {

/// Six significant digits: enough to tell poses apart in a message.
std::string rounded_text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}
}  // namespace

void PlanRequest::validate() const {
    PlanQuery::validate();
    // Checked even when iterations bound the work: a negative limit is a mistake.
    require_finite("time_limit_s", time_limit_s);
    if (!(time_limit_s > 0.0)) throw_invalid("time_limit_s", "must be positive, got " + rounded_text(time_limit_s));
    require_finite("max_wall_time_s", max_wall_time_s);
    if (max_wall_time_s < 0.0)
        throw_invalid("max_wall_time_s", "must be a number of seconds >= 0 (0: no cap), got " + rounded_text(max_wall_time_s));
    if (seed == 0) throw_invalid("seed", "must be at least 1 (OMPL's generator cannot be seeded with 0)");
    require_finite("max_memory_mb", max_memory_mb);
    if (!(max_memory_mb >= kMinMemoryBudgetMb)) {
        throw_invalid("max_memory_mb",
                      "must be at least " + rounded_text(kMinMemoryBudgetMb) + " MB, got " + rounded_text(max_memory_mb));
    }
    // The planners count their budget in bytes (std::size_t): 1e7 MB keeps that exact.
    if (max_memory_mb > 1e7)
        throw_invalid("max_memory_mb", "must be at most 1e7 MB (10 TB), got " + rounded_text(max_memory_mb));
    settings.validate();
    if (objective == Objective::Duration) {
        if (!timing)
            throw_invalid("timing", "the duration objective times every candidate path: it needs the timing options "
                                    "(velocity, acceleration and jerk limits, switch duration)");
        if (!along.empty())
            throw_invalid("objective", "duration plans a path; along a given pose path the modes are chosen by "
                                       "duration with the schedule by time");
    }
    if (timing) timing->validate();
}

}  // namespace vam::planner
