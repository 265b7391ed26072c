#include "vam/requests/plan.hpp"

#include <cstring>

#include <cmath>
#include <cstdio>
#include <utility>

#include "vam/io/deflection_document.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/roadmap_repair_document.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/objective_kind.hpp"

namespace vam::requests {
namespace {

/// The library's field names of the options a plan reads, as option keys: an error the
/// library raises is rethrown naming the option as the caller spelled it.
struct FieldName {
    const char* field;
    const char* key;
};
constexpr FieldName kFieldNames[] = {
    {"settings.modes", "modes"},
    {"settings.switch_cost", "switch_cost"},
    {"settings.payload_wrench", "payload"},
    {"max_velocity_deg_s", "max_joint_velocity"},
    {"max_acceleration_deg_s2", "max_joint_acceleration"},
    {"max_jerk_deg_s3", "max_joint_jerk"},
    {"switch_duration_s", "switch_duration"},
    {"blend", "blend"},
    {"time_limit_s", "time"},
    {"max_memory_mb", "max_memory"},
    {"seed", "seed"},
    {"planner", "planner"},
    {"objective", "objective"},
    {"index", "index"},
};
constexpr FieldName kJointFieldNames[] = {
    {"max_joint_velocity_deg_s", "max_joint_velocity"},
    {"max_joint_acceleration_deg_s2", "max_joint_acceleration"},
    {"max_joint_jerk_deg_s3", "max_joint_jerk"},
};

/// Runs `f`; a vam::Error naming a library field is rethrown naming its option.
template <class F>
decltype(auto) naming_options(const OptionValues& v, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        const std::string& field = e.field();
        for (const FieldName& n : kFieldNames)
            if (field == n.field) throw Error(e.kind(), v.name(n.key), e.reason());
        // A joint of a per-joint limit: "max_joint_velocity_deg_s[1]".
        for (const FieldName& n : kJointFieldNames) {
            const std::string prefix = std::string(n.field) + "[";
            if (field.size() == prefix.size() + 2 && field.rfind(prefix, 0) == 0 && field.back() == ']' &&
                field[prefix.size()] >= '0' && field[prefix.size()] <= '2')
                throw Error(e.kind(), v.joint_name(n.key, field[prefix.size()] - '0'), e.reason());
        }
        const std::string params = "planner_params.";
        if (field.rfind(params, 0) == 0) throw Error(e.kind(), v.name("planner_params") + " " + field.substr(params.size()), e.reason());
        // The planning margins (docs/conventions.md section 5) are the library's; the
        // threshold the caller set is what leaves no room for them.
        if (field == "settings.inv_kappa_margin")
            throw Error(e.kind(), v.name("min_inv_kappa"), "must stay below 1 minus the planning margin 0.005: " + e.reason());
        if (field == "settings.psi_margin_deg")
            throw Error(e.kind(), v.name("max_psi"), "must stay above the planning margin 0.5 deg: " + e.reason());
        throw;
    }
}

Thresholds thresholds_of(const OptionValues& v, std::vector<OptionWarning>& warnings) {
    std::vector<std::string> unusual;
    const Thresholds t = read_thresholds(v, unusual);
    for (std::string& line : unusual) warnings.push_back({std::move(line), false});
    return t;
}

std::optional<ActuatingMode> end_mode(const OptionValues& v, const char* key) {
    const long long n = v.integer(key);
    if (n == 0) return std::nullopt;
    return ActuatingMode::from_number(static_cast<int>(n));
}

}  // namespace

namespace {

/// One joint limit: the option's value when given (one number or three), else the
/// geometry's actuator limit (checked against the option's bounds, named by its key in the
/// geometry), else the option's default. Three equal values are the scalar, so that one
/// number times exactly as it always did.
void read_joint_limit(const OptionValues& v, const char* key, const std::optional<LegValues>& file,
                      const char* file_key, double& scalar, std::optional<std::array<double, 3>>& per_joint) {
    std::optional<std::array<double, 3>> limits = v.joints(key);
    if (!limits && file) {
        const OptionSpec& spec = option(v.command(), key);
        for (int i = 0; i < 3; ++i) {
            const double x = (*file)[static_cast<std::size_t>(i)];
            check_bounds(spec, x, io::format_double(x),
                         v.name("geometry") + " actuator_limits." + file_key + "[" + std::to_string(i) + "]");
        }
        limits = *file;
    }
    per_joint.reset();
    if (!limits) {
        scalar = v.real(key);
    } else if ((*limits)[0] == (*limits)[1] && (*limits)[1] == (*limits)[2]) {
        scalar = (*limits)[0];
    } else {
        per_joint = limits;
    }
}

}  // namespace

