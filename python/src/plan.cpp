#include "plan.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "vam/io/option_notes.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/trajectory_document.hpp"
#include "convert.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::python {
namespace {

// plan() seeds OMPL's process-wide generator: one plan at a time per process.
std::mutex plan_mutex;

// plan()'s defaults: an argument given another value counts as given, for the warnings
// about options that have no effect (the vam program counts the flags typed).
constexpr double kDefaultTime = 1.0;
constexpr long long kDefaultIterations = 0;
constexpr long long kDefaultSeed = 1;
const char* const kDefaultPlanner = "vamrm";
const char* const kDefaultObjective = "length";

/// vam::io's rule, as `vam plan` applies it: the planner's options with along, time
/// beside iterations. The timing options are trajectory's own keys here, so they are
/// never given without a timed path.
void warn_ineffective(const py::object& along, double time, long long iterations, long long seed,
                      const std::string& planner_name, const std::string& objective, double max_memory,
                      bool timed, bool by_time) {
    using O = vam::io::PlanOption;
    std::vector<O> given;
    if (planner_name != kDefaultPlanner) given.push_back(O::Planner);
    if (time != kDefaultTime) given.push_back(O::Time);
    if (iterations != kDefaultIterations) given.push_back(O::Iterations);
    if (seed != kDefaultSeed) given.push_back(O::Seed);
    if (max_memory != vam::kDefaultMemoryBudgetMb) given.push_back(O::MaxMemory);
    if (objective != kDefaultObjective) given.push_back(O::Objective);
    const vam::io::PlanRun run{!along.is_none(), false, timed, by_time};
    warn(vam::io::ineffective_plan_options(given, run, vam::io::Spelling::Python), WarningKind::IneffectiveOption);
}

std::string type_name(const py::handle& value) {
    return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

double finite_number(const py::handle& value, const std::string& field) {
    double v = 0.0;
    if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value)) {
        throw_invalid(field, "must be a number, got " + py::repr(value).cast<std::string>());
    }
    try {
        v = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
    } catch (py::error_already_set&) {
        throw_invalid(field, "must be a number, got " + py::repr(value).cast<std::string>());
    }
    if (!std::isfinite(v)) throw_invalid(field, "must be a finite number, got " + number_text(v));
    return v;
}

/// Three finite numbers; `expected` says what they are, for messages.
std::array<double, 3> triple_from(const py::handle& value, const std::string& field, const char* expected) {
    if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value) || py::len(value) != 3) {
        throw_invalid(field, std::string("expected ") + expected + ", got " + py::repr(value).cast<std::string>());
    }
    const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
    return {finite_number(s[0], field + "[0]"), finite_number(s[1], field + "[1]"), finite_number(s[2], field + "[2]")};
}

/// (x, y, phi_deg) as a Pose (phi in radians).
Pose pose_from(const py::handle& value, const std::string& field) {
    const auto v = triple_from(value, field, "(x, y, phi_deg), three numbers with phi in degrees");
    return Pose{v[0], v[1], deg_to_rad(v[2])};
}

std::optional<ActuatingMode> mode_from(int number, const std::string& field) {
    if (number == 0) return std::nullopt;
    if (number < 1 || number > 8) {
        throw_invalid(field, "actuating mode must be 1 to 8 (0: free), got " + std::to_string(number));
    }
    return ActuatingMode::from_number(number);
}

