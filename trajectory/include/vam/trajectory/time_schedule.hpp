#pragma once
// Mode choice by time (docs/dynamics.md, "Mode choice by time"): along the poses of a
// valid mode path, the mode sequence whose timed trajectory, switch holds included, is
// shortest.

#include <functional>
#include <optional>
#include <vector>

#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam {

struct TimeSchedule {
    ModePath path;                  ///< the given path's poses, each in its mode, plus the switch poses chosen between them
    double duration = 0.0;          ///< of time_parameterize(settings, path, timing)
    double given_duration = 0.0;    ///< of the given path's own schedule
    int runs_timed = 0;             ///< distinct single-mode runs timed by the search
    int candidate_poses = 0;        ///< distinct poses where a run may start or end
};

/// The candidate switch poses along `path`: its distinct consecutive poses and, on each
/// motion between two of them, the points that cut it into equal pieces of at most
/// `switch_spacing` in the path metric (at most 16 pieces per motion; 0 or +infinity:
/// none), on the motion's own line (vam::interpolate).
std::vector<Pose> schedule_switch_poses(const ModePath& path, double rho, double switch_spacing);

/// Candidate switch poses: schedule_switch_poses() of `given` (which must be valid in
/// its modes, e.g. the fewest-switch schedule): the given poses and, with a positive
/// `switch_spacing` (path metric), points along each motion, so that a switch may happen
/// between the given poses (docs/dynamics.md measures what that costs and gains; the
/// default 0 switches at the given poses only). A run j..i in mode m is a candidate
/// when every motion of it is valid in m (motion_valid_modes under the planning
/// thresholds); its cost is its own timed duration, and a trajectory's duration is the
/// sum of its runs' plus one hold per switch (each run is smoothed and timed on its own).
/// Dynamic programming over (pose, mode): best(i, m) = min over i - 8 <= j < i of
/// [j = 0 ? 0 : min_{m' != m} best(j, m') + hold] + T(j..i, m), with the first and last
/// modes fixed when given: a run spans at most 8 motions, so the search times at most
/// 64 runs of at most 8 motions per candidate pose (linear in the path). With at most 9
/// candidate poses that is every schedule, and the result is the exact optimum. On a
/// longer path the minimum also takes best(j, m) itself (the mode kept across pose j, no
/// hold): a single-mode stretch longer than 8 motions is costed as runs that stop where
/// they meet, an over-estimate of its time (the returned path does not stop there, and
/// its duration is timed whole); the result is the optimum under that costing, or, with
/// a positive spacing, the schedule switching at the given poses alone when that is
/// faster (the stops of a stretch cut into short pieces can cost more than a switch
/// saves). The given schedule is one candidate, so the result is never slower. Runs that cannot be timed
/// (vam::Error InvalidInput) are not candidates. The returned path keeps the given poses
/// and adds a candidate pose only where it switches. Throws vam::Error(InvalidInput) for
/// a path with fewer than two waypoints, more than 1000 candidate poses (naming the
/// bound), or a negative or NaN spacing.
TimeSchedule schedule_by_time(const PlanningSettings& settings, const ModePath& given, const TrajectoryOptions& timing,
                              std::optional<ActuatingMode> start_mode = std::nullopt,
                              std::optional<ActuatingMode> goal_mode = std::nullopt,
                              double switch_spacing = 0.0);

/// The duration schedule_by_time() needs of a path (the given one, each run, the result):
/// time_parameterize(settings, path, timing).duration, or what a cache kept of it; it
/// throws what time_parameterize throws, and returns empty to stop the search.
using ScheduleDuration = std::function<std::optional<double>(const ModePath& path)>;

/// schedule_by_time() with every duration from `duration_of` (so that a cache may answer
/// and a deadline stop it between two timings): the same schedule when `duration_of`
/// gives time_parameterize's durations, or empty as soon as it returns empty.
std::optional<TimeSchedule> schedule_by_time(const PlanningSettings& settings, const ModePath& given,
                                             const TrajectoryOptions& timing, std::optional<ActuatingMode> start_mode,
                                             std::optional<ActuatingMode> goal_mode, double switch_spacing,
                                             const ScheduleDuration& duration_of);

/// schedule_by_time() applied to a solved plan: `result` takes the scheduled path after
/// the exact re-check every emitted path passes (verify_path at the re-check step), and
/// its switches, clutch changes, cost and index extremes follow that path. Throws
/// vam::Error(Internal) when the re-check fails: the path is then not returned.
TimeSchedule reschedule_by_time(const PlanningSettings& settings, const TrajectoryOptions& timing,
                                std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode,
                                PlanResult& result, double switch_spacing = 0.0);

}  // namespace vam
