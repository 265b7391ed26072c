#include "vam/requests/plan.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "plan_steps.hpp"

#include "vam/io/number_format.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/io/roadmap_repair_document.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/objective_kind.hpp"

namespace vam::requests {

using detail::naming_options;

namespace {

/// io's rule of options with no effect, with the given options of `v`.
void warn_ineffective(const OptionValues& v, const PlanJob& job, std::vector<OptionWarning>& warnings) {
    const io::PlanRun run{!job.request.along.empty(), job.roadmap.has_value(), job.timed, job.by_time,
                          job.request.objective == planner::Objective::Duration};
    detail::warn_ineffective(v, job.request.iterations, run, warnings);
    if (job.roadmap) {
        std::vector<std::string> budget;
        for (const char* key : {"time", "iterations", "max_memory"})
            if (v.has(key)) budget.push_back(v.name(key));
        if (!budget.empty())
            warnings.push_back({io::listed(budget) + (budget.size() == 1 ? " has" : " have") + " no effect with " +
                                    (v.spelling() == Spelling::Cli ? "--roadmap" : "a prepared roadmap") +
                                    ": a query's work is bounded by the roadmap",
                                true});
    }
}

/// The settings of a plan on `file`: those the options give, the file's otherwise.
void roadmap_settings(const OptionValues& v, const planner::PreparedRoadmap& file, PlanningSettings& s) {
    const PlanningSettings& built = file.settings();
    if (!v.has("geometry")) s.mechanism = built.mechanism;
    if (!v.has("min_inv_kappa")) s.thresholds.min_inv_kappa = built.thresholds.min_inv_kappa;
    if (!v.has("max_psi")) s.thresholds.max_psi_deg = built.thresholds.max_psi_deg;
    if (!v.has("index")) s.index.index = built.index.index;
    if (!v.has("length")) s.index.normalizing_length = built.index.normalizing_length;
    if (!v.has("scene")) s.scene = built.scene;
    s.inv_kappa_margin = built.inv_kappa_margin;
    s.psi_margin_deg = built.psi_margin_deg;
    s.check_step = built.check_step;
}

}  // namespace

RoadmapForScene roadmap_for_scene(const std::shared_ptr<const planner::PreparedRoadmap>& file,
                                  const PlanningSettings& settings, const std::string& what, const std::string& source) {
    // Any difference but the scene's is named first, as when the scenes agree.
    PlanningSettings same_scene = settings;
    same_scene.scene = file->settings().scene;
    const std::string other = file->difference(same_scene);
    if (!other.empty()) throw_invalid(what, source + ": " + other);
    RoadmapForScene r{file, std::nullopt, file->stats().poses};
    if (file->difference(settings).empty()) return r;
    planner::RoadmapRepair report;
    r.roadmap = std::make_shared<const planner::PreparedRoadmap>(file->repaired(settings, &report));
    r.repair = report;
    return r;
}

nlohmann::json roadmap_stats_document(const planner::PreparedRoadmap& roadmap) {
    const planner::RoadmapStats& s = roadmap.stats();
    return {{"samples", s.samples},         {"poses", s.poses},
            {"nodes", s.nodes},             {"motion_edges", s.motion_edges},
            {"switch_edges", s.switch_edges}, {"build_time_s", s.build_time_s},
            {"memory_mb", s.memory_mb},     {"memory_limited", s.memory_limited},
            {"repairs", s.repairs},         {"seed", roadmap.seed()},
            {"neighbours", roadmap.neighbours()}};
}

std::string describe_repair(const planner::RoadmapRepair& r, std::size_t poses) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "repaired in %.2f s: %zu obstacles added, %zu removed%s; re-checked %zu of %zu poses (%zu dropped, "
                  "%zu nodes) and %zu motions (%zu pose-mode motions dropped)",
                  r.time_s, r.obstacles_added, r.obstacles_removed,
                  r.full ? " (a scene value besides the obstacles changed, or the roadmap had none: everything re-checked)"
                         : "",
                  r.poses_checked, poses, r.poses_dropped, r.nodes_dropped, r.edges_checked, r.motion_edges_dropped);
    return line;
}

