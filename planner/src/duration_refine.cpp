// The duration objective's last step (docs/planner.md, "Plans chosen by duration"): the
// fastest candidate's interior poses moved where its exact timed duration falls.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"

namespace vam::planner::detail {
namespace {

/// The pattern search of refine_by_time on `path` (timed `duration`).
bool search_by_time(const PlanningSettings& settings, const ModeEvaluator& ev, TimedPathCache& durations,
                    ModePath& path, double& duration, int max_timings, double step_share,
                    const std::function<bool()>& stopped);

}  // namespace

bool refine_by_time(const PlanningSettings& settings, TimedPathCache& durations, ModePath& path, double& duration,
                    int max_timings, const std::function<bool()>& stopped) {
    if (path.waypoints.size() < 2 || max_timings <= 0) return false;
    const double rho = settings.mechanism.characteristic_length();
    const ModeEvaluator ev = settings.planning_evaluator();
    // First the path's own interior poses, by a tenth of its mean motion; then the
    // result with the midpoint of each same-mode motion added (where both halves are
    // valid in the mode, on a path of at most kMaxMotions motions), by a quarter, so that
    // a straight motion may bend too. Each phase has half the timings.
    constexpr std::size_t kMaxMotions = 12;
    ModePath own = path;
    double own_duration = duration;
    const int half = max_timings / 2;
    search_by_time(settings, ev, durations, own, own_duration, half, 0.1, stopped);
    ModePath work;
    work.waypoints.push_back(own.waypoints.front());
    for (std::size_t k = 1; k < own.waypoints.size(); ++k) {
        const Waypoint& a = own.waypoints[k - 1];
        const Waypoint& b = own.waypoints[k];
        if (own.waypoints.size() <= kMaxMotions + 1 && a.mode == b.mode && !motion::same_pose(a.pose, b.pose)) {
            const Pose mid = interpolate(a.pose, b.pose, 0.5);
            if (motion::motion_valid(ev, a.pose, mid, a.mode, rho, settings.check_step) &&
                motion::motion_valid(ev, mid, b.pose, a.mode, rho, settings.check_step))
                work.waypoints.push_back(Waypoint{mid, a.mode});
        }
        work.waypoints.push_back(b);
    }
    double work_duration = own_duration;
    if (work.waypoints.size() != own.waypoints.size() && !stopped()) {
        try {
            work_duration = durations.duration(work);
            search_by_time(settings, ev, durations, work, work_duration, max_timings - half - 1, 0.25, stopped);
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            work_duration = std::numeric_limits<double>::infinity();
        }
    }
    if (work_duration < own_duration) own = std::move(work), own_duration = work_duration;
    if (!(own_duration < duration)) return false;
    path = std::move(own);
    duration = own_duration;
    return true;
}

namespace {

bool search_by_time(const PlanningSettings& settings, const ModeEvaluator& ev, TimedPathCache& durations,
                    ModePath& path, double& duration, int max_timings, double step_share,
                    const std::function<bool()>& stopped) {
    const std::size_t n = path.waypoints.size();
    if (n < 3 || max_timings <= 0) return false;
    const double rho = settings.mechanism.characteristic_length();
    // Movable: an interior waypoint whose neighbours are in its mode and at other poses
    // (not a switch pose, which is written twice).
    const auto movable = [&](std::size_t k) {
        const Waypoint& w = path.waypoints[k];
        const Waypoint& a = path.waypoints[k - 1];
        const Waypoint& b = path.waypoints[k + 1];
        return a.mode == w.mode && b.mode == w.mode && !motion::same_pose(a.pose, w.pose) &&
               !motion::same_pose(b.pose, w.pose);
    };
    double step = 0.0;  // step_share of the mean motion in the path metric
    for (std::size_t k = 1; k < n; ++k) step += pose_distance(path.waypoints[k - 1].pose, path.waypoints[k].pose, rho);
    step *= step_share / static_cast<double>(n - 1);
    if (!(step > 0.0)) return false;
    int timings = 0;
    bool improved = false;
    // A pattern search: each movable pose tries a step along +-x, +-y, +-phi (phi by
    // step / rho, the metric's scale); a valid move that shortens the timed duration is
    // kept; a pass without one halves the step, three times at most.
    for (int level = 0; level < 3 && timings < max_timings; ++level, step *= 0.5) {
        bool moved = true;
        while (moved && timings < max_timings) {
            moved = false;
            for (std::size_t k = 1; k + 1 < n && timings < max_timings; ++k) {
                if (!movable(k)) continue;
                for (int d = 0; d < 6 && timings < max_timings; ++d) {
                    if (stopped()) return improved;
                    Pose p = path.waypoints[k].pose;
                    const double s = d % 2 ? -step : step;
                    if (d < 2) p.x += s;
                    else if (d < 4) p.y += s;
                    else p.phi += s / rho;
                    const ActuatingMode m = path.waypoints[k].mode;
                    if (!motion::motion_valid(ev, path.waypoints[k - 1].pose, p, m, rho, settings.check_step) ||
                        !motion::motion_valid(ev, p, path.waypoints[k + 1].pose, m, rho, settings.check_step))
                        continue;
                    ModePath trial = path;
                    trial.waypoints[k].pose = p;
                    double t = 0.0;
                    try {
                        ++timings;
                        t = durations.duration(trial);
                    } catch (const Error& e) {
                        if (e.kind() != Error::Kind::InvalidInput) throw;
                        continue;
                    }
                    if (t < duration) {
                        path = std::move(trial);
                        duration = t;
                        moved = improved = true;
                    }
                }
            }
        }
    }
    return improved;
}

}  // namespace
}  // namespace vam::planner::detail
