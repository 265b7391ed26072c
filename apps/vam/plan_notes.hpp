#pragma once
// `vam plan`'s words besides its documents: the planner list, warnings for options
// that have no effect in the run, and the hint when a planner that does not plan
// switches finds no path (docs/conventions.md section 6).

#include <string>

#include <CLI/CLI.hpp>

#include "vam/io/option_notes.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::cli {

/// `vam plan --list-planners`: every planner's name, one a line, the default first.
int print_planner_list();

/// What decides which options take effect (the rule is vam::io's, shared with Python).
using PlanRun = io::PlanRun;


/// What the summary line says about a timed plan: the motion's duration, its stops and
/// switch holds, the peak torque of each motor against its limit and the margin left,
/// and what `--schedule time` gained over the default schedule ("" without a trajectory).
std::string timing_summary(const vam::Trajectory* trajectory, const vam::TimeSchedule* by_time);

/// How a planner switches modes, for --planner-help and the hint below.
std::string switch_ability(const planner::PlannerInfo& p);

/// For a planner that does not plan switches itself and found no path: why that may
/// be ("" for the others).
std::string no_switch_hint(const std::string& planner_name);

}  // namespace vam::cli
