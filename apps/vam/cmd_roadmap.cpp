// vam roadmap build: the prepared roadmap of a mechanism, thresholds and scene, written
// as one file for `vam plan --roadmap` (docs/conventions.md section 13).
// vam roadmap repair: that roadmap made valid for another scene, re-checking only what
// the changed obstacles can touch.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli_output.hpp"
#include "commands.hpp"
#include "table_flags.hpp"
#include "vam/requests/plan.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::cli {
namespace {

std::string describe(const planner::RoadmapStats& s) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%.1f s: %zu samples, %zu poses, %zu nodes, %zu motion edges, %zu switch edges, %.1f MB",
                  s.build_time_s, s.samples, s.poses, s.nodes, s.motion_edges, s.switch_edges, s.memory_mb);
    return line;
}

int run_build(const TableFlags& a) {
    const std::string out = a.text_of("out");
    if (out.empty()) throw_invalid("--out", "the roadmap file to write is required");
    std::vector<requests::OptionWarning> warnings;
    requests::RoadmapBuildJob job = requests::read_roadmap_build(a.values({"out", "quiet"}), warnings);
    for (const requests::OptionWarning& w : warnings) warn(w.text);
    const PlanningSettings& settings = job.settings;
    planner::RoadmapBuildOptions& o = job.options;
    if (a.flags.at("quiet")) set_quiet(true);  // this command's own --quiet: the program's
    if (!quiet()) o.progress = [](const planner::RoadmapStats& s) { std::cerr << "roadmap: " << describe(s) << "\n"; };

    const planner::PreparedRoadmap roadmap = planner::PreparedRoadmap::build(settings, o);
    const std::string bytes = roadmap.to_bytes();
    io::OutputFiles files;
    files.add(out, bytes, "--out");
    files.commit();
    summary("built a roadmap: " + describe(roadmap.stats()) +
            (roadmap.stats().memory_limited ? " (stopped at the memory budget)" : "") + "; wrote " + out + " (" +
            std::to_string(bytes.size()) + " bytes)");
    return 0;
}

struct RepairArgs {
    CommonOptions common;
    std::string roadmap, out;
};

int run_repair(const RepairArgs& a) {
    const planner::PreparedRoadmap roadmap = planner::PreparedRoadmap::load(a.roadmap);
    PlanningSettings settings = roadmap.settings();
    settings.scene = load_scene(a.common);
    planner::RoadmapRepair r;
    const planner::PreparedRoadmap repaired = roadmap.repaired(settings, &r);
    const std::string bytes = repaired.to_bytes();
    io::OutputFiles files;
    files.add(a.out, bytes, "--out");
    files.commit();
    summary(requests::describe_repair(r, roadmap.stats().poses) + "; wrote " + a.out + ": " + describe(repaired.stats()) +
            " (" + std::to_string(bytes.size()) + " bytes)");
    return 0;
}

}  // namespace

void add_roadmap_command(CLI::App& app, Job& job) {
    CLI::App* roadmap = app.add_subcommand("roadmap", "Prepared roadmaps: build once, plan many queries in milliseconds "
                                                      "with vam plan --roadmap");
    roadmap->require_subcommand(1);
    // The option table's "build" entries, shared with vam.Roadmap.build.
    add_table_command(*roadmap, "build", "build",
                      "Build the mode-switching roadmap over the whole workspace (every mode, switches as edges, every "
                      "motion certified by a plan's checks) and write it as one file",
                      job, run_build);

    auto r = std::make_shared<RepairArgs>();
    CLI::App* repair = roadmap->add_subcommand(
        "repair", "Make a roadmap valid for another scene: re-check only the poses and motions the added obstacles "
                  "can touch, drop what fails, and write the result");
    repair->add_option("--roadmap", r->roadmap, "Roadmap file to repair (vam roadmap build)")->required();
    add_scene_option(*repair, r->common);
    repair->add_option("--out", r->out, "Repaired roadmap file to write (may be the input)")->required();
    repair->callback([r, &job] { job = [r] { return run_repair(*r); }; });
}

}  // namespace vam::cli
