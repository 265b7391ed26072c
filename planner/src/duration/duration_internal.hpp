#pragma once
// Pieces of the duration objective shared by its source files (planner/src/duration/). Internal.

#include <functional>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"
#include "vam/planner/duration_cache.hpp"

namespace vam::planner::detail {

/// refine_by_time (planner_internal.hpp) with two stops: `stop_moves` ends the pattern
/// search (no further rough timing), `stop_confirm` the exact timings that confirm its
/// passes. A search stopped in the middle of a pass still has that pass's path timed
/// exactly unless `stop_confirm()` says so too: under a wall-clock cap the moves stop
/// early enough for that one exact timing, so that a pass cut by the cap is not lost.
bool refine_by_time(const PlanningSettings& settings, TimedPathCache& durations, TimedPathCache& rough,
                    ModePath& path, double& duration, int max_timings, const std::function<bool()>& stop_moves,
                    const std::function<bool()>& stop_confirm);

}  // namespace vam::planner::detail
