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
#include "option_limits.hpp"
#include "vam/requests/plan.hpp"
#include "vam/io/files.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::cli {
namespace {

struct RoadmapArgs {
    CommonOptions common;
    double time_s = 10.0;
    long long samples = 0;  // signed, so that a negative count is an error, not a huge one
    std::uint32_t seed = 1;
    int neighbours = 15;
    double max_memory_mb = vam::kDefaultMemoryBudgetMb;
    std::string out;
    bool quiet = false;
};

std::string describe(const planner::RoadmapStats& s) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%.1f s: %zu samples, %zu poses, %zu nodes, %zu motion edges, %zu switch edges, %.1f MB",
                  s.build_time_s, s.samples, s.poses, s.nodes, s.motion_edges, s.switch_edges, s.memory_mb);
    return line;
}

int run_build(const RoadmapArgs& a, const CLI::App& cmd) {
    if (a.out.empty()) throw_invalid("--out", "the roadmap file to write is required");
    PlanningSettings settings;
    settings.mechanism = load_mechanism(a.common);
    settings.index = load_index_options(a.common);
    settings.thresholds = load_thresholds(a.common);
    settings.scene = load_scene(a.common);
    planner::RoadmapBuildOptions o;
    if (cmd.count("--samples") > 0) {
        if (a.samples <= 0) throw_invalid("--samples", "must be a positive whole number, got " + std::to_string(a.samples));
        o.samples = static_cast<std::size_t>(a.samples);
    }
    if (!std::isfinite(a.time_s) || !(a.time_s > 0.0))
        throw_invalid("--time", "must be a positive number of seconds, got " + format_double(a.time_s));
    o.time_limit_s = a.time_s;
    if (a.seed == 0) throw_invalid("--seed", "must be at least 1");
    o.seed = a.seed;
    if (a.neighbours < 1 || a.neighbours > 1000)
        throw_invalid("--neighbours", "must be 1 to 1000, got " + std::to_string(a.neighbours));
    o.neighbours = a.neighbours;
    if (!std::isfinite(a.max_memory_mb) || !(a.max_memory_mb >= vam::kMinMemoryBudgetMb))
        throw_invalid("--max-memory", "must be a number of megabytes >= " + format_double(vam::kMinMemoryBudgetMb) +
                                          ", got " + format_double(a.max_memory_mb));
    o.max_memory_mb = a.max_memory_mb;
    if (a.quiet) set_quiet(true);  // this command's own --quiet: the program's
    if (!quiet()) o.progress = [](const planner::RoadmapStats& s) { std::cerr << "roadmap: " << describe(s) << "\n"; };

    const planner::PreparedRoadmap roadmap = planner::PreparedRoadmap::build(settings, o);
    const std::string bytes = roadmap.to_bytes();
    io::OutputFiles files;
    files.add(a.out, bytes, "--out");
    files.commit();
    summary("built a roadmap: " + describe(roadmap.stats()) +
            (roadmap.stats().memory_limited ? " (stopped at the memory budget)" : "") + "; wrote " + a.out + " (" +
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
    auto a = std::make_shared<RoadmapArgs>();
    CLI::App* cmd = roadmap->add_subcommand(
        "build", "Build the mode-switching roadmap over the whole workspace (every mode, switches as edges, every "
                 "motion certified by a plan's checks) and write it as one file");
    add_model_options(*cmd, a->common);
    add_index_options(*cmd, a->common);
    add_scene_option(*cmd, a->common);
    cmd->add_option("--time", a->time_s, "Build time in seconds (ignored with --samples)")->capture_default_str();
    cmd->add_option("--samples", a->samples,
                    "Poses to draw instead of a time budget; makes the roadmap depend on the seed alone")
        ->excludes("--time");
    cmd->add_option("--seed", a->seed, "Seed of the pose sequence (>= 1)")->capture_default_str();
    cmd->add_option("--neighbours", a->neighbours, "Nearest poses each pose is joined to")->capture_default_str();
    cmd->add_option("--max-memory", a->max_memory_mb, "The build stops when the roadmap would exceed this, MB")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "Roadmap file to write")->required();
    cmd->add_flag("--quiet", a->quiet, "No progress lines on stderr, no summary line (as vam --quiet)");
    apply_option_limits(*cmd);  // option_limits.cpp: the bound of every numeric option
    cmd->callback([a, cmd, &job] { job = [a, cmd] { return run_build(*a, *cmd); }; });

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
