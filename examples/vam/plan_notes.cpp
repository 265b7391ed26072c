#include "plan_notes.hpp"

#include <iostream>
#include <sstream>
#include <vector>

#include "cli_output.hpp"
#include "vam/planner/planner.hpp"

namespace vam::cli {

int print_planner_list() {
    std::ostringstream out;
    for (const planner::PlannerInfo& p : planner::planners()) out << p.name << "\n";
    std::cout << out.str();
    return 0;
}

namespace {

/// The options in `flags` that were given, for one warning line.
std::vector<std::string> given(const CLI::App& plan, std::initializer_list<const char*> flags) {
    std::vector<std::string> out;
    for (const char* flag : flags)
        if (plan.count(flag) > 0) out.push_back(flag);
    return out;
}

std::string have(const std::vector<std::string>& flags) { return flags.size() == 1 ? " has" : " have"; }

}  // namespace

void warn_ineffective_plan_options(const CLI::App& plan, const PlanRun& run) {
    if (run.along) {
        const auto f = given(plan, {"--planner", "--time", "--iterations", "--seed", "--max-memory", "--objective"});
        if (!f.empty())
            warn(file_list(f) + have(f) + " no effect with --along: the given pose path is scheduled, not planned");
    } else if (!run.roadmap && plan.count("--iterations") > 0 && plan.count("--time") > 0) {
        warn("--time has no effect with --iterations: the work budget replaces the time limit");
    }
    if (!run.timed) {
        // --schedule time times every run to choose the modes: the limits count there.
        const auto f = run.by_time ? given(plan, {"--rate", "--dt"})
                                   : given(plan, {"--rate", "--dt", "--blend", "--max-joint-jerk",
                                                  "--max-joint-velocity", "--max-joint-acceleration",
                                                  "--switch-duration"});
        if (!f.empty())
            warn(file_list(f) + have(f) + " no effect without --trajectory or --animate (no timed path is made)");
    }
}

std::string no_switch_hint(const std::string& planner_name) {
    for (const planner::PlannerInfo& p : planner::planners()) {
        if (p.name != planner_name || p.plans_switches) continue;
        if (p.kind == planner::PlannerKind::BITstar)  // docs/planner.md: its own sampler never repeats a pose
            return p.name + " cannot switch actuating modes (it draws its own samples, never a pose twice), so it "
                            "solves only queries that one mode serves; vamrm (the default) and the lattice plan "
                            "switches";
        return p.name + " does not plan actuating-mode switches itself (it switches only where its "
                        "switch-proposing sampler offers a switch), so a query that needs a switch may go "
                        "unsolved; vamrm (the default) and the lattice plan switches";
    }
    return "";
}

}  // namespace vam::cli
