// The duration objective's last step (docs/planner.md, "Plans chosen by duration"): the
// fastest candidate's interior poses moved where its exact timed duration falls.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "duration_internal.hpp"
#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"

namespace vam::planner::detail {
namespace {

/// The pattern search of refine_by_time on `path` (`duration` by the cache's timing),
/// `confirm` called on the path after each pass that moved a pose; returns the timings made.
int search_by_time(const PlanningSettings& settings, const ModeEvaluator& ev, TimedPathCache& durations,
                   ModePath& path, double& duration, int max_timings, double step_share,
                   const std::function<bool()>& stopped, const std::function<void(const ModePath&)>& confirm);

}  // namespace

bool refine_by_time(const PlanningSettings& settings, TimedPathCache& durations, TimedPathCache& rough,
                    ModePath& path, double& duration, int max_timings, const std::function<bool()>& stopped) {
    return refine_by_time(settings, durations, rough, path, duration, max_timings, stopped, stopped);
}

bool refine_by_time(const PlanningSettings& settings, TimedPathCache& durations, TimedPathCache& rough,
                    ModePath& path, double& duration, int max_timings, const std::function<bool()>& stopped,
                    const std::function<bool()>& stop_confirm) {
    if (path.waypoints.size() < 2 || max_timings <= 0 || stopped()) return false;
    const double rho = settings.mechanism.characteristic_length();
    const ModeEvaluator ev = settings.planning_evaluator();
    // The pattern search moves by the rough timing; the path after each pass that moved
    // a pose is timed exactly and kept as the best only when it is faster (so a stop
    // keeps the last such path).
    ModePath best = path;
    double best_duration = duration;
    const auto confirm = [&](const ModePath& p) {
        if (stop_confirm() && !durations.find(p)) return;
        double d = 0.0;
        try {
            d = durations.duration(p);
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            return;
        }
        if (d < best_duration) best = p, best_duration = d;
    };
    const auto rough_duration = [&](const ModePath& p) {
        try {
            return rough.duration(p);
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            return std::numeric_limits<double>::infinity();
        }
    };
    // First the path's own interior poses, by a tenth of its mean motion; then the
    // result with the midpoint of each same-mode motion added (where both halves are
    // valid in the mode, on a path of at most kMaxMotions motions), by a quarter, so that
    // a straight motion may bend too. Each phase has half the timings.
    constexpr std::size_t kMaxMotions = 12;
    const int half = max_timings / 2;
    ModePath own = path;
    double own_rough = rough_duration(own);
    int used = search_by_time(settings, ev, rough, own, own_rough, half, 0.1, stopped, confirm);
    ModePath work;
    work.waypoints.push_back(best.waypoints.front());
    for (std::size_t k = 1; k < best.waypoints.size(); ++k) {
        const Waypoint& a = best.waypoints[k - 1];
        const Waypoint& b = best.waypoints[k];
        if (best.waypoints.size() <= kMaxMotions + 1 && a.mode == b.mode && !motion::same_pose(a.pose, b.pose)) {
            const Pose mid = interpolate(a.pose, b.pose, 0.5);
            if (motion::motion_valid(ev, a.pose, mid, a.mode, rho, settings.check_step) &&
                motion::motion_valid(ev, mid, b.pose, a.mode, rho, settings.check_step))
                work.waypoints.push_back(Waypoint{mid, a.mode});
        }
        work.waypoints.push_back(b);
    }
    if (work.waypoints.size() != best.waypoints.size() && !stopped()) {
        double work_rough = rough_duration(work);
        if (std::isfinite(work_rough))
            search_by_time(settings, ev, rough, work, work_rough, max_timings - used - 1, 0.25, stopped, confirm);
    }
    if (!(best_duration < duration)) return false;
    path = std::move(best);
    duration = best_duration;
    return true;
}

namespace {

int search_by_time(const PlanningSettings& settings, const ModeEvaluator& ev, TimedPathCache& durations,
                   ModePath& path, double& duration, int max_timings, double step_share,
                   const std::function<bool()>& stopped, const std::function<void(const ModePath&)>& confirm) {
    const std::size_t n = path.waypoints.size();
    if (n < 3 || max_timings <= 0) return 0;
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
    if (!(step > 0.0)) return 0;
    int timings = 0;
    // A pattern search: each movable pose tries a step along +-x, +-y, +-phi (phi by
    // step / rho, the metric's scale); a valid move that shortens the duration is kept
    // and tried again along the same direction (the opposite one is then not tried);
    // the path is confirmed after each pass that moved a pose; a pass without one
    // halves the step, three times at most.
    for (int level = 0; level < 3 && timings < max_timings; ++level, step *= 0.5) {
        bool moved = true;
        while (moved && timings < max_timings) {
            moved = false;
            for (std::size_t k = 1; k + 1 < n && timings < max_timings; ++k) {
                if (!movable(k)) continue;
                for (int d = 0; d < 6 && timings < max_timings; ++d) {
                    bool kept = true, dir_moved = false;
                    for (int repeat = 0; kept && repeat < 4 && timings < max_timings; ++repeat) {
                        kept = false;
                        if (stopped()) {
                            if (moved) confirm(path);
                            return timings;
                        }
                        Pose p = path.waypoints[k].pose;
                        const double s = d % 2 ? -step : step;
                        if (d < 2) p.x += s;
                        else if (d < 4) p.y += s;
                        else p.phi += s / rho;
                        const ActuatingMode m = path.waypoints[k].mode;
                        if (!motion::motion_valid(ev, path.waypoints[k - 1].pose, p, m, rho, settings.check_step) ||
                            !motion::motion_valid(ev, p, path.waypoints[k + 1].pose, m, rho, settings.check_step))
                            break;
                        ModePath trial = path;
                        trial.waypoints[k].pose = p;
                        double t = 0.0;
                        try {
                            ++timings;
                            t = durations.duration(trial);
                        } catch (const Error& e) {
                            if (e.kind() != Error::Kind::InvalidInput) throw;
                            break;
                        }
                        if (t < duration) {
                            path = std::move(trial);
                            duration = t;
                            moved = kept = dir_moved = true;
                        }
                    }
                    // A kept step along +x, +y or +phi: its opposite would undo it.
                    if (d % 2 == 0 && dir_moved) ++d;
                }
            }
            if (moved) confirm(path);
        }
    }
    return timings;
}

}  // namespace
}  // namespace vam::planner::detail