/// The timing options of the keyword arguments, validated; messages name the arguments.
vam::TrajectoryOptions timing_from(const py::dict& options) {
    vam::TrajectoryOptions t;
    static const std::pair<const char*, const char*> names[] = {
        {"max_joint_velocity", "max_velocity_deg_s"}, {"max_joint_acceleration", "max_acceleration_deg_s2"},
        {"switch_duration", "switch_duration_s"}, {"dt", "dt"}, {"max_joint_jerk", "max_jerk_deg_s3"},
        {"blend", "blend"}};
    for (const auto item : options) {
        const std::string key = py::str(item.first).cast<std::string>();
        if (key == "max_joint_velocity") t.max_velocity_deg_s = finite_number(item.second, key);
        else if (key == "max_joint_acceleration") t.max_acceleration_deg_s2 = finite_number(item.second, key);
        else if (key == "switch_duration") t.switch_duration_s = finite_number(item.second, key);
        else if (key == "dt") t.dt = finite_number(item.second, key);
        else if (key == "rate") {
            const double rate = finite_number(item.second, key);
            if (!(rate > 0.0)) throw_invalid(key, "must be a positive number of samples per second, got " + number_text(rate));
            t.dt = 1.0 / rate;
        } else if (key == "max_joint_jerk") t.max_jerk_deg_s3 = finite_number(item.second, key);
        else if (key == "blend") {
            if (!item.second.is_none()) t.blend = finite_number(item.second, key);
        }
        else if (key == "payload") {
            if (item.second.is_none()) continue;
            const auto w = triple_from(item.second, "payload", "(fx, fy, mz), three numbers");
            t.payload = Eigen::Vector3d(w[0], w[1], w[2]);
        } else {
            throw_invalid(key, "unknown trajectory option (expected max_joint_velocity, max_joint_acceleration, "
                               "max_joint_jerk, switch_duration, rate, dt, blend, payload)");
        }
    }
    try {
        t.validate();
    } catch (const Error& e) {
        for (const auto& [python_name, field] : names) {
            if (e.field() == field) throw_invalid(python_name, e.reason());
        }
        throw;
    }
    return t;
}

/// The waypoints of a plan dict (or a list of waypoint dicts) as a ModePath.
vam::ModePath path_from(const py::handle& plan) {
    py::object waypoints = py::reinterpret_borrow<py::object>(plan);
    if (py::isinstance<py::dict>(plan)) {
        const py::dict d = py::reinterpret_borrow<py::dict>(plan);
        if (d.contains("status") && !py::str(d["status"]).equal(py::str("solved"))) {
            throw_invalid("plan", "has no path to time (status " + py::str(d["status"]).cast<std::string>() + ")");
        }
        if (!d.contains("waypoints")) throw_invalid("plan", "has no \"waypoints\"");
        waypoints = d["waypoints"];
    }
    if (!py::isinstance<py::list>(waypoints) && !py::isinstance<py::tuple>(waypoints)) {
        throw_invalid("plan", "must be a dict returned by vam.plan or a list of waypoint dicts, got " + type_name(plan));
    }
    vam::ModePath path;
    int k = 0;
    for (const py::handle w : waypoints) {
        const std::string field = "plan.waypoints[" + std::to_string(k++) + "]";
        if (!py::isinstance<py::dict>(w)) throw_invalid(field, "must be a dict with x, y, phi_deg and mode");
        const py::dict d = py::reinterpret_borrow<py::dict>(w);
        for (const char* key : {"x", "y", "phi_deg", "mode"}) {
            if (!d.contains(key)) throw_invalid(field, std::string("has no \"") + key + "\"");
        }
        const double number = finite_number(d["mode"], field + ".mode");
        if (number != std::floor(number) || number < 1 || number > 8) {
            throw_invalid(field + ".mode", "actuating mode must be 1 to 8, got " + number_text(number));
        }
        path.waypoints.push_back({Pose{finite_number(d["x"], field + ".x"), finite_number(d["y"], field + ".y"),
                                       deg_to_rad(finite_number(d["phi_deg"], field + ".phi_deg"))},
                                  ActuatingMode::from_number(static_cast<int>(number))});
    }
    if (path.waypoints.empty()) throw_invalid("plan", "has no waypoints");
    return path;
}

py::array_t<double> column(const vam::Trajectory& tr, double (*get)(const vam::TrajectorySample&)) {
    py::array_t<double> a(static_cast<py::ssize_t>(tr.samples.size()));
    double* out = a.mutable_data();
    for (const auto& s : tr.samples) *out++ = get(s);
    return a;
}