PlanJob read_plan_job(const OptionValues& v, const PlanContext& context) {
    PlanJob job;
    job.spelling = v.spelling();
    planner::PlanRequest& r = job.request;
    const bool has_start = v.has("start"), has_goal = v.has("goal"), along = v.has("along");
    if (has_start != has_goal) v.fail(has_start ? "goal" : "start", v.name("start") + " and " + v.name("goal") + " go together");
    if (along && has_start) v.fail("along", "takes the place of " + v.name("start") + " and " + v.name("goal"));
    if (!has_start && !along && !context.demonstration_without_ends) v.fail("start", "is required: [x, y, phi_deg]");

    // The model: the base's, then the options'.
    PlanningSettings& s = r.settings;
    detail::read_model(v, context, s, job.warnings);

    // The planner and its budget.
    r.time_limit_s = v.real("time");
    if (context.max_time_s && r.time_limit_s > *context.max_time_s) {
        v.fail("time", "must be at most " + io::format_double(*context.max_time_s) + " s (the server's " +
                           context.max_time_flag + "), got " + io::format_double(r.time_limit_s));
    }
    r.iterations = static_cast<std::size_t>(v.integer("iterations"));
    if (context.max_iterations && r.iterations > *context.max_iterations) {
        v.fail("iterations", "must be at most " + std::to_string(*context.max_iterations) + " (the server's cap), got " +
                                 std::to_string(r.iterations));
    }
    r.seed = static_cast<std::uint32_t>(v.integer("seed"));
    r.max_memory_mb = v.real("max_memory");
    r.planner = naming_options(v, [&] { return planner::parse_planner(v.text("planner")); });
    r.objective = naming_options(v, [&] { return planner::parse_objective(v.text("objective")); });
    r.planner_params = v.params("planner_params");
    r.start_mode = detail::end_mode(v, "start_mode");
    r.goal_mode = detail::end_mode(v, "goal_mode");

    // The query.
    if (along) {
        if (v.has("roadmap") || context.roadmap) v.fail("along", "does not go with a prepared roadmap");
        r.set_along(v.poses("along", &job.along_lines));
        if (!job.along_lines.empty()) job.along_file = v.text("along");
    } else if (has_start) {
        r.start = *v.pose("start");
        r.goal = *v.pose("goal");
    } else {
        job.demonstration = true;
        const planner::PlanRequest d = planner::demonstration_request();
        r.start = d.start;
        r.goal = d.goal;
    }

    // The timing: always read, so that bad timing options fail before planning.
    job.by_time = v.text("schedule") == "time";
    job.by_stiffness = v.text("schedule") == "stiffness";
    job.timed = context.always_timed || v.has("trajectory");
    job.timing = read_timing(v, along, &s.mechanism.geometry());
    job.sample_option = v.has("dt") ? "dt" : "rate";
    // The duration objective times its candidates as the trajectory is timed.
    if (r.objective == planner::Objective::Duration) r.timing = job.timing;

    // A prepared roadmap: the program's file, or the server's; repaired for the scene.
    std::shared_ptr<const planner::PreparedRoadmap> roadmap = context.roadmap;
    std::string source = context.roadmap_source;
    if (v.has("roadmap")) {
        source = v.text("roadmap");
        roadmap = std::make_shared<const planner::PreparedRoadmap>(planner::PreparedRoadmap::load(source));
    }
    if (roadmap) {
        const std::string what = v.has("roadmap") ? v.name("roadmap") : "roadmap";
        const auto refuse = [&](const char* key, const std::string& why) {
            if (v.has(key)) v.fail(key, "does not go with " + (v.spelling() == Spelling::Cli ? std::string("--roadmap") : "a prepared roadmap") + why);
        };
        if (r.objective == planner::Objective::Clearance) v.fail("objective", "only length and duration go with " + std::string(v.spelling() == Spelling::Cli ? "--roadmap" : "a prepared roadmap"));
        if (v.text("planner") != "vamrm") refuse("planner", " (the roadmap is the planner)");
        refuse("planner_params", "");
        refuse("modes", " (it was built over every mode)");
        refuse("payload", " (it was built without a payload wrench)");
        refuse("max_deflection", " (it was built without a deflection bound: plan without " +
                                     std::string(v.spelling() == Spelling::Cli ? "--roadmap" : "a prepared roadmap") +
                                     " to bound the deflection)");
        if (v.has("roadmap")) roadmap_settings(v, *roadmap, s);
        job.roadmap = roadmap_for_scene(roadmap, s, what, source);
        const double switch_cost = s.switch_cost;
        const std::optional<Eigen::Vector3d> process_wrench = s.process_wrench;
        s = job.roadmap->roadmap->settings();  // the repaired roadmap's scene
        s.switch_cost = switch_cost;
        s.process_wrench = process_wrench;  // reported and scheduled for, not planned with
        // The roadmap's geometry gives the actuator limits the options leave.
        job.timing = read_timing(v, along, &s.mechanism.geometry());
        if (r.objective == planner::Objective::Duration) r.timing = job.timing;
    }
    detail::stiffness_options(v, s, job.by_stiffness, context.base.has_value() || job.roadmap.has_value());
    naming_options(v, [&] { r.validate(); });
    warn_ineffective(v, job, job.warnings);
    return job;
}

