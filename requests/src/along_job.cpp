// What a planning job and a plan along a given pose path share (plan_steps.hpp), and the
// plan along a given pose path without the planner (along.hpp).

#include "vam/requests/along.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "plan_steps.hpp"
#include "vam/io/deflection_document.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/base/error.hpp"
#include "vam/path/along.hpp"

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

Thresholds read_plan_thresholds(const OptionValues& v, std::vector<OptionWarning>& warnings) {
    std::vector<std::string> unusual;
    const Thresholds t = read_thresholds(v, unusual);
    for (std::string& line : unusual) warnings.push_back({std::move(line), false});
    return t;
}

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

namespace detail {

void rethrow_naming_option(const OptionValues& v, const Error& e) {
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

std::optional<ActuatingMode> end_mode(const OptionValues& v, const char* key) {
    const long long n = v.integer(key);
    if (n == 0) return std::nullopt;
    return ActuatingMode::from_number(static_cast<int>(n));
}

void read_model(const OptionValues& v, const PlanContext& context, PlanningSettings& s,
                std::vector<OptionWarning>& warnings) {
    if (context.base) s = *context.base;
    if (v.has("geometry")) s.mechanism = v.mechanism("geometry");
    if (v.has("index") || v.has("length") || !context.base) s.index = read_index_options(v);
    if (v.has("min_inv_kappa") || v.has("max_psi") || !context.base) s.thresholds = read_plan_thresholds(v, warnings);
    if (v.has("scene")) s.scene = v.scene("scene");
    s.payload_wrench = v.triple("payload");
    s.process_wrench = v.triple("process_wrench");
    s.max_deflection = v.real_if_given("max_deflection");
    s.switch_cost = v.real("switch_cost");
    if (const std::optional<ModeSet> modes = v.modes("modes")) s.modes = *modes;
}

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

void follow_plan(PlanOutcome& out, const FollowUp& f, const OptionValues& names) {
    const PlanningSettings& settings = *f.settings;
    const bool solved = out.result.status == PlanStatus::Solved;
    if (f.by_time && solved)
        out.by_time = reschedule_by_time(settings, *f.timing, f.start_mode, f.goal_mode, out.result);
    if (f.by_stiffness && solved) out.by_stiffness = reschedule_by_stiffness(settings, f.start_mode, f.goal_mode, out.result);

    out.document = io::plan_document(out.result);
    if (out.by_stiffness) {  // docs/elastostatics.md: the peak, and the default schedule's beside it
        nlohmann::json& j = out.document["schedule"];
        j = {{"criterion", "stiffness"},
             {"peak_deflection", out.by_stiffness->peak_deflection},
             {"default_peak_deflection", out.by_stiffness->given_peak_deflection},
             {"rescheduled", out.by_stiffness->ok}};
        if (!out.by_stiffness->ok) j["note"] = out.by_stiffness->reason;
    }
    if (settings.process_wrench && solved)
        out.document["deflection"] = io::path_deflection_document(settings, out.result.path);
    if (out.by_time) {  // docs/dynamics.md: the criterion, and the default schedule's duration beside it
        out.document["schedule"] = {{"criterion", "time"},
                                    {"duration_s", out.by_time->duration},
                                    {"default_duration_s", out.by_time->given_duration},
                                    {"runs_timed", out.by_time->runs_timed}};
    }
    if (f.timed && solved) {
        out.trajectory = naming_options(names, [&] {
            try {
                TrajectoryOptions timing = *f.timing;
                timing.plot_samples = true;  // the plan's own trajectory feeds the torque plot
                return time_parameterize(settings, out.result.path, timing);
            } catch (const Error& e) {  // the sample bound: duration x rate (docs/conventions.md section 8)
                if (e.field() != "dt") throw;
                throw Error(e.kind(), names.name(f.sample_option), e.reason());
            }
        });
        out.document["trajectory"] = io::trajectory_summary(*out.trajectory, *f.timing);
    }
}

}  // namespace detail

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
    detail::naming_options(v, [&] {
        try {
            t.validate();
        } catch (const Error& e) {  // the period is the option given: --dt, or --rate's inverse
            if (e.field() == "dt") throw Error(e.kind(), v.name(v.has("dt") ? "dt" : "rate"), e.reason());
            throw;
        }
    });
    return t;
}

