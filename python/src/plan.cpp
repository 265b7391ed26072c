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
#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"
#include "vam/requests/plan.hpp"

namespace vam::python {
namespace {

// plan() seeds OMPL's process-wide generator: one plan at a time per process.
std::mutex plan_mutex;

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

/// The timing options a trajectory dict or vam.trajectory's keywords may hold.
const char* const kTimingKeys[] = {"max_joint_velocity", "max_joint_acceleration", "max_joint_jerk", "switch_duration",
                                   "rate", "dt", "blend", "payload"};

/// Sets the timing options of `options` (a trajectory dict or keywords) on `values`;
/// any other key is invalid input naming it.
void set_timing_options(requests::OptionValues& values, const py::dict& options) {
    for (const auto item : options) {
        const std::string key = py::str(item.first).cast<std::string>();
        bool known = false;
        for (const char* k : kTimingKeys) known = known || key == k;
        if (!known) {
            throw_invalid(key, "unknown trajectory option (expected max_joint_velocity, max_joint_acceleration, "
                               "max_joint_jerk, switch_duration, rate, dt, blend, payload)");
        }
        if (item.second.is_none()) continue;  // None: the default
        values.set(key, json_value(item.second, key));
    }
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
py::dict trajectory_dict(const vam::PlanningSettings& settings, const vam::Trajectory& tr, const nlohmann::json& summary) {
    py::dict d = to_python(summary);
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
    if (tr.has_torques()) d["torque"] = joints(tr, &vam::TrajectorySample::torque, false);
    d["velocity"] = platform_rates(tr, &vam::TrajectorySample::velocity);
    d["acceleration"] = platform_rates(tr, &vam::TrajectorySample::acceleration);
    return d;
}

/// The request layer's warnings, as Python warnings of their kind.
void warn_all(const std::vector<requests::OptionWarning>& warnings) {
    for (const requests::OptionWarning& w : warnings)
        warn({w.text}, w.ineffective ? WarningKind::IneffectiveOption : WarningKind::Option);
}

py::dict plan(const py::object& start, const py::object& goal, const py::kwargs& kwargs) {
    requests::OptionValues values("plan", requests::Spelling::Python, false, true);
    if (!start.is_none()) values.set("start", json_value(start, "start"));
    if (!goal.is_none()) values.set("goal", json_value(goal, "goal"));
    for (const auto item : kwargs) {
        const std::string key = py::str(item.first).cast<std::string>();
        if (key == "trajectory") {
            // True, or a dict of timing options: the path is timed.
            const py::handle t = item.second;
            if (py::isinstance<py::dict>(t)) {
                set_timing_options(values, py::reinterpret_borrow<py::dict>(t));
                values.set("trajectory", "");
            } else if (py::isinstance<py::bool_>(t)) {
                if (t.cast<bool>()) values.set("trajectory", "");
            } else if (!t.is_none()) {
                throw_invalid("trajectory", "must be False, True or a dict of timing options, got " + type_name(t));
            }
            continue;
        }
        if (item.second.is_none()) continue;  // None: the default
        values.set_by_name(key, json_value(item.second, key), requests::kPython);
    }
    requests::PlanContext context;
    context.front_end = requests::kPython;
    const requests::PlanJob job = [&] {
        try {
            return requests::read_plan_job(values, context);
        } catch (const Error& e) {  // an input file that cannot be read is invalid input here
            if (e.kind() == Error::Kind::Io) throw Error(Error::Kind::InvalidInput, e.field(), e.reason());
            throw;
        }
    }();
    warn_all(job.warnings);

    std::optional<requests::PlanOutcome> outcome;
    {
        py::gil_scoped_release release;
        const std::lock_guard<std::mutex> lock(plan_mutex);
        planner::set_log_level(planner::LogLevel::Error);  // as the CLI: OMPL's progress and per-call warnings would bury the output
        outcome = requests::run_plan_job(job);
    }
    const vam::PlanningSettings& settings = job.request.settings;
    py::dict d = to_python(outcome->document);
    // The trajectory's arrays beside its summary.
    if (outcome->trajectory) d["trajectory"] = trajectory_dict(settings, *outcome->trajectory, outcome->document["trajectory"]);
    // What the plan was made for, so that vam.trajectory(plan) times it on the same model.
    d["geometry"] = to_python(nlohmann::json::parse(settings.mechanism.geometry().to_json()));
    d["scene"] = settings.scene ? to_python(nlohmann::json::parse(settings.scene->to_json())) : py::none();
    py::dict model;
    model["index"] = values.text("index");
    model["length"] = values.real_if_given("length").value_or(0.0);
    model["min_inv_kappa"] = values.real("min_inv_kappa");
    model["max_psi"] = values.real("max_psi");
    d["settings"] = model;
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
    requests::OptionValues values("plan", requests::Spelling::Python, false, true);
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
    set_timing_options(values, timing_options);
    const vam::TrajectoryOptions timing = requests::read_timing(values, false, &settings.mechanism.geometry());
    settings.payload_wrench = values.triple("payload");
    const vam::ModePath path = path_from(plan_result);
    vam::Trajectory tr;
    {
        py::gil_scoped_release release;
        tr = vam::time_parameterize(settings, path, timing);
    }
    return trajectory_dict(settings, tr, vam::io::trajectory_summary(tr, timing));
}

/// The keyword arguments of vam.plan, from the option table: name, default, bounds, help.
std::string option_help() {
    std::string text = "\n\nKeyword arguments (the option table; each is checked as `vam plan` checks its flag):\n";
    for (const requests::OptionSpec* o : requests::options_of("plan", requests::kPython)) {
        if (o->key == "start" || o->key == "goal") continue;
        const std::string bounds = requests::bounds_text(*o);
        text += "    " + o->key + (o->default_text.empty() ? "" : "=" + o->default_text) +
                (bounds.empty() ? "" : " " + bounds) + ": " + o->help + "\n";
    }
    return text;
}

/// vam.options(): the option table, one dict an option.
py::list option_table(const std::string& command) {
    py::list out;
    for (const requests::OptionSpec& o : requests::option_table()) {
        if (!command.empty() && !o.in(command)) continue;
        out.append(to_python(requests::option_document(o)));
    }
    return out;
}

}  // namespace

void bind_plan(py::module_& m) {
    m.def("options", &option_table, py::arg("command") = "plan",
          R"doc(The option table (docs/conventions.md section 6): one dict per option of `command`
("plan", "build", "workspace", "design", ...; "" for every option) with its key (the
keyword argument and JSON key), flag (the command-line spelling), type, unit, min, max
(None: unbounded), min_exclusive, zero_ok, default (as text; None: none), help, why (the
bounds' reason), commands, front_ends ("cli", "python", "server") and only_some (why a
front end lacks it). vam plan, vam.plan and POST /api/plan all read their options by it.)doc");
    static const std::string plan_doc = std::string(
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
    `vam plan --planner`. objective: "length" (default), "clearance" or "duration"
    (the plan whose timed trajectory, under the trajectory options, is fastest; its
    cost is that duration in seconds).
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
The GIL is released while planning; plans run one at a time.)doc") + option_help();
    m.def("plan", &plan, py::arg("start") = py::none(), py::arg("goal") = py::none(), plan_doc.c_str());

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
limit), each one number for the three joints or three (a tuple, list or numpy array, one
per joint; the geometry's actuator_limits are the defaults), switch_duration (s, 0.5),
rate (samples per second, 100) or dt (its inverse),
blend (None: as large as validity allows; 0: stop at every corner; D: within D of
each corner), payload ((fx, fy, mz) on the platform at P, or None).

Returns a dict with the fields of plan.json's "trajectory" (duration_s, samples,
limits, switch_events, stops, min_inv_kappa, max_psi_deg) and the samples as numpy arrays
(vam.to_json(result) or json.dumps(result, default=vam.json_default) writes them as lists): t, x, y, phi_deg, mode,
and (n, 3) arrays q (the active mode's actuated joints), alpha, delta, theta in
degrees, unwrapped; motor (the parallelogram's absolute angle, the CSV's motor1..3)
under the parallelogram drive; torque with a payload (J^T w) or a dynamics object (the full inverse
dynamics, N m); velocity and acceleration (n, 3) of the platform: x, y in geometry units
per second (squared), phi in degrees.)doc");

    // Results hold numpy arrays (trajectories, indices): json.dumps needs a default for them.
    m.def(
        "json_default",
        [](const py::object& value) -> py::object {
            if (py::hasattr(value, "tolist")) return value.attr("tolist")();
            throw py::type_error("Object of type " + std::string(py::str(py::type::of(value).attr("__name__"))) +
                                 " is not JSON serializable");
        },
        py::arg("value"),
        R"doc(json.dumps's `default` for the module's results: numpy arrays and scalars as lists and
numbers. json.dumps(vam.plan(..., trajectory=True), default=vam.json_default).)doc");
    m.def(
        "to_json",
        [](const py::object& value, const py::kwargs& kwargs) -> py::object {
            py::dict options;
            for (const auto& item : kwargs) options[item.first] = item.second;
            options["default"] = py::module_::import("vam").attr("json_default");
            return py::module_::import("json").attr("dumps")(value, **options);
        },
        py::arg("value"),
        R"doc(JSON text of a result of the module, numpy arrays included (as lists): json.dumps with
default=vam.json_default; keyword arguments (indent, sort_keys, ...) go to json.dumps.)doc");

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
