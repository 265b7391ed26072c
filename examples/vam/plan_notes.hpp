#pragma once
// `vam plan`'s words besides its documents: the planner list, warnings for options
// that have no effect in the run, and the hint when a planner that does not plan
// switches finds no path (docs/conventions.md section 6).

#include <string>

#include <CLI/CLI.hpp>

namespace vam::cli {

/// `vam plan --list-planners`: every planner's name, one a line, the default first.
int print_planner_list();

/// What decides which options take effect.
struct PlanRun {
    bool along = false;     ///< --along: a given pose path is scheduled, not planned
    bool roadmap = false;   ///< --roadmap: a prepared roadmap is the planner
    bool timed = false;     ///< --trajectory or --animate: the path is timed
    bool by_time = false;   ///< --schedule time: modes are chosen by timed duration
};

/// Warns (on stderr) about every option of `plan` given in the run that has no effect
/// in it: the planner's options with --along, the timing options without a timed path,
/// --time beside --iterations.
void warn_ineffective_plan_options(const CLI::App& plan, const PlanRun& run);

/// For a planner that does not plan switches itself and found no path: why that may
/// be ("" for the others).
std::string no_switch_hint(const std::string& planner_name);

}  // namespace vam::cli
