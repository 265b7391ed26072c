#pragma once
// One vam-bench run: a query, a planner configuration, a seed and a time limit, in a
// child process of its own. The child makes crashes and hangs observable (the parent
// records them and carries on) and gives each run its own peak memory (getrusage of
// the child, wait4).

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "queries.hpp"
#include "vam/kinematics/actuating_mode.hpp"

namespace vam::planner {
class PreparedRoadmap;
}

namespace vam::bench {

/// A planner of plan() by name, the mode-switching roadmap kept to one mode, or
/// "roadmap": queries on a prepared roadmap built before the runs.
struct PlannerConfig {
    std::string name;     // as reported: "vamrm", "RRTConnect", "vamrm mode 3", "roadmap", ...
    std::string planner;  // a name of vam::planner::planner_names(), or "roadmap"
    std::optional<ActuatingMode> single_mode;
    /// "roadmap": the prepared roadmap of each scene of the query set, by scene name (""
    /// for none). A run's child process inherits it: its time and memory are the query's.
    std::map<std::string, std::shared_ptr<const planner::PreparedRoadmap>> roadmaps;
};

enum class RunStatus : int { Solved = 0, NoPath = 1, NotApplicable = 2, Error = 3, Crash = 4 };
const char* to_string(RunStatus status);

/// Trivially copyable: it crosses a pipe from the child.
struct RunRecord {
    RunStatus status = RunStatus::Crash;
    double time_s = 0.0;        // wall time of the whole run (plan(), simplification, re-check)
    double first_s = -1.0;      // time to the first solution; negative when none
    double cost = 0.0, length = 0.0;
    int switches = 0, clutch_changes = 0;
    bool verified = false;      // the path passed vam-bench's own re-check (verify_path)
    double memory_mb = 0.0;     // peak resident size of the run's process above its start
    char message[256] = {};     // why an error, a crash or a failed re-check
};

/// Runs `config` on `query` in a child process. Never throws for what the planner does:
/// an exception becomes Error, a signal or a hang (past `time_limit_s` + a grace
/// period) becomes Crash.
RunRecord run_isolated(const Query& query, const PlannerConfig& config, std::uint32_t seed, double time_limit_s);

}  // namespace vam::bench