py::array_t<double> joints(const vam::Trajectory& tr, std::array<double, 3> vam::TrajectorySample::*member,
                           bool degrees) {
    py::array_t<double> a({static_cast<py::ssize_t>(tr.samples.size()), py::ssize_t{3}});
    double* out = a.mutable_data();
    for (const auto& s : tr.samples) {
        for (double v : s.*member) *out++ = degrees ? rad_to_deg(v) : v;
    }
    return a;
}

/// The platform's rates as the CSV has them: x, y in geometry units, phi in degrees.
py::array_t<double> platform_rates(const vam::Trajectory& tr, std::array<double, 3> vam::TrajectorySample::*member) {
    py::array_t<double> a({static_cast<py::ssize_t>(tr.samples.size()), py::ssize_t{3}});
    double* out = a.mutable_data();
    for (const auto& s : tr.samples) {
        const std::array<double, 3>& v = s.*member;
        *out++ = v[0];
        *out++ = v[1];
        *out++ = rad_to_deg(v[2]);
    }
    return a;
}

/// trajectory_summary's fields (plan.json's "trajectory") plus the samples as arrays,
/// in the units and columns of `vam plan --trajectory`'s CSV.
py::dict trajectory_dict(const vam::PlanningSettings& settings, const vam::ModePath& path,
                         const vam::TrajectoryOptions& timing) {
    vam::Trajectory tr;
    {
        py::gil_scoped_release release;
        tr = vam::time_parameterize(settings, path, timing);
    }
    py::dict d = to_python(vam::io::trajectory_summary(tr, timing));
    d["t"] = column(tr, [](const vam::TrajectorySample& s) { return s.t; });
    d["x"] = column(tr, [](const vam::TrajectorySample& s) { return s.pose.x; });
    d["y"] = column(tr, [](const vam::TrajectorySample& s) { return s.pose.y; });
    d["phi_deg"] = column(tr, [](const vam::TrajectorySample& s) { return rad_to_deg(s.pose.phi); });
    py::array_t<std::int8_t> modes(static_cast<py::ssize_t>(tr.samples.size()));
    std::int8_t* m = modes.mutable_data();
    for (const auto& s : tr.samples) *m++ = static_cast<std::int8_t>(s.mode.number());
    d["mode"] = modes;
    d["q"] = joints(tr, &vam::TrajectorySample::q, true);
    d["alpha"] = joints(tr, &vam::TrajectorySample::alpha, true);
    d["delta"] = joints(tr, &vam::TrajectorySample::delta, true);
    d["theta"] = joints(tr, &vam::TrajectorySample::theta, true);
    // As the CSV's motor1..3: the parallelogram's absolute angle, under that drive only.
    if (settings.mechanism.geometry().drive == DriveModel::Parallelogram)
        d["motor"] = joints(tr, &vam::TrajectorySample::theta, true);
    if (tr.has_torques(timing)) d["torque"] = joints(tr, &vam::TrajectorySample::torque, false);
    d["velocity"] = platform_rates(tr, &vam::TrajectorySample::velocity);
    d["acceleration"] = platform_rates(tr, &vam::TrajectorySample::acceleration);
    return d;
}

