#pragma once
// Mode choice by time (docs/dynamics.md, "Mode choice by time"): along the poses of a
// valid mode path, the mode sequence whose timed trajectory, switch holds included, is
// shortest.

#include <optional>

#include "vam/path/path.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam {

struct TimeSchedule {
    ModePath path;                  ///< the poses of the given path, each in its mode
    double duration = 0.0;          ///< of time_parameterize(settings, path, timing)
    double given_duration = 0.0;    ///< of the given path's own schedule
    int runs_timed = 0;             ///< distinct single-mode runs timed by the search
};

/// Candidate switch poses: the distinct consecutive poses of `given` (which must be valid
/// in its modes, e.g. the fewest-switch schedule). A run j..i in mode m is a candidate
/// when every motion of it is valid in m (motion_valid_modes under the planning
/// thresholds); its cost is its own timed duration, and a trajectory's duration is the
/// sum of its runs' plus one hold per switch (each run is smoothed and timed on its own).
/// Dynamic programming over (pose, mode): best(i, m) = min over j < i of
/// [j = 0 ? 0 : min_{m' != m} best(j, m') + hold] + T(j..i, m), with the first and last
/// modes fixed when given. The given schedule is one candidate, so the result is never
/// slower. Runs that cannot be timed (vam::Error InvalidInput) are not candidates.
/// Throws vam::Error(InvalidInput) for a path with fewer than two waypoints.
TimeSchedule schedule_by_time(const PlanningSettings& settings, const ModePath& given, const TrajectoryOptions& timing,
                              std::optional<ActuatingMode> start_mode = std::nullopt,
                              std::optional<ActuatingMode> goal_mode = std::nullopt);

/// schedule_by_time() applied to a solved plan: `result` takes the scheduled path after
/// the exact re-check every emitted path passes (verify_path at the re-check step), and
/// its switches, clutch changes, cost and index extremes follow that path. Throws
/// vam::Error(Internal) when the re-check fails: the path is then not returned.
TimeSchedule reschedule_by_time(const PlanningSettings& settings, const TrajectoryOptions& timing,
                                std::optional<ActuatingMode> start_mode, std::optional<ActuatingMode> goal_mode,
                                PlanResult& result);

}  // namespace vam
