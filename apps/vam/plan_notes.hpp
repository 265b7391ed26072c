#pragma once
// `vam plan`'s words about a timed plan in its summary line (the planners' words are
// planner_list.hpp's). Needs no planner.

#include <string>

#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::cli {

/// What the summary line says about a timed plan: the motion's duration, its stops and
/// switch holds, the peak torque of each motor against its limit and the margin left,
/// and what `--schedule time` gained over the default schedule ("" without a trajectory).
std::string timing_summary(const vam::Trajectory* trajectory, const vam::TimeSchedule* by_time);

}  // namespace vam::cli