py::dict plan(const py::object& start, const py::object& goal, const py::object& geometry, const py::object& scene,
              double time, long long iterations, long long seed, double switch_cost, const std::string& planner_name,
              const std::string& objective, int start_mode, int goal_mode, const std::string& index, double length,
              double min_inv_kappa, double max_psi, const py::object& trajectory, const std::string& schedule,
              const py::object& planner_params, const py::object& modes, double max_memory, const py::object& along) {
    if (schedule != "switches" && schedule != "time")
        throw_invalid("schedule", "must be 'switches' or 'time', got '" + schedule + "'");
    if (!along.is_none() && !start.is_none()) throw_invalid("along", "takes the place of start and goal");
    if (start.is_none() != goal.is_none()) {
        throw_invalid(start.is_none() ? "start" : "goal", "start and goal go together (neither: the demonstration query)");
    }
    planner::PlanRequest r;
    r.settings.mechanism = mechanism_from(geometry);
    r.settings.scene = scene_from(scene);
    r.settings.index = index_options_from(index, length);
    r.settings.thresholds = thresholds_from(min_inv_kappa, max_psi);
    if (!std::isfinite(switch_cost) || switch_cost < 0.0) {
        throw_invalid("switch_cost", "must be a finite number >= 0, got " + number_text(switch_cost));
    }
    r.settings.switch_cost = switch_cost;
    if (!std::isfinite(time) || !(time > 0.0)) {
        throw_invalid("time", "must be a positive number of seconds, got " + number_text(time));
    }
    r.time_limit_s = time;
    if (iterations < 0) {
        throw_invalid("iterations", "must be a non-negative whole number, got " + std::to_string(iterations));
    }
    r.iterations = static_cast<std::size_t>(iterations);
    if (seed < 1 || seed > 0xFFFFFFFFLL) {
        throw_invalid("seed", "must be 1 to 4294967295 (OMPL's generator cannot be seeded with 0), got " +
                                  std::to_string(seed));
    }
    r.seed = static_cast<std::uint32_t>(seed);
    if (!std::isfinite(max_memory) || !(max_memory >= vam::kMinMemoryBudgetMb)) {
        throw_invalid("max_memory", "must be a number of megabytes >= " + number_text(vam::kMinMemoryBudgetMb) +
                                        ", got " + number_text(max_memory));
    }
    r.max_memory_mb = max_memory;
    r.planner = planner::parse_planner(planner_name);
    r.objective = planner::parse_objective(objective);
    if (!planner_params.is_none()) {
        if (!py::isinstance<py::dict>(planner_params))
            throw_invalid("planner_params", "must be a dict of parameter names to values, got " + type_name(planner_params));
        for (const auto& item : py::reinterpret_borrow<py::dict>(planner_params)) {
            r.planner_params[py::str(item.first).cast<std::string>()] = py::str(item.second).cast<std::string>();
        }
    }
    if (!modes.is_none()) {
        ModeSet allowed;
        if (!py::isinstance<py::sequence>(modes) || py::isinstance<py::str>(modes))
            throw_invalid("modes", "must be a sequence of actuating modes 1-8, got " + type_name(modes));
        for (const py::handle& m : modes) {
            const int number = py::isinstance<py::int_>(m) ? m.cast<int>() : 0;
            if (number < 1 || number > 8) throw_invalid("modes", "holds " + py::repr(m).cast<std::string>() + ", not an actuating mode 1-8");
            allowed = allowed | ModeSet(static_cast<std::uint8_t>(1u << (number - 1)));
        }
        if (allowed.empty()) throw_invalid("modes", "names no actuating mode");
        r.settings.modes = allowed;
    }
    r.start_mode = mode_from(start_mode, "start_mode");
    r.goal_mode = mode_from(goal_mode, "goal_mode");
    std::vector<Pose> along_poses;
    if (!along.is_none()) {
        if (py::isinstance<py::str>(along) || !py::isinstance<py::sequence>(along))
            throw_invalid("along", "must be a sequence of (x, y, phi_deg) poses, got " + type_name(along));
        int k = 0;
        for (const py::handle p : along) along_poses.push_back(pose_from(p, "along[" + std::to_string(k++) + "]"));
        if (along_poses.size() < 2)
            throw_invalid("along", "needs at least two poses, got " + std::to_string(along_poses.size()));
        r.start = along_poses.front();
        r.goal = along_poses.back();
    } else if (start.is_none()) {
        const planner::PlanRequest demo = planner::demonstration_request();
        r.start = demo.start;
        r.goal = demo.goal;
    } else {
        r.start = pose_from(start, "start");
        r.goal = pose_from(goal, "goal");
    }
    std::optional<vam::TrajectoryOptions> timing;
    if (py::isinstance<py::dict>(trajectory)) timing = timing_from(py::reinterpret_borrow<py::dict>(trajectory));
    else if (py::isinstance<py::bool_>(trajectory) && trajectory.cast<bool>()) timing = timing_from(py::dict());
    else if (!py::isinstance<py::bool_>(trajectory) && !trajectory.is_none()) {
        throw_invalid("trajectory", "must be False, True or a dict of timing options, got " + type_name(trajectory));
    }
    // The payload's wrench loads every pose: static torques count in validity (docs/dynamics.md).
    if (timing && timing->payload) r.settings.static_wrench = *timing->payload;
    r.validate();  // names the planner and objective when unknown
    warn_ineffective(along, time, iterations, seed, planner_name, objective, max_memory, timing.has_value(),
                     schedule == "time");

    vam::PlanResult result;
    {
        py::gil_scoped_release release;
        const std::lock_guard<std::mutex> lock(plan_mutex);
        planner::set_log_level(planner::LogLevel::Error);  // as the CLI: OMPL's progress and per-call warnings would bury the output
        result = along_poses.empty() ? planner::plan(r) : planner::plan_along(r, along_poses);
    }
    std::optional<vam::TimeSchedule> by_time;
    if (schedule == "time" && result.status == vam::PlanStatus::Solved) {
        // The modes whose timed trajectory is shortest (docs/dynamics.md); counts and cost follow them.
        py::gil_scoped_release release;
        by_time = vam::reschedule_by_time(r.settings, timing.value_or(vam::TrajectoryOptions{}), r.start_mode, r.goal_mode,
                                          result);
    }
    py::dict d = to_python(vam::io::plan_document(result));
    // What the plan was made for, so that vam.trajectory(plan) times it on the same model.
    d["geometry"] = to_python(nlohmann::json::parse(r.settings.mechanism.geometry().to_json()));
    d["scene"] = r.settings.scene ? to_python(nlohmann::json::parse(r.settings.scene->to_json())) : py::none();
    py::dict model;
    model["index"] = index;
    model["length"] = length;
    model["min_inv_kappa"] = min_inv_kappa;
    model["max_psi"] = max_psi;
    d["settings"] = model;
    if (by_time) {
        py::dict sd;
        sd["criterion"] = "time";
        sd["duration_s"] = by_time->duration;
        sd["default_duration_s"] = by_time->given_duration;
        sd["runs_timed"] = by_time->runs_timed;
        d["schedule"] = sd;
    }
    if (timing && result.status == vam::PlanStatus::Solved) {
        d["trajectory"] = trajectory_dict(r.settings, result.path, *timing);
    }
    return d;
}

