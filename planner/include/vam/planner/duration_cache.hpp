#pragma once
// The timed durations of the duration objective's candidate paths (docs/planner.md,
// "Plans chosen by duration"), each computed once: a path planned at several switch
// costs, or met again after its modes were rescheduled by time, is not timed again.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>

#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::planner {

/// The exact durations (time_parameterize(settings, path, timing).duration) of paths
/// under one settings and timing, keyed by the path's poses (their bits) and modes: two
/// paths with the same key are timed alike. Keeps references to `settings` and
/// `timing`, which must outlive it.
class TimedPathCache {
public:
    TimedPathCache(const PlanningSettings& settings, const TrajectoryOptions& timing);

    /// The path's duration: from the cache, or timed now and kept. Throws what
    /// time_parameterize throws (a path that cannot be timed is not kept).
    double duration(const ModePath& path);

    /// The kept duration of the path, if any.
    std::optional<double> find(const ModePath& path) const;

    /// reschedule_by_time(settings, timing, start_mode, goal_mode, result): the durations
    /// it timed on the way, of the given path and of the rescheduled one, are kept (each
    /// is that path's time_parameterize duration). Throws what reschedule_by_time throws.
    TimeSchedule reschedule(std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode,
                            PlanResult& result);

    /// The same schedule as reschedule() (switches at the path's own poses): schedule_by_time
    /// with every path it times timed through this cache (a run is a path: kept, and not
    /// timed again by a later schedule), with `stopped()` asked before each timing the
    /// cache cannot answer. Returns the schedule, with `result` taking the re-checked path
    /// as reschedule() does; empty, `result` unchanged, when `stopped()` said so first (the
    /// durations timed until then stay kept). Throws what reschedule() throws.
    std::optional<TimeSchedule> reschedule(std::optional<ActuatingMode> start_mode,
                                           std::optional<ActuatingMode> goal_mode, PlanResult& result,
                                           const std::function<bool()>& stopped);

    /// Paths timed by duration() (each once), and durations returned from the cache.
    std::size_t timings() const { return timings_; }
    std::size_t hits() const { return hits_; }

private:
    static std::string key(const ModePath& path);

    const PlanningSettings& settings_;
    const TrajectoryOptions& timing_;
    std::unordered_map<std::string, double> durations_;
    std::size_t timings_ = 0, hits_ = 0;
};

}  // namespace vam::planner
