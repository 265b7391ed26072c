#pragma once
// One registration function per subcommand; each lives in its own cmd_*.cpp.

#include <CLI/CLI.hpp>

#include "cli.hpp"

namespace vam::cli {

void add_indices_command(CLI::App& app, Job& job);    // cmd_indices.cpp
void add_workspace_command(CLI::App& app, Job& job);  // cmd_workspace.cpp
void add_plan_command(CLI::App& app, Job& job);       // cmd_plan.cpp
void add_design_command(CLI::App& app, Job& job);     // cmd_design.cpp
void add_roadmap_command(CLI::App& app, Job& job);    // cmd_roadmap.cpp
void add_serve_command(CLI::App& app, Job& job);      // cmd_serve.cpp
void add_forward_command(CLI::App& app, Job& job);    // cmd_forward.cpp

inline void register_commands(CLI::App& app, Job& job) {
    add_indices_command(app, job);
    add_workspace_command(app, job);
    add_design_command(app, job);
    add_forward_command(app, job);
    add_plan_command(app, job);  // without the planner: only along a given pose path
#ifdef VAM_HAVE_PLANNER
    add_roadmap_command(app, job);
#endif
#ifdef VAM_HAVE_SERVER
    add_serve_command(app, job);
#endif
}

}  // namespace vam::cli