TrajectoryOptions read_timing(const OptionValues& v, bool along, const Geometry* geometry) {
    TrajectoryOptions t;
    const ActuatorLimits none;
    const ActuatorLimits& file = geometry ? geometry->actuator_limits : none;
    read_joint_limit(v, "max_joint_velocity", file.max_velocity_deg_s, "max_velocity_deg_s", t.max_velocity_deg_s,
                     t.max_joint_velocity_deg_s);
    read_joint_limit(v, "max_joint_acceleration", file.max_acceleration_deg_s2, "max_acceleration_deg_s2",
                     t.max_acceleration_deg_s2, t.max_joint_acceleration_deg_s2);
    read_joint_limit(v, "max_joint_jerk", file.max_jerk_deg_s3, "max_jerk_deg_s3", t.max_jerk_deg_s3,
                     t.max_joint_jerk_deg_s3);
    t.switch_duration_s = v.real("switch_duration");
    if (v.has("dt") && v.has("rate")) v.fail("dt", "excludes " + v.name("rate") + " (give one of them)");
    t.dt = v.has("dt") ? v.real("dt") : 1.0 / v.real("rate");
    // Blends: within `blend` of each given pose along a pose path (default 0.1); a
    // planned path's corners are blended as far as validity allows unless it is given.
    if (const std::optional<double> blend = v.real_if_given("blend")) t.blend = *blend;
    else if (along) t.blend = 0.1;
    naming_options(v, [&] {
        try {
            t.validate();
        } catch (const Error& e) {  // the period is the option given: --dt, or --rate's inverse
            if (e.field() == "dt") throw Error(e.kind(), v.name(v.has("dt") ? "dt" : "rate"), e.reason());
            throw;
        }
    });
    return t;
}

