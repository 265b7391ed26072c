// vam plan: a motion from a start pose to a goal pose with actuating-mode switches
// (docs/conventions.md sections 5 and 6), written as plan.json and optionally plan.svg.
// An adapter over the request layer (vam/requests/plan.hpp): the flags are the option
// table's, read into the layer's values; the layer checks, plans and writes plan.json;
// this file draws the pictures and writes the files.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_output.hpp"
#include "commands.hpp"
#include "help_tables.hpp"
#include "plan_deflection.hpp"
#include "plan_notes.hpp"
#include "table_flags.hpp"
#include "vam/io/deflection_document.hpp"
#include "vam/io/files.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/base/error.hpp"
#include "vam/render/animation.hpp"
#include "vam/render/deflection_plot.hpp"
#include "vam/render/plan_svg.hpp"
#include "vam/render/torque_plot.hpp"
#ifdef VAM_HAVE_PLANNER
#include "planner_list.hpp"
#include "vam/planner/planner.hpp"
#include "vam/requests/plan.hpp"
#else
#include "vam/requests/along.hpp"
#endif

namespace vam::cli {
namespace {

constexpr int kExitNoPath = 2;

#ifdef VAM_HAVE_PLANNER
/// `vam plan --planner-help`: every planner, and the parameters --planner-param sets.
int print_planner_help() {
    planner::set_log_level(planner::LogLevel::Error);
    std::ostringstream out;
    for (const planner::PlannerInfo& p : planner::planners()) {
        out << p.name << (p.kind == planner::PlannerKind::Vamrm ? " (default)" : "") << ": " << p.description
            << (p.plans_switches ? "" : "; " + switch_ability(p)) << "\n";
        for (const planner::PlannerParameter& param : planner::planner_parameters(p.kind)) {
            out << "    --planner-param " << param.name << "=" << param.value
                << (param.range.empty() ? "" : "  (" + param.range + ")") << "\n";
        }
    }
    std::cout << out.str();
    return 0;
}
#endif

int run_plan(const TableFlags& a) {
#ifdef VAM_HAVE_PLANNER
    if (a.flags.at("planner_help")) return print_planner_help();
    if (a.flags.at("list_planners")) return print_planner_list();
#else
    for (const auto& [key, flag] : {std::pair<const char*, const char*>{"planner_help", "--planner-help"},
                                    std::pair<const char*, const char*>{"list_planners", "--list-planners"}})
        if (a.flags.at(key)) throw Error(Error::Kind::InvalidInput, flag, "this build has no planner (-DVAM_BUILD_PLANNER=OFF)");
#endif
    const std::string out = a.text_of("out"), svg = a.text_of("svg"), trajectory_csv = a.text_of("trajectory"),
                      animate = a.text_of("animate");
    const bool demo = !a.given("start") && !a.given("goal") && !a.given("along");
    // The demonstration draws its plan.svg beside --out (a path without a folder: here).
    const std::string svg_path = !svg.empty() ? svg
                                 : demo       ? (std::filesystem::path(out).parent_path() / "plan.svg").string()
                                              : std::string();
    io::OutputFiles::require_distinct({{out, "--out"}, {svg_path, svg.empty() ? "the demonstration's plan.svg" : "--svg"},
                                       {trajectory_csv, "--trajectory"}, {animate, "--animate"}});
    const requests::OptionValues values = a.values({"out", "svg", "animate", "planner_help", "list_planners"});
    requests::PlanContext context;
    context.always_timed = !animate.empty();
#ifdef VAM_HAVE_PLANNER
    // OMPL's progress messages and per-call warnings would bury the command's own output
    // (the result says why a plan failed); its errors are kept.
    planner::set_log_level(planner::LogLevel::Error);
    const requests::PlanJob job = requests::read_plan_job(values, context);
    for (const requests::OptionWarning& w : job.warnings) warn(w.text);
    if (job.roadmap && job.roadmap->repair && !quiet())
        std::cerr << "roadmap: " << a.text_of("roadmap") << " " << requests::describe_repair(*job.roadmap->repair, job.roadmap->poses) << "\n";
    const requests::PlanOutcome outcome = requests::run_plan_job(job);
    const PlanningSettings& settings = job.request.settings;
    const PlanQuery& query = job.request;
    const bool demonstration = job.demonstration;
    // Under the duration objective the cost is the timed duration, in seconds.
    const bool by_duration = job.request.objective == planner::Objective::Duration;
#else
    // Without the planner: the modes along a given pose path (requests/along.hpp).
    const requests::AlongJob job = requests::read_along_job(values, context);
    for (const requests::OptionWarning& w : job.warnings) warn(w.text);
    const requests::PlanOutcome outcome = requests::run_along_job(job);
    const PlanningSettings& settings = job.settings;
    const PlanQuery& query = job.query;
    const bool demonstration = false, by_duration = false;
#endif
    const PlanResult& result = outcome.result;
    // A given pose path's ends are the path's own.
    Pose start = query.start, goal = query.goal;
    if (!query.along.empty() && !result.path.waypoints.empty()) {
        start = result.path.waypoints.front().pose;
        goal = result.path.waypoints.back().pose;
    }

    io::OutputFiles files;
    std::string torques_svg;  // the torque plot beside svg_path, when written
    if (!svg_path.empty()) files.add(svg_path, plan_svg(result, settings, start, goal), svg.empty() ? "plan.svg" : "--svg");
    if (outcome.trajectory) {
        const vam::Trajectory& trajectory = *outcome.trajectory;
        if (!trajectory_csv.empty()) {
            std::string csv = io::trajectory_csv(settings.mechanism, trajectory);
            if (settings.process_wrench)  // docs/elastostatics.md: dx,dy,dphi_deg at the end
                csv = io::with_deflection_columns(csv, settings.mechanism, trajectory, *settings.process_wrench);
            files.add(trajectory_csv, csv, "--trajectory");
        }
        if (!animate.empty())
            files.add(animate, animation_html(settings.mechanism, trajectory, settings.scene.get()), "--animate");
        // The torques over time beside plan.svg (docs/dynamics.md, "Torque plots").
        // With a process wrench, P's deflection in a panel below them on the same time axis
        // (docs/elastostatics.md, "The outputs"), even without a dynamics object.
        const std::optional<DeflectionCurve> deflection = plan_deflection_curve(settings, trajectory, outcome.document);
        if (!svg_path.empty() && (has_torque_plot(trajectory) || deflection) && !torque_plot_path(svg_path).empty()) {
            torques_svg = torque_plot_path(svg_path);
            files.add(torques_svg, deflection ? torque_plot_svg(trajectory, *deflection) : torque_plot_svg(trajectory),
                      "the torque plot beside " + svg_path);
        }
    }
    files.add(out, outcome.document.dump(2) + "\n", "--out");
    // Every file written, in the order of the options.
    std::vector<std::string> written{out};
    if (!svg_path.empty()) written.push_back(svg_path);
    if (!torques_svg.empty()) written.push_back(torques_svg);
    if (outcome.trajectory) {
        for (const std::string* path : {&trajectory_csv, &animate})
            if (!path->empty()) written.push_back(*path);
    }
    // Every file is staged (written to its temporary) before the summary says "wrote",
    // and the summary reaches stdout before the files are renamed into place: an output
    // that cannot be written is status 1 with no summary, and a stdout that fails
    // (> /dev/full) is status 1 with no file written.
    files.stage();
    const auto commit = [&files] {
        std::cout.flush();
        if (!std::cout) throw Error(Error::Kind::Io, "stdout", "write failed");
        files.publish();
    };

    if (result.status != vam::PlanStatus::Solved) {
#ifdef VAM_HAVE_PLANNER
        const std::string hint = !job.roadmap && query.along.empty() ? no_switch_hint(result.planner) : "";
        if (!hint.empty()) warn(hint);
#endif
        summary("no path: " + result.reason + "; wrote " + file_list(written));
        commit();
        return kExitNoPath;
    }
    char line[256];
    std::snprintf(line, sizeof line, "solved by %s: %s %.6g%s (length %.6g, %d switch%s, %d clutch change%s), "
                  "first solution after %.3g s",
                  result.planner.c_str(), by_duration ? "duration" : "cost", result.cost, by_duration ? " s" : "",
                  result.length, result.switches,
                  result.switches == 1 ? "" : "es", result.clutch_changes, result.clutch_changes == 1 ? "" : "s",
                  result.time_to_first_s);
    summary((demonstration ? "demonstration query: " : "") + std::string(line) +
            timing_summary(outcome.trajectory ? &*outcome.trajectory : nullptr, outcome.by_time ? &*outcome.by_time : nullptr) +
            deflection_summary(settings, outcome.document) +
            "; wrote " + file_list(written));
    commit();
    return 0;
}

/// --planner's help: every planner with its line.
std::string planner_help() {
#ifdef VAM_HAVE_PLANNER
    std::string text = "Planner:";
    for (const auto& n : planner::planner_names()) text += "\n    " + n + ": " + planner::planner_description(n);
    return text;
#else
    return "Planner: none in this build (-DVAM_BUILD_PLANNER=OFF); only --along plans";
#endif
}

}  // namespace

void add_plan_command(CLI::App& app, Job& job) {
    CLI::App* cmd = add_table_command(
        app, "plan", "plan",
        "Plan a motion from a start pose to a goal pose keeping the thresholds in the active actuating mode, "
        "switching modes where needed. Without --start and --goal: a built-in demonstration that needs a "
        "switch (also writes plan.svg beside --out)",
        job, run_plan, [](const requests::OptionSpec& spec) { return spec.key == "planner" ? planner_help() : std::string(); });
    cmd->footer("\n" + actuating_modes_help());  // help_tables.cpp: the paper's Table 1
}

}  // namespace vam::cli
