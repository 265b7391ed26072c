#include "plan_notes.hpp"

#include <iostream>
#include <sstream>
#include <vector>

#include "cli_output.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/planner/planner.hpp"

namespace vam::cli {

int print_planner_list() {
    std::ostringstream out;
    for (const planner::PlannerInfo& p : planner::planners()) out << p.name << "\n";
    std::cout << out.str();
    return 0;
}

void warn_ineffective_plan_options(const CLI::App& plan, const PlanRun& run) {
    // The rule is vam::io's, shared with the Python module; here, which flags were typed.
    std::vector<io::PlanOption> given;
    for (int o = 0; o <= static_cast<int>(io::PlanOption::Timed); ++o) {
        const auto option = static_cast<io::PlanOption>(o);
        if (option == io::PlanOption::Timed) continue;  // two flags: run.timed says it
        if (plan.count(io::option_name(option, io::Spelling::Cli)) > 0) given.push_back(option);
    }
    for (const std::string& line : io::ineffective_plan_options(
             given, run, io::Spelling::Cli))
        warn(line);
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
