#pragma once
// `vam plan`'s words about the planners (docs/conventions.md section 6): the planner
// list, how a planner switches modes, and the hint when a planner that does not plan
// switches finds no path. Built with the planner.

#include <string>

#include "vam/planner/planner.hpp"

namespace vam::cli {

/// `vam plan --list-planners`: every planner's name, one a line, the default first.
int print_planner_list();

/// How a planner switches modes, for --planner-help and the hint below.
std::string switch_ability(const planner::PlannerInfo& p);

/// For a planner that does not plan switches itself and found no path: why that may
/// be ("" for the others).
std::string no_switch_hint(const std::string& planner_name);

}  // namespace vam::cli
