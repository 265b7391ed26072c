// The duration objective's cache of timed candidate paths (duration_cache.hpp).

#include "vam/planner/duration_cache.hpp"

namespace vam::planner {

TimedPathCache::TimedPathCache(const PlanningSettings& settings, const TrajectoryOptions& timing)
    : settings_(settings), timing_(timing) {}

std::string TimedPathCache::key(const ModePath& path) {
    std::string k;
    k.reserve(path.waypoints.size() * (3 * sizeof(double) + 1));
    for (const Waypoint& w : path.waypoints) {
        const double v[3] = {w.pose.x, w.pose.y, w.pose.phi};
        k.append(reinterpret_cast<const char*>(v), sizeof v);
        k.push_back(static_cast<char>(w.mode.number()));
    }
    return k;
}

double TimedPathCache::duration(const ModePath& path) {
    std::string k = key(path);
    if (const auto it = durations_.find(k); it != durations_.end()) {
        ++hits_;
        return it->second;
    }
    const double d = time_parameterize(settings_, path, timing_).duration;
    ++timings_;
    durations_.emplace(std::move(k), d);
    return d;
}

std::optional<double> TimedPathCache::find(const ModePath& path) const {
    if (const auto it = durations_.find(key(path)); it != durations_.end()) return it->second;
    return std::nullopt;
}

TimeSchedule TimedPathCache::reschedule(std::optional<ActuatingMode> start_mode,
                                        std::optional<ActuatingMode> goal_mode, PlanResult& result) {
    const ModePath given = result.path;
    TimeSchedule t = reschedule_by_time(settings_, timing_, start_mode, goal_mode, result);
    // schedule_by_time times the given path (given_duration) and its result (duration),
    // each with time_parameterize under the same settings and timing.
    durations_.emplace(key(given), t.given_duration);
    durations_.emplace(key(result.path), t.duration);
    return t;
}

}  // namespace vam::planner