/// A plan dict's entry `key`, or None (a list of waypoints, or an older dict, has none).
py::object plan_entry(const py::object& plan_result, const char* key) {
    if (!py::isinstance<py::dict>(plan_result)) return py::none();
    const py::dict d = py::reinterpret_borrow<py::dict>(plan_result);
    return d.contains(key) ? py::reinterpret_borrow<py::object>(d[key]) : py::object(py::none());
}

py::dict trajectory(const py::object& plan_result, const py::object& geometry, const py::kwargs& options) {
    vam::PlanningSettings settings;
    // The geometry, scene and thresholds the plan carries are the model it is timed on;
    // one given here must be the same (a path planned for one mechanism is not valid
    // for another: the error says so rather than failing a validity check later).
    const py::object planned_geometry = plan_entry(plan_result, "geometry");
    settings.mechanism = mechanism_from(geometry.is_none() ? planned_geometry : geometry);
    if (!geometry.is_none() && !planned_geometry.is_none() &&
        mechanism_from(planned_geometry).geometry().to_json() != settings.mechanism.geometry().to_json()) {
        throw_invalid("geometry", "differs from the geometry the plan was made for (the plan's \"geometry\"); "
                                  "leave geometry=None to time the plan on its own");
    }
    const py::object planned_settings = plan_entry(plan_result, "settings");
    if (py::isinstance<py::dict>(planned_settings)) {
        const py::dict m = py::reinterpret_borrow<py::dict>(planned_settings);
        try {
            settings.index = index_options_from(m["index"].cast<std::string>(), m["length"].cast<double>());
            // The plan's own thresholds, warned about when it was made.
            settings.thresholds =
                thresholds_from(m["min_inv_kappa"].cast<double>(), m["max_psi"].cast<double>(), false);
        } catch (const py::error_already_set&) {
            throw_invalid("plan", "has a malformed \"settings\" (expected index, length, min_inv_kappa, max_psi)");
        } catch (const py::cast_error&) {
            throw_invalid("plan", "has a malformed \"settings\" (expected index, length, min_inv_kappa, max_psi)");
        }
    }
    // A dict from vam.plan records its model; a list of waypoints (or an older dict) does not.
    const bool records_model = !planned_geometry.is_none();
    settings.scene = scene_from(plan_entry(plan_result, "scene"));
    py::dict timing_options;
    for (const auto item : options) {
        // The scene the plan was made in: the smoothed curve must keep clear of it too.
        if (py::str(item.first).cast<std::string>() == "scene") {
            const std::shared_ptr<const Scene> given = scene_from(item.second);
            const bool differs = (given != nullptr) != (settings.scene != nullptr) ||
                                 (given && given->to_json() != settings.scene->to_json());
            if (records_model && differs)
                throw_invalid("scene", "differs from the scene the plan was made in (the plan's \"scene\"); "
                                       "leave scene out to time the plan in its own");
            settings.scene = given;
        } else {
            timing_options[item.first] = item.second;
        }
    }
    const vam::TrajectoryOptions timing = timing_from(timing_options);
    if (timing.payload) settings.static_wrench = *timing.payload;
    return trajectory_dict(settings, path_from(plan_result), timing);
}

}  // namespace

