// `vam plan`'s words about the planners: the list, how each switches modes, and the hint
// when one that does not plan switches finds no path. Built with the planner.

#include "planner_list.hpp"

#include <iostream>
#include <sstream>

#include "cli_output.hpp"

namespace vam::cli {

int print_planner_list() {
    std::ostringstream out;
    for (const planner::PlannerInfo& p : planner::planners()) out << p.name << "\n";
    std::cout << out.str();
    return 0;
}

std::string switch_ability(const planner::PlannerInfo& p) {
    if (p.plans_switches) return "plans actuating-mode switches";
    if (p.kind == planner::PlannerKind::BITstar)  // docs/planner.md: its own sampler never repeats a pose
        return "cannot switch actuating modes (it draws its own samples, never a pose twice)";
    return "switches actuating modes only where its switch-proposing sampler offers a switch";
}

std::string no_switch_hint(const std::string& planner_name) {
    for (const planner::PlannerInfo& p : planner::planners()) {
        if (p.name != planner_name || p.plans_switches) continue;
        return p.name + " " + switch_ability(p) +
               ", so a query that needs a switch may go unsolved; vamrm (the default) and the lattice plan switches";
    }
    return "";
}

}  // namespace vam::cli