namespace {

/// io's rule of options with no effect, with the given options of `v`.
void warn_ineffective(const OptionValues& v, const PlanJob& job, std::vector<OptionWarning>& warnings) {
    using O = io::PlanOption;
    static const std::pair<const char*, O> kOptions[] = {
        {"planner", O::Planner}, {"time", O::Time}, {"seed", O::Seed}, {"max_memory", O::MaxMemory},
        {"objective", O::Objective}, {"rate", O::Rate}, {"dt", O::Dt}, {"blend", O::Blend},
        {"max_joint_jerk", O::MaxJointJerk}, {"max_joint_velocity", O::MaxJointVelocity},
        {"max_joint_acceleration", O::MaxJointAcceleration}, {"switch_duration", O::SwitchDuration},
        {"switch_cost", O::SwitchCost}, {"schedule", O::Schedule}};
    std::vector<O> given;
    for (const auto& [key, o] : kOptions)
        if (v.has(key)) given.push_back(o);
    // 0 iterations is no work budget: only a positive one replaces the time limit.
    if (job.request.iterations > 0) given.push_back(O::Iterations);
    const io::PlanRun run{!job.request.along.empty(), job.roadmap.has_value(), job.timed, job.by_time,
                          job.request.objective == planner::Objective::Duration};
    for (const std::string& line : io::ineffective_plan_options(given, run, v.spelling())) warnings.push_back({line, true});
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

namespace {

/// The process wrench, the deflection bound and the stiffness schedule go together, and
/// need an elastostatics object in the geometry (docs/elastostatics.md).
void stiffness_options(const OptionValues& v, const PlanningSettings& s, bool by_stiffness, bool given_model) {
    const std::string wrench = v.name("process_wrench");
    if (s.max_deflection && !s.process_wrench)
        v.fail("max_deflection", "needs " + wrench + " FX,FY,MZ, the load whose deflection it bounds");
    if (by_stiffness && !s.process_wrench)
        v.fail("schedule", "stiffness needs " + wrench + " FX,FY,MZ, the load whose deflection it weighs");
    if (s.process_wrench && !s.mechanism.geometry().elastostatics) {
        const std::string which = v.has("geometry") ? "the geometry given has none"
                                  : given_model     ? "the geometry planned on has none"
                                                    : "the paper's geometry (no " + v.name("geometry") + ") has none";
        v.fail("process_wrench", "needs an elastostatics object in the geometry (docs/elastostatics.md); " + which);
    }
}

}  // namespace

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
    if (context.base) s = *context.base;
    if (v.has("geometry")) s.mechanism = v.mechanism("geometry");
    if (v.has("index") || v.has("length") || !context.base) s.index = read_index_options(v);
    if (v.has("min_inv_kappa") || v.has("max_psi") || !context.base) s.thresholds = thresholds_of(v, job.warnings);
    if (v.has("scene")) s.scene = v.scene("scene");
    s.payload_wrench = v.triple("payload");
    s.process_wrench = v.triple("process_wrench");
    s.max_deflection = v.real_if_given("max_deflection");
    s.switch_cost = v.real("switch_cost");
    if (const std::optional<ModeSet> modes = v.modes("modes")) s.modes = *modes;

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
    r.start_mode = end_mode(v, "start_mode");
    r.goal_mode = end_mode(v, "goal_mode");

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
    stiffness_options(v, s, job.by_stiffness, context.base.has_value() || job.roadmap.has_value());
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
    out.result = naming_options(names, [&] {
        try {
            return job.roadmap ? job.roadmap->roadmap->plan(r) : planner::plan(r);
        } catch (const Error& e) {
            // "pose 3" is the third pose of the given path: say which line of which file.
            if (e.kind() != Error::Kind::InvalidInput || e.field().rfind("pose ", 0) != 0 || r.along.empty()) throw;
            const std::size_t index = std::stoul(e.field().substr(5)) - 1;
            if (!job.along_file.empty())
                throw Error(e.kind(), job.along_file + " line " + std::to_string(job.along_lines.at(index)), e.reason());
            throw Error(e.kind(), names.name("along") + "[" + std::to_string(index) + "]", e.reason());
        }
    });
    out.result.reason = spelled_reason(out.result.reason, names);
    // The duration objective has already timed each candidate under both schedules.
    if (job.by_time && out.result.status == PlanStatus::Solved && r.objective != planner::Objective::Duration)
        out.by_time = reschedule_by_time(r.settings, job.timing, r.start_mode, r.goal_mode, out.result);

    if (job.by_stiffness && out.result.status == PlanStatus::Solved && r.objective != planner::Objective::Duration)
        out.by_stiffness = reschedule_by_stiffness(r.settings, r.start_mode, r.goal_mode, out.result);

    out.document = io::plan_document(out.result);
    if (job.roadmap && job.roadmap->repair)
        out.document["roadmap_repair"] = io::roadmap_repair_document(*job.roadmap->repair, job.roadmap->poses);
    if (out.by_stiffness) {  // docs/elastostatics.md: the peak, and the default schedule's beside it
        nlohmann::json& j = out.document["schedule"];
        j = {{"criterion", "stiffness"},
             {"peak_deflection", out.by_stiffness->peak_deflection},
             {"default_peak_deflection", out.by_stiffness->given_peak_deflection},
             {"rescheduled", out.by_stiffness->ok}};
        if (!out.by_stiffness->ok) j["note"] = out.by_stiffness->reason;
    }
    if (r.settings.process_wrench && out.result.status == PlanStatus::Solved)
        out.document["deflection"] = io::path_deflection_document(r.settings, out.result.path);
    if (out.by_time) {  // docs/dynamics.md: the criterion, and the default schedule's duration beside it
        out.document["schedule"] = {{"criterion", "time"},
                                    {"duration_s", out.by_time->duration},
                                    {"default_duration_s", out.by_time->given_duration},
                                    {"runs_timed", out.by_time->runs_timed}};
    }
    if (job.timed && out.result.status == PlanStatus::Solved) {
        out.trajectory = naming_options(names, [&] {
            try {
                TrajectoryOptions timing = job.timing;
                timing.plot_samples = true;  // the plan's own trajectory feeds the torque plot
                return time_parameterize(r.settings, out.result.path, timing);
            } catch (const Error& e) {  // the sample bound: duration x rate (docs/conventions.md section 8)
                if (e.field() != "dt") throw;
                throw Error(e.kind(), names.name(job.sample_option), e.reason());
            }
        });
        out.document["trajectory"] = io::trajectory_summary(*out.trajectory, job.timing);
    }
    return out;
}

RoadmapBuildJob read_roadmap_build(const OptionValues& v, std::vector<OptionWarning>& warnings) {
    RoadmapBuildJob job;
    PlanningSettings& s = job.settings;
    if (v.has("geometry")) s.mechanism = v.mechanism("geometry");
    if (v.has("scene")) s.scene = v.scene("scene");
    s.index = read_index_options(v);
    s.thresholds = thresholds_of(v, warnings);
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