void bind_plan(py::module_& m) {
    m.def("plan", &plan, py::arg("start") = py::none(), py::arg("goal") = py::none(), py::kw_only(),
          py::arg("geometry") = py::none(), py::arg("scene") = py::none(), py::arg("time") = kDefaultTime,
          py::arg("iterations") = kDefaultIterations, py::arg("seed") = kDefaultSeed, py::arg("switch_cost") = 1.0,
          py::arg("planner") = kDefaultPlanner, py::arg("objective") = kDefaultObjective, py::arg("start_mode") = 0,
          py::arg("goal_mode") = 0, py::arg("index") = "J", py::arg("length") = 0.0,
          py::arg("min_inv_kappa") = 0.15, py::arg("max_psi") = 75.0, py::arg("trajectory") = false,
          py::arg("schedule") = "switches", py::arg("planner_params") = py::none(), py::arg("modes") = py::none(),
          py::arg("max_memory") = vam::kDefaultMemoryBudgetMb, py::arg("along") = py::none(),
          R"doc(Plan a motion from start to goal with actuating-mode switches (docs/conventions.md sections 5, 6).

start, goal: (x, y, phi_deg); both None plans the demonstration query of `vam plan`
    (see demonstration_query()), which needs a switch.
geometry: None (the paper's mechanism), a geometry file path or a dict in its form.
scene: None, a scene file path or a dict in its form (docs/conventions.md section 7); the geometry's
    joint limits apply too. Every motion is checked against them without tunnelling.
time: the planning budget in seconds, used when iterations is 0.
iterations: > 0 replaces the time budget (for vamrm: roadmap samples), so the
    result depends on the seed alone.
seed: OMPL's random seed (>= 1). switch_cost: cost of one switch (cost = length +
    switch_cost x switches). planner: "vamrm" (default) or an OMPL planner, as
    `vam plan --planner`. objective: "length" or "clearance".
planner_params: a dict of planner parameters (`vam plan --planner-help` lists them),
    e.g. {"connection_factor": 2}. modes: the actuating modes the path may use, e.g.
    [1] for a fixed-actuation mechanism (default: all eight).
start_mode, goal_mode: 1-8 to fix the mode at an end, 0 to leave it free.
max_memory: the planner's memory budget in MB, as `vam plan --max-memory` (default 160).
along: a sequence of (x, y, phi_deg) poses, as `vam plan --along`: the modes are
    scheduled along this given path instead of planning one (start and goal stay None).
index, length, min_inv_kappa, max_psi: the index and thresholds, as in indices().
trajectory: True (or a dict of vam.trajectory's options) also times the path and
    adds "trajectory" (see vam.trajectory()).
schedule: "switches" (fewest switches, then clutch changes) or "time": along the
    path's poses, the modes whose timed trajectory (with the trajectory's options, holds
    included) is shortest; then "schedule" holds criterion, duration_s and
    default_duration_s (the fewest-switch schedule's).

Returns a dict with the fields of `vam plan`'s plan.json: status ("solved" or
"no_path"), cost, length, switches, clutch_changes, planner, seed, switch_cost,
timings, min_inv_kappa and max_psi_deg with where they occur, and waypoints (a list
of {"x", "y", "phi_deg", "mode"}, start first, goal last; a switch is two waypoints
with the same pose); for planner="lattice", "lattice" (xy_resolution, phi_resolution_deg:
the spacing of the coarse-to-fine level that produced the path); and what the plan was made for: "geometry" (the geometry file's
form, defaults filled in), "scene" (None without one) and "settings" (index, length,
min_inv_kappa, max_psi), which vam.trajectory(plan) uses. No path within the budget is status "no_path" with a "reason",
not an exception. Every returned path passed the re-check of docs/conventions.md section 5.
Warns as `vam plan` does (docs/conventions.md section 6): vam.IneffectiveOptionWarning for
an argument given a value other than its default where it has no effect (planner, time,
iterations, seed, max_memory, objective with along; time beside iterations), and
vam.OptionWarning for a max_psi that looks like radians (pi/2 or less) or is below 5.
Raises ValueError for bad arguments and for a start or goal that is unreachable,
infeasible (the joint and its angle, or the bodies / obstacle and their distance) or
valid in no actuating mode (with the CLI's message), RuntimeError otherwise.
The GIL is released while planning; plans run one at a time.)doc");

    m.def("trajectory", &trajectory, py::arg("plan"), py::kw_only(), py::arg("geometry") = py::none(),
          R"doc(Time a planned path in the actuated joints (docs/conventions.md section 8): each same-mode run
smoothed by corner blends that stay valid in its mode, timed time-optimally, at rest
only at the start, the goal and through each switch (and at any fallback stop).

plan: a dict returned by vam.plan (status "solved") or its list of waypoints.
geometry: None: the plan's own "geometry" (the paper's for a list of waypoints); one
    given must be the plan's (ValueError otherwise).
scene: the scene the plan was made in (path or dict), so the curve keeps clear of it;
    left out: the plan's own "scene". The plan's "settings" (thresholds, index) apply.
Keyword options, as `vam plan --trajectory`'s flags: max_joint_velocity (deg/s,
default 45), max_joint_acceleration (deg/s^2, 90), max_joint_jerk (deg/s^3, 0 = no
limit), switch_duration (s, 0.5), rate (samples per second, 100) or dt (its inverse),
blend (None: as large as validity allows; 0: stop at every corner; D: within D of
each corner), payload ((fx, fy, mz) on the platform at P, or None).

Returns a dict with the fields of plan.json's "trajectory" (duration_s, samples,
limits, switch_events, stops, min_inv_kappa, max_psi_deg) and the samples as numpy arrays: t, x, y, phi_deg, mode,
and (n, 3) arrays q (the active mode's actuated joints), alpha, delta, theta in
degrees, unwrapped; motor (the parallelogram's absolute angle, the CSV's motor1..3)
under the parallelogram drive; torque with a payload (J^T w) or a dynamics object (the full inverse
dynamics, N m); velocity and acceleration (n, 3) of the platform: x, y in geometry units
per second (squared), phi in degrees.)doc");

    m.def(
        "demonstration_query",
        [] {
            const planner::PlanRequest d = planner::demonstration_request();
            return py::make_tuple(py::make_tuple(d.start.x, d.start.y, rad_to_deg(d.start.phi)),
                                  py::make_tuple(d.goal.x, d.goal.y, rad_to_deg(d.goal.phi)));
        },
        R"doc(The built-in demonstration query of `vam plan` as (start, goal), each
(x, y, phi_deg): the start is valid only in modes {4, 7}, the goal only in {3, 6},
so every path switches at least once.)doc");
}

}  // namespace vam::python
