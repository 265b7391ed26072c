// The duration objective's schedule by time that a deadline can stop (duration_cache.hpp):
// schedule_by_time (docs/dynamics.md, "Mode choice by time") at the path's own poses,
// each path it times timed through the cache of timed paths, the stop asked before each
// timing the cache cannot answer.

#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/duration_cache.hpp"

namespace vam::planner {

std::optional<TimeSchedule> TimedPathCache::reschedule(std::optional<ActuatingMode> start_mode,
                                                       std::optional<ActuatingMode> goal_mode, PlanResult& result,
                                                       const std::function<bool()>& stopped) {
    const ScheduleDuration through_cache = [&](const ModePath& path) -> std::optional<double> {
        if (const std::optional<double> kept = find(path)) return kept;
        if (stopped()) return std::nullopt;
        return duration(path);
    };
    std::optional<TimeSchedule> out =
        schedule_by_time(settings_, result.path, timing_, start_mode, goal_mode, 0.0, through_cache);
    if (!out) return std::nullopt;
    const ModePath& path = out->path;
    const PathCheck check = verify_path(settings_.exact_evaluator(), path, 0.0, path.waypoints.front().pose,
                                        path.waypoints.back().pose);
    if (!check.ok) throw Error(Error::Kind::Internal, "schedule", "the time schedule failed the re-check: " + check.reason);
    const double rho = settings_.mechanism.characteristic_length();
    result.cost = path.cost(rho, settings_.switch_cost);
    result.take_checked_path(path, check, rho);
    return out;
}

}  // namespace vam::planner