namespace detail {

void warn_ineffective(const OptionValues& v, std::size_t iterations, const io::PlanRun& run,
                      std::vector<OptionWarning>& warnings) {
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
    if (iterations > 0) given.push_back(O::Iterations);
    for (const std::string& line : io::ineffective_plan_options(given, run, v.spelling())) warnings.push_back({line, true});
}

}  // namespace detail

AlongJob read_along_job(const OptionValues& v, const PlanContext& context) {
    AlongJob job;
    job.spelling = v.spelling();
    const bool has_start = v.has("start"), has_goal = v.has("goal"), along = v.has("along");
    if (has_start != has_goal) v.fail(has_start ? "goal" : "start", v.name("start") + " and " + v.name("goal") + " go together");
    if (along && has_start) v.fail("along", "takes the place of " + v.name("start") + " and " + v.name("goal"));
    if (!along) {
        const std::string why = "this build has no planner (-DVAM_BUILD_PLANNER=OFF): only the modes along a given pose "
                                "path are planned (" + v.name("along") + ")";
        v.fail(has_start ? "start" : "along", has_start ? "needs the planner; " + why : "is required: " + why);
    }
    if (v.has("roadmap") || context.roadmap) v.fail("along", "does not go with a prepared roadmap");

    PlanningSettings& s = job.settings;
    detail::read_model(v, context, s, job.warnings);
    // The planner's budget and choice have no effect along a given path (warned below);
    // their values are read, so that a bad one is the same error as with the planner.
    v.real("time");
    const std::size_t iterations = static_cast<std::size_t>(v.integer("iterations"));
    job.query.seed = static_cast<std::uint32_t>(v.integer("seed"));
    job.max_memory_mb = v.real("max_memory");
    const std::map<std::string, std::string> params = v.params("planner_params");
    if (!params.empty())
        throw Error(Error::Kind::InvalidInput, v.name("planner_params") + " " + params.begin()->first,
                    "a pose path is scheduled, not planned: planner parameters do not apply");
    job.query.start_mode = detail::end_mode(v, "start_mode");
    job.query.goal_mode = detail::end_mode(v, "goal_mode");
    job.query.set_along(v.poses("along", &job.along_lines));
    if (!job.along_lines.empty()) job.along_file = v.text("along");

    // The timing: always read, so that bad timing options fail before scheduling.
    job.by_time = v.text("schedule") == "time";
    job.by_stiffness = v.text("schedule") == "stiffness";
    job.timed = context.always_timed || v.has("trajectory");
    job.timing = read_timing(v, true, &s.mechanism.geometry());
    job.sample_option = v.has("dt") ? "dt" : "rate";
    detail::stiffness_options(v, s, job.by_stiffness, context.base.has_value());
    if (v.text("objective") == "duration")
        v.fail("objective", "duration plans a path; along a given pose path the modes are chosen by duration with the "
                            "schedule by time");
    detail::naming_options(v, [&] {
        job.query.validate();
        s.validate();
    });
    detail::warn_ineffective(v, iterations, io::PlanRun{true, false, job.timed, job.by_time, false}, job.warnings);
    return job;
}

PlanOutcome run_along_job(const AlongJob& job) {
    PlanOutcome out;
    const OptionValues names("plan", job.spelling, false, false);
    out.result = detail::naming_poses(names, {&job.query.along, &job.along_file, &job.along_lines},
                                      [&] { return plan_along(job.query, job.settings); });
    out.result.max_memory_mb = job.max_memory_mb;  // as a planned path reports its budget
    detail::FollowUp f;
    f.settings = &job.settings;
    f.start_mode = job.query.start_mode;
    f.goal_mode = job.query.goal_mode;
    f.timing = &job.timing;
    f.timed = job.timed;
    f.by_time = job.by_time;
    f.by_stiffness = job.by_stiffness;
    f.sample_option = job.sample_option;
    detail::follow_plan(out, f, names);
    return out;
}

}  // namespace vam::requests
