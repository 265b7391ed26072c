#pragma once
// Writer of OMPL's benchmark log format (as ompl::tools::Benchmark::saveResultsToFile
// writes it in OMPL 1.5), so that `ompl_benchmark_statistics run.log -d run.db` and
// Planner Arena read vam-bench's results. One file holds one experiment (one query).
// vam-bench writes the format itself because its runs go through vam::planner::plan()
// (endpoint modes, simplification, the exact re-check) and include baselines that are
// not OMPL planners.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace vam::bench {

struct OmplLogPlanner {
    std::string name;
    std::vector<std::string> settings;    // "name = value" lines (the planner's configuration)
    std::vector<std::string> properties;  // "<name> <TYPE>", TYPE one of REAL, INTEGER, BOOLEAN, ENUM, TEXT
    std::vector<std::vector<std::string>> runs;  // one value per property; "nan" or "" for none
};

struct OmplLogExperiment {
    std::string name;
    std::vector<std::pair<std::string, std::string>> properties;  // "<name> <TYPE>", value
    std::string host, date, setup, cpu_info;
    unsigned long seed = 0;
    double time_limit_s = 0.0, memory_limit_mb = 0.0, total_time_s = 0.0;
    int runs_per_planner = 0;
    std::vector<std::vector<std::string>> enums;  // name, then the descriptions of 0, 1, ...
    std::vector<OmplLogPlanner> planners;
};

inline void write_ompl_log(std::ostream& out, const OmplLogExperiment& e) {
    out << "OMPL version 1.5.2\n";
    out << "Experiment " << e.name << '\n';
    out << e.properties.size() << " experiment properties\n";
    for (const auto& p : e.properties) out << p.first << " = " << p.second << '\n';
    out << "Running on " << e.host << '\n';
    out << "Starting at " << e.date << '\n';
    out << "<<<|\n" << e.setup << "\n|>>>\n";
    out << "<<<|\n" << e.cpu_info << "\n|>>>\n";
    out << e.seed << " is the random seed\n";
    out << e.time_limit_s << " seconds per run\n";
    out << e.memory_limit_mb << " MB per run\n";
    out << e.runs_per_planner << " runs per planner\n";
    out << e.total_time_s << " seconds spent to collect the data\n";
    out << e.enums.size() << " enum types\n";
    for (const auto& en : e.enums) {
        for (std::size_t i = 0; i < en.size(); ++i) out << (i ? "|" : "") << en[i];
        out << '\n';
    }
    out << e.planners.size() << " planners\n";
    for (const OmplLogPlanner& p : e.planners) {
        out << p.name << '\n';
        out << p.settings.size() << " common properties\n";
        for (const auto& s : p.settings) out << s << '\n';
        out << p.properties.size() << " properties for each run\n";
        for (const auto& prop : p.properties) out << prop << '\n';
        out << p.runs.size() << " runs\n";
        for (const auto& run : p.runs) {
            for (const auto& v : run) out << v << "; ";  // the reader expects the trailing "; "
            out << '\n';
        }
        out << ".\n";
    }
}

}  // namespace vam::bench