namespace {

/// A planner's reason names PlanRequest's fields ("raise the budget (max_memory_mb)"):
/// in the caller's spelling, the options that set them ("--max-memory", "max_memory").
std::string spelled_reason(std::string reason, const OptionValues& names) {
    const std::pair<const char*, const char*> fields[] = {
        {"(max_memory_mb)", "max_memory"}, {"(time_limit_s)", "time"}, {"(planner_params ", "planner_params"}};
    for (const auto& [field, key] : fields) {
        const std::string spelled = "(" + names.name(key) + (field[std::strlen(field) - 1] == ' ' ? " " : ")");
        for (std::size_t at = 0; (at = reason.find(field, at)) != std::string::npos; at += spelled.size())
            reason.replace(at, std::strlen(field), spelled);
    }
    return reason;
}

}  // namespace

PlanOutcome run_plan_job(const PlanJob& job) {
    PlanOutcome out;
    const planner::PlanRequest& r = job.request;
    OptionValues names("plan", job.spelling, false, false);
    out.result = detail::naming_poses(names, {&r.along, &job.along_file, &job.along_lines}, [&] {
        return job.roadmap ? job.roadmap->roadmap->plan(r) : planner::plan(r);
    });
    out.result.reason = spelled_reason(out.result.reason, names);
    detail::FollowUp f;
    f.settings = &r.settings;
    f.start_mode = r.start_mode;
    f.goal_mode = r.goal_mode;
    f.timing = &job.timing;
    f.timed = job.timed;
    // The duration objective has already timed each candidate under both schedules.
    f.by_time = job.by_time && r.objective != planner::Objective::Duration;
    f.by_stiffness = job.by_stiffness && r.objective != planner::Objective::Duration;
    f.sample_option = job.sample_option;
    detail::follow_plan(out, f, names);
    if (job.roadmap && job.roadmap->repair)
        out.document["roadmap_repair"] = io::roadmap_repair_document(*job.roadmap->repair, job.roadmap->poses);
    return out;
}

RoadmapBuildJob read_roadmap_build(const OptionValues& v, std::vector<OptionWarning>& warnings) {
    RoadmapBuildJob job;
    PlanningSettings& s = job.settings;
    if (v.has("geometry")) s.mechanism = v.mechanism("geometry");
    if (v.has("scene")) s.scene = v.scene("scene");
    s.index = read_index_options(v);
    std::vector<std::string> unusual;
    s.thresholds = read_thresholds(v, unusual);
    for (std::string& line : unusual) warnings.push_back({std::move(line), false});
    planner::RoadmapBuildOptions& o = job.options;
    if (v.has("time") && v.has("samples"))
        throw_invalid(v.name("samples"), "replaces the time budget: give " + v.name("time") + " or " + v.name("samples") +
                                             ", not both");
    o.time_limit_s = v.real("time");
    o.samples = v.has("samples") ? static_cast<std::size_t>(v.integer("samples")) : 0;  // 0: the time budget
    o.seed = static_cast<std::uint32_t>(v.integer("seed"));
    o.neighbours = static_cast<int>(v.integer("neighbours"));
    o.max_memory_mb = v.real("max_memory");
    naming_options(v, [&] { s.validate(); });
    return job;
}

}  // namespace vam::requests
