// vam plan: a motion from a start pose to a goal pose with actuating-mode switches
// (docs/conventions.md sections 5 and 6), written as plan.json and optionally plan.svg.

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_output.hpp"
#include "commands.hpp"
#include "flag_names.hpp"
#include "option_limits.hpp"
#include "plan_along.hpp"
#include "plan_notes.hpp"
#include "plan_roadmap.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/io/files.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/roadmap_repair_document.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/planner/objective_kind.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/render/animation.hpp"
#include "vam/render/plan_svg.hpp"
#include "vam/render/torque_plot.hpp"

namespace vam::cli {
namespace {

constexpr int kExitNoPath = 2;

struct PlanArgs {
    CommonOptions common;
    std::string start, goal;
    double time_s = 1.0;
    std::uint32_t seed = 1;
    double switch_cost = 1.0;
    double max_memory_mb = vam::kDefaultMemoryBudgetMb;
    std::string out = "plan.json";
    std::string svg;
    std::string planner = "vamrm";
    long long iterations = 0;  // signed, so that a negative budget is an error, not a huge one
    int start_mode = 0, goal_mode = 0;  // 0: free
    std::string objective = "length";
    std::vector<std::string> planner_params;  // NAME=VALUE
    std::string modes;                        // "1,4": the modes a path may use; empty: all
    bool planner_help = false;
    bool list_planners = false;
    std::string along;
    std::string roadmap;  // a prepared roadmap file (vam roadmap build)
    const CLI::App* command = nullptr;
    // Trajectory (timed motion in the actuated joints).
    std::string trajectory, animate, payload;
    std::string schedule = "switches";
    vam::TrajectoryOptions timing;
    double rate_hz = 100.0;
    double blend = 0.1;
    const CLI::Option* dt_option = nullptr;
    const CLI::Option* blend_option = nullptr;
};

/// Three comma-separated finite numbers named `names` (for messages).
std::array<double, 3> parse_triple(const std::string& flag, const std::string& text, const char* const names[3],
                                   const char* expected) {
    std::vector<std::string> fields;
    std::stringstream ss(text);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (!text.empty() && text.back() == ',') fields.push_back("");
    if (fields.size() != 3) {
        throw_invalid(flag, std::string("expected ") + expected + ", got \"" + text + "\"");
    }
    std::array<double, 3> v{};
    for (int i = 0; i < 3; ++i) {
        const std::string& f = fields[static_cast<std::size_t>(i)];
        const char* begin = f.c_str();
        char* end = nullptr;
        errno = 0;
        v[i] = std::strtod(begin, &end);
        while (end != nullptr && *end == ' ') ++end;
        // Decimal only, as in every CSV reader of the program (strtod alone would take hex).
        const bool decimal = f.find_first_not_of("0123456789+-.eE ") == std::string::npos;
        if (f.empty() || !decimal || end == begin || *end != '\0') {
            throw_invalid(flag, std::string(names[i]) + " \"" + f + "\" is not a number (in \"" + text + "\")");
        }
        if (!std::isfinite(v[i]) || errno == ERANGE) {
            throw_invalid(flag, std::string(names[i]) + " \"" + f + "\" is not a finite number");
        }
    }
    return v;
}

/// "X,Y,PHI" with PHI in degrees.
Pose parse_pose(const std::string& flag, const std::string& text) {
    static const char* const names[3] = {"X", "Y", "PHI"};
    const auto v = parse_triple(flag, text, names, "X,Y,PHI (three comma-separated numbers, PHI in degrees)");
    return Pose{v[0], v[1], deg_to_rad(v[2])};
}

/// "FX,FY,MZ": a wrench on the platform at P.
Eigen::Vector3d parse_payload(const std::string& text) {
    static const char* const names[3] = {"FX", "FY", "MZ"};
    const auto v = parse_triple("--payload", text, names, "FX,FY,MZ (three comma-separated numbers)");
    for (double c : v) check_option_limit("plan", "--payload", c);
    return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::optional<ActuatingMode> parse_mode(const std::string& flag, int number) {
    if (number == 0) return std::nullopt;
    if (number < 1 || number > 8) {
        throw_invalid(flag, "actuating mode must be 1 to 8 (0 or absent: free), got " + std::to_string(number));
    }
    return ActuatingMode::from_number(number);
}

/// "1,4,7": the modes a path may use.
ModeSet parse_modes(const std::string& text) {
    ModeSet modes;
    std::stringstream ss(text);
    std::string field;
    while (std::getline(ss, field, ',')) {
        if (field.size() != 1 || field[0] < '1' || field[0] > '8')
            throw_invalid("--modes", "must be actuating modes 1-8 separated by commas, got \"" + text + "\"");
        modes = modes | ModeSet(static_cast<std::uint8_t>(1u << (field[0] - '1')));
    }
    if (modes.empty()) throw_invalid("--modes", "names no actuating mode");
    return modes;
}

planner::PlanRequest make_request(const PlanArgs& a, bool demo) {
    planner::PlanRequest r;
    r.settings.mechanism = load_mechanism(a.common);
    r.settings.index = load_index_options(a.common);
    r.settings.thresholds = load_thresholds(a.common);
    r.settings.scene = load_scene(a.common);
    // The payload's wrench loads every pose: static torques count in validity (docs/dynamics.md).
    if (!a.payload.empty()) r.settings.static_wrench = parse_payload(a.payload);
    if (!std::isfinite(a.switch_cost) || a.switch_cost < 0.0) {
        throw_invalid("--switch-cost", "must be a finite number >= 0, got " + format_double(a.switch_cost));
    }
    r.settings.switch_cost = a.switch_cost;
    if (!std::isfinite(a.time_s) || !(a.time_s > 0.0)) {
        throw_invalid("--time", "must be a positive number of seconds, got " + format_double(a.time_s));
    }
    r.time_limit_s = a.time_s;
    if (a.iterations < 0) {
        throw_invalid("--iterations", "must be a non-negative whole number, got " + std::to_string(a.iterations));
    }
    r.iterations = static_cast<std::size_t>(a.iterations);
    if (a.seed == 0) throw_invalid("--seed", "must be at least 1 (OMPL's generator cannot be seeded with 0)");
    r.seed = a.seed;
    if (!std::isfinite(a.max_memory_mb) || !(a.max_memory_mb >= vam::kMinMemoryBudgetMb)) {
        throw_invalid("--max-memory", "must be a number of megabytes >= " + format_double(vam::kMinMemoryBudgetMb) +
                                          ", got " + format_double(a.max_memory_mb));
    }
    r.max_memory_mb = a.max_memory_mb;
    r.planner = naming_flags({{"planner", "--planner"}}, [&] { return planner::parse_planner(a.planner); });
    r.objective = naming_flags({{"objective", "--objective"}}, [&] { return planner::parse_objective(a.objective); });
    for (const std::string& p : a.planner_params) {
        const std::size_t eq = p.find('=');
        if (eq == std::string::npos || eq == 0) throw_invalid("--planner-param", "must be NAME=VALUE, got \"" + p + "\"");
        if (!r.planner_params.emplace(p.substr(0, eq), p.substr(eq + 1)).second)
            throw_invalid("--planner-param", "sets " + p.substr(0, eq) + " twice");
    }
    if (!a.modes.empty()) r.settings.modes = parse_modes(a.modes);
    r.start_mode = parse_mode("--start-mode", a.start_mode);
    r.goal_mode = parse_mode("--goal-mode", a.goal_mode);
    if (demo) {
        // The library's demonstration query: no single mode is valid at both ends.
        const planner::PlanRequest d = planner::demonstration_request();
        r.start = d.start;
        r.goal = d.goal;
    } else if (a.along.empty()) {
        r.start = parse_pose("--start", a.start);
        r.goal = parse_pose("--goal", a.goal);
    }
    return r;
}

/// The trajectory options of the flags, validated and with the payload parsed; errors
/// name the flag.
vam::TrajectoryOptions load_timing(const PlanArgs& a) {
    vam::TrajectoryOptions timing = a.timing;
    if (!a.payload.empty()) timing.payload = parse_payload(a.payload);
    const bool dt_given = a.dt_option && a.dt_option->count() > 0;
    if (!dt_given) {
        if (!std::isfinite(a.rate_hz) || !(a.rate_hz > 0.0))
            throw_invalid("--rate", "must be a positive number of samples per second, got " + format_double(a.rate_hz));
        timing.dt = 1.0 / a.rate_hz;
    }
    // Blends: within --blend of each given pose along --along (default 0.1); a planned
    // path's corners are blended as far as validity allows unless --blend is given.
    if (!a.along.empty() || (a.blend_option && a.blend_option->count() > 0)) timing.blend = a.blend;
    naming_flags({{"max_velocity_deg_s", "--max-joint-velocity"}, {"max_acceleration_deg_s2", "--max-joint-acceleration"},
                  {"max_jerk_deg_s3", "--max-joint-jerk"}, {"blend", "--blend"},
                  {"switch_duration_s", "--switch-duration"}, {"dt", dt_given ? "--dt" : "--rate"}},
                 [&] { timing.validate(); });
    return timing;
}

/// `vam plan --planner-help`: every planner, and the parameters --planner-param sets.
int print_planner_help() {
    planner::set_log_level(planner::LogLevel::Error);
    std::ostringstream out;
    for (const planner::PlannerInfo& p : planner::planners()) {
        out << p.name << (p.kind == planner::PlannerKind::Vamrm ? " (default)" : "") << ": " << p.description
            << (p.plans_switches ? "" : "; switches modes only through the switch-proposing sampler") << "\n";
        for (const planner::PlannerParameter& param : planner::planner_parameters(p.kind)) {
            out << "    --planner-param " << param.name << "=" << param.value
                << (param.range.empty() ? "" : "  (" + param.range + ")") << "\n";
        }
    }
    std::cout << out.str();
    return 0;
}

/// The plan of a prepared roadmap: options not given take the file's values, given ones
/// must be the file's but for --scene, for which the roadmap is repaired in memory; the
/// repair's counts go into `repair` (docs/conventions.md section 13).
vam::PlanResult plan_with_roadmap(const PlanArgs& a, planner::PlanRequest& request,
                                  std::optional<nlohmann::json>& repair) {
    if (!a.along.empty()) throw_invalid("--along", "does not go with --roadmap");
    if (a.objective != "length") throw_invalid("--objective", "only length goes with --roadmap");
    if (a.planner != "vamrm") throw_invalid("--planner", "does not go with --roadmap (the roadmap is the planner)");
    if (!a.planner_params.empty()) throw_invalid("--planner-param", "does not go with --roadmap");
    if (!a.modes.empty()) throw_invalid("--modes", "does not go with --roadmap (it was built over every mode)");
    const planner::PreparedRoadmap file = planner::PreparedRoadmap::load(a.roadmap);
    PlanningSettings& s = request.settings;
    const PlanningSettings& built = file.settings();
    const auto given = [&a](const char* flag) { return a.command->count(flag) > 0; };
    if (!given("--geometry")) s.mechanism = built.mechanism;
    if (!given("--min-inv-kappa")) s.thresholds.min_inv_kappa = built.thresholds.min_inv_kappa;
    if (!given("--max-psi")) s.thresholds.max_psi_deg = built.thresholds.max_psi_deg;
    if (!given("--index")) s.index.index = built.index.index;
    if (!given("--length")) s.index.normalizing_length = built.index.normalizing_length;
    if (!given("--scene")) s.scene = built.scene;
    s.inv_kappa_margin = built.inv_kappa_margin;
    s.psi_margin_deg = built.psi_margin_deg;
    s.check_step = built.check_step;
    const RoadmapForScene roadmap = roadmap_for(file, s, a.roadmap);
    if (roadmap.repair) repair = io::roadmap_repair_document(*roadmap.repair, roadmap.poses);
    planner::RoadmapQuery q;
    q.start = request.start;
    q.goal = request.goal;
    q.start_mode = request.start_mode;
    q.goal_mode = request.goal_mode;
    q.switch_cost = s.switch_cost;
    q.seed = request.seed;
    return roadmap.roadmap.plan(q);
}

int run_plan(const PlanArgs& a) {
    if (a.planner_help) return print_planner_help();
    if (a.list_planners) return print_planner_list();
    const bool has_start = !a.start.empty(), has_goal = !a.goal.empty();
    if (has_start != has_goal) throw_invalid(has_start ? "--goal" : "--start", "--start and --goal go together");
    if (!a.along.empty() && has_start) throw_invalid("--along", "takes the place of --start and --goal");
    const bool demo = !has_start && a.along.empty();
    // The demonstration draws its plan.svg beside --out (a path without a folder: here).
    const std::string svg_path = !a.svg.empty() ? a.svg
                                 : demo         ? (std::filesystem::path(a.out).parent_path() / "plan.svg").string()
                                                : std::string();
    io::OutputFiles::require_distinct({{a.out, "--out"}, {svg_path, a.svg.empty() ? "the demonstration's plan.svg" : "--svg"},
                                       {a.trajectory, "--trajectory"}, {a.animate, "--animate"}});
    // OMPL's progress messages and per-call warnings would bury the command's own output
    // (the result says why a plan failed); its errors are kept.
    planner::set_log_level(planner::LogLevel::Error);

    planner::PlanRequest request = make_request(a, demo);
    const vam::TrajectoryOptions timing = load_timing(a);  // bad options fail before planning
    warn_ineffective_plan_options(*a.command, PlanRun{!a.along.empty(), !a.roadmap.empty(),
                                                      !a.trajectory.empty() || !a.animate.empty(), a.schedule == "time"});
    std::optional<nlohmann::json> roadmap_repair;  // --roadmap repaired for --scene
    vam::PlanResult result = [&] {
        try {
            return !a.roadmap.empty() ? plan_with_roadmap(a, request, roadmap_repair)
                   : a.along.empty()  ? planner::plan(request)
                                      : plan_along(a.along, request);
        } catch (const Error& e) {  // name the flag the user typed
            const std::string prefix = "planner_params.";
            if (e.field().rfind(prefix, 0) == 0) throw Error(e.kind(), "--planner-param " + e.field().substr(prefix.size()), e.reason());
            if (e.field() == "settings.modes") throw Error(e.kind(), "--modes", e.reason());
            // The planning margins (docs/conventions.md section 5) are the library's; the
            // threshold the user typed is what leaves no room for them.
            if (e.field() == "settings.inv_kappa_margin")
                throw Error(e.kind(), "--min-inv-kappa", "must stay below 1 minus the planning margin 0.005: " + e.reason());
            if (e.field() == "settings.psi_margin_deg")
                throw Error(e.kind(), "--max-psi", "must stay above the planning margin 0.5 deg: " + e.reason());
            throw;
        }
    }();
    std::optional<vam::TimeSchedule> by_time;
    if (a.schedule == "time" && result.status == vam::PlanStatus::Solved) by_time = vam::reschedule_by_time(request.settings, timing, request.start_mode, request.goal_mode, result);
    if (!a.along.empty() && !result.path.waypoints.empty()) {
        request.start = result.path.waypoints.front().pose;
        request.goal = result.path.waypoints.back().pose;
    }

    nlohmann::json document = io::plan_document(result);
    if (roadmap_repair) document["roadmap_repair"] = *roadmap_repair;
    if (by_time) {  // docs/dynamics.md: the criterion, and the default schedule's duration beside it
        document["schedule"] = {{"criterion", "time"},
                                {"duration_s", by_time->duration},
                                {"default_duration_s", by_time->given_duration},
                                {"runs_timed", by_time->runs_timed}};
    }
    io::OutputFiles files;
    std::string torques_svg;  // the torque plot beside svg_path, when written
    if (!svg_path.empty()) files.add(svg_path, plan_svg(result, request.settings, request.start, request.goal), a.svg.empty() ? "plan.svg" : "--svg");
    if (result.status == vam::PlanStatus::Solved && (!a.trajectory.empty() || !a.animate.empty())) {
        const Mechanism& mechanism = request.settings.mechanism;
        const vam::Trajectory trajectory = [&] {
            try {
                return vam::time_parameterize(request.settings, result.path, timing);
            } catch (const Error& e) {  // the sample bound: duration x rate (docs/conventions.md section 8)
                if (e.field() != "dt") throw;
                throw Error(e.kind(), a.dt_option && a.dt_option->count() > 0 ? "--dt" : "--rate", e.reason());
            }
        }();
        document["trajectory"] = io::trajectory_summary(trajectory, timing);
        if (!a.trajectory.empty()) {
            files.add(a.trajectory, io::trajectory_csv(mechanism, trajectory, trajectory.has_torques(timing)), "--trajectory");
        }
        if (!a.animate.empty())
            files.add(a.animate, animation_html(mechanism, trajectory, request.settings.scene.get()), "--animate");
        // The torques over time beside plan.svg (docs/dynamics.md, "Torque plots").
        if (!svg_path.empty() && has_torque_plot(trajectory) && !torque_plot_path(svg_path).empty()) {
            torques_svg = torque_plot_path(svg_path);
            files.add(torques_svg, torque_plot_svg(trajectory), "the torque plot beside " + svg_path);
        }
    }
    files.add(a.out, document.dump(2) + "\n", "--out");
    // Every file written, in the order of the options.
    std::vector<std::string> written{a.out};
    if (!svg_path.empty()) written.push_back(svg_path);
    if (!torques_svg.empty()) written.push_back(torques_svg);
    if (document.contains("trajectory")) {
        for (const std::string* path : {&a.trajectory, &a.animate})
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
        const std::string hint = a.roadmap.empty() && a.along.empty() ? no_switch_hint(result.planner) : "";
        if (!hint.empty()) warn(hint);
        summary("no path: " + result.reason + "; wrote " + file_list(written));
        commit();
        return kExitNoPath;
    }
    char line[256];
    std::snprintf(line, sizeof line, "solved by %s: cost %.6g (length %.6g, %d switch%s, %d clutch change%s), "
                  "first solution after %.3g s",
                  result.planner.c_str(), result.cost, result.length, result.switches,
                  result.switches == 1 ? "" : "es", result.clutch_changes, result.clutch_changes == 1 ? "" : "s",
                  result.time_to_first_s);
    summary((demo ? "demonstration query: " : "") + std::string(line) + "; wrote " + file_list(written));
    commit();
    return 0;
}

std::string planner_help() {
    std::string text = "Planner:";
    for (const auto& n : planner::planner_names()) text += "\n    " + n + ": " + planner::planner_description(n);
    return text;
}

}  // namespace

void add_plan_command(CLI::App& app, Job& job) {
    auto a = std::make_shared<PlanArgs>();
    CLI::App* cmd = app.add_subcommand(
        "plan", "Plan a motion from a start pose to a goal pose keeping the thresholds in the active actuating mode, "
                "switching modes where needed. Without --start and --goal: a built-in demonstration that needs a "
                "switch (also writes plan.svg beside --out)");
    add_model_options(*cmd, a->common);
    add_index_options(*cmd, a->common);
    add_scene_option(*cmd, a->common);
    cmd->add_option("--start", a->start, "Start pose X,Y,PHI (PHI in degrees)");
    cmd->add_option("--goal", a->goal, "Goal pose X,Y,PHI (PHI in degrees)");
    cmd->add_option("--time", a->time_s, "Planning time limit in seconds (ignored with --iterations)")
        ->capture_default_str();
    cmd->add_option("--iterations", a->iterations,
                    "Work budget instead of time: planner iterations (vamrm: roadmap samples); makes the result "
                    "depend on the seed alone");
    cmd->add_option("--seed", a->seed, "Seed of OMPL's random generator (>= 1)")->capture_default_str();
    cmd->add_option("--max-memory", a->max_memory_mb,
                    "Memory budget of the planner's own data in MB (vamrm prunes its roadmap to stay within it; "
                    "the lattice stops at it)")
        ->capture_default_str();
    cmd->add_option("--switch-cost", a->switch_cost, "Cost of one actuating-mode switch (cost = length + C x switches)")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "Output JSON file")->capture_default_str();
    cmd->add_option("--svg", a->svg, "Also draw the plan as SVG into this file");
    cmd->add_option("--planner", a->planner, planner_help())->capture_default_str();
    cmd->add_option("--planner-param", a->planner_params,
                    "Set a planner parameter, NAME=VALUE (repeatable; --planner-help lists them)");
    cmd->add_flag("--planner-help", a->planner_help, "List the planners and their parameters, then exit");
    cmd->add_flag("--list-planners", a->list_planners, "Print the planners' names, one a line, then exit");
    cmd->add_option("--modes", a->modes,
                    "Actuating modes the path may use, e.g. 1 or 2,3,4 (default: all eight; one mode: no switches)");
    cmd->add_option("--start-mode", a->start_mode, "Actuating mode at the start, 1-8 (default: free)");
    cmd->add_option("--goal-mode", a->goal_mode, "Actuating mode at the goal, 1-8 (default: free)");
    cmd->add_option("--objective", a->objective,
                    "length: length + switch cost; clearance: also keeps away from the thresholds")
        ->capture_default_str();
    cmd->add_option("--schedule", a->schedule,
                    "How modes are chosen along the path: 'switches' (fewest switches, then clutch changes) or "
                    "'time' (the shortest timed trajectory, switch holds included)")
        ->check(CLI::IsMember({"switches", "time"}))
        ->capture_default_str();
    cmd->add_option("--along", a->along,
                    "Schedule actuating modes along a given pose path (CSV with header x,y,phi_deg) instead of "
                    "planning one");
    cmd->add_option("--roadmap", a->roadmap,
                    "Plan on a prepared roadmap file (vam roadmap build) instead of planning from scratch; "
                    "--geometry and thresholds, when given, must be the file's; another --scene repairs the roadmap "
                    "for it (plan.json's roadmap_repair says what was re-checked and dropped)");
    cmd->add_option("--trajectory", a->trajectory,
                    "Also time the path and write the joint trajectory as CSV "
                    "(t,x,y,phi_deg,mode,q1..q3,alpha1..3,delta1..3; degrees)");
    cmd->add_option("--animate", a->animate, "Also write a self-contained HTML page that plays the trajectory");
    cmd->add_option("--rate", a->rate_hz, "Trajectory sample rate, samples per second (plus a row at every rest "
                                          "instant)")
        ->capture_default_str();
    a->dt_option = cmd->add_option("--dt", a->timing.dt, "Trajectory sample period, seconds (instead of --rate)")
                       ->excludes("--rate");
    a->blend_option = cmd->add_option("--blend", a->blend,
                                      "Corner blends pass within this distance (path metric) of each waypoint; 0: "
                                      "stop at every corner. Default 0.1 with --along; planned paths are blended "
                                      "as far as validity allows unless given");
    cmd->add_option("--max-joint-jerk", a->timing.max_jerk_deg_s3,
                    "Jerk limit of every actuated joint, degrees per second cubed (0: none)")
        ->capture_default_str();
    cmd->add_option("--max-joint-velocity", a->timing.max_velocity_deg_s,
                    "Velocity limit of every actuated joint, degrees per second")
        ->capture_default_str();
    cmd->add_option("--max-joint-acceleration", a->timing.max_acceleration_deg_s2,
                    "Acceleration limit of every actuated joint, degrees per second squared")
        ->capture_default_str();
    cmd->add_option("--switch-duration", a->timing.switch_duration_s,
                    "Time the mechanism stands still at each switch while the clutches change, seconds")
        ->capture_default_str();
    cmd->add_option("--payload", a->payload,
                    "Wrench FX,FY,MZ on the platform at P: adds the static actuator torques tau = J^T w");
    a->command = cmd;
    apply_option_limits(*cmd);  // option_limits.cpp: the bound of every numeric option
    cmd->callback([a, &job] { job = [a] { return run_plan(*a); }; });
}

}  // namespace vam::cli
