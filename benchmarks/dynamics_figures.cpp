// vam-dynamics-figures: what the torques say about planned paths, on the committed queries
// with the table-top geometry (examples/geometries/tabletop.json) standing upright under
// gravity with a payload (docs/dynamics.md, "Figures on the committed queries"):
//   (a) the torque-limited timing of each planned path: its duration and compute time;
//   (b) the same path timed by the joint limits alone (no torque limit): how often and by
//       how much its inverse-dynamics torques exceed the limit;
//   (c) `--schedule time` (schedule_by_time) against the default schedule;
//   (d) the peak torque of the best single mode (the plan restricted to one mode, all
//       eight tried) against the VAM's, on the queries some single mode solves.
// Every plan uses a fixed seed and iteration budget, so the figures (not the compute
// times) are reproducible. Prints one JSON object per line: a "settings" record, one
// "query" record per query, and a final "summary" record.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "clock.hpp"
#include "queries.hpp"
#include "query_files.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace {

using namespace vam;
using bench::Clock;
using Json = nlohmann::json;
using bench::thread_cpu_s;

using bench::since;

double median(std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double max_of(const std::vector<double>& v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(v.begin(), v.end());
}

// max_i |tau_i| / limit_i over the samples of a trajectory.
double peak_ratio(const Trajectory& t, const std::array<double, 3>& limit) {
    double r = 0.0;
    for (const TrajectorySample& s : t.samples)
        for (int i = 0; i < 3; ++i) r = std::max(r, std::abs(s.torque[i]) / limit[i]);
    return r;
}

double peak_abs(const Trajectory& t) { return std::max({t.peak_torque[0], t.peak_torque[1], t.peak_torque[2]}); }

// The largest static torque max_i |J^T grad V| over the trajectory's sample poses, each in its mode.
double peak_static(const DynamicsModel& model, const Trajectory& t) {
    DynamicsData data;
    double peak = 0.0;
    for (const TrajectorySample& s : t.samples) {
        const ModeTorques tau = static_torques(model, data, s.pose, s.mode, Eigen::Vector3d::Zero());
        if (tau.valid()) peak = std::max(peak, tau.torque.cwiseAbs().maxCoeff());
    }
    return peak;
}

struct Timed {
    Trajectory trajectory;
    double compute_s = 0.0;      ///< wall clock, the fastest run
    double compute_cpu_s = 0.0;  ///< thread CPU time, the fastest run
};

// The fastest of `repeats` runs (the machine is shared).
Timed time_it(const PlanningSettings& settings, const ModePath& path, const TrajectoryOptions& options, int repeats) {
    Timed best;
    best.compute_s = std::numeric_limits<double>::infinity();
    double best_cpu = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        const double c0 = thread_cpu_s();
        Trajectory tr = time_parameterize(settings, path, options);
        const double s = since(t0);
        best_cpu = std::min(best_cpu, thread_cpu_s() - c0);
        if (s < best.compute_s) best = Timed{std::move(tr), s, 0.0};
    }
    best.compute_cpu_s = best_cpu;
    return best;
}

std::string mode_numbers(const ModePath& path) {
    std::string out;
    int last = 0;
    for (const Waypoint& w : path.waypoints) {
        if (w.mode.number() == last) continue;
        last = w.mode.number();
        out += (out.empty() ? "" : " ") + std::to_string(last);
    }
    return out;
}

void emit(const Json& j) { std::cout << j.dump() << "\n" << std::flush; }

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Torque figures of planned paths on the committed queries (table-top VAM under gravity)"};
    std::string queries, geometry_path = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop.json";
    int iterations = 300, repeats = 3, count = 0;
    std::uint32_t seed = 1;
    double gravity = 9.81, payload_mass = 0.5, switch_spacing = 0.0;
    bool single_modes = true, schedule = true;
    TrajectoryOptions options;
    app.add_option("--queries", queries, "Query set (CSV); default: the committed queries.csv");
    app.add_option("--geometry", geometry_path, "Geometry with a dynamics object and max_torque")->capture_default_str();
    app.add_option("--gravity", gravity, "Gravity along -y, m/s^2 (the mechanism stands upright)")->capture_default_str();
    app.add_option("--payload-mass", payload_mass, "Mass of the payload on the platform, kg (at the geometry's offset)")
        ->capture_default_str();
    app.add_option("--iterations", iterations, "vamrm roadmap samples per plan")->capture_default_str();
    app.add_option("--seed", seed, "Planner seed")->capture_default_str();
    app.add_option("--count", count, "Only the first N queries (0: all)")->capture_default_str();
    app.add_option("--repeats", repeats, "Runs per timed trajectory; the fastest compute time is reported")
        ->capture_default_str();
    app.add_option("--max-joint-velocity", options.max_velocity_deg_s, "deg/s")->capture_default_str();
    app.add_option("--max-joint-acceleration", options.max_acceleration_deg_s2, "deg/s^2")->capture_default_str();
    app.add_option("--switch-duration", options.switch_duration_s, "s")->capture_default_str();
    app.add_flag("!--no-single-modes", single_modes, "Skip (d), the eight single-mode plans per query");
    app.add_flag("!--no-schedule", schedule, "Skip (c), the time schedule");
    app.add_option("--switch-spacing", switch_spacing,
                   "(c): also consider switches between the path's poses, every this much of the path metric "
                   "(0: at its poses only)")
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    planner::set_log_level(planner::LogLevel::Error);

    try {
        if (queries.empty()) {
            std::string error;
            queries = bench::default_query_file("queries.csv", error);
            if (queries.empty()) throw std::runtime_error(error);
        }
        if (!(iterations > 0) || !(repeats > 0) || count < 0)
            throw std::runtime_error("--iterations and --repeats must be positive, --count >= 0");
        options.validate();

        // The table-top VAM stood upright: gravity along -y, and the payload's mass.
        Geometry g = Geometry::load(geometry_path);
        if (!g.dynamics || !g.dynamics->max_torque)
            throw std::runtime_error(geometry_path + ": needs a dynamics object with max_torque");
        g.dynamics->gravity = Eigen::Vector2d(0.0, -gravity);
        g.dynamics->payload.mass = payload_mass;
        const std::array<double, 3> limit = *g.dynamics->max_torque;
        PlanningSettings settings;
        settings.mechanism = Mechanism(g);  // validates
        // Today's kinematic-only timing: the same bodies (so the same torques are
        // computed), no torque limit.
        Geometry free_g = g;
        free_g.dynamics->max_torque.reset();
        PlanningSettings kinematic = settings;
        kinematic.mechanism = Mechanism(free_g);
        const DynamicsModel model(settings.mechanism);

        emit({{"record", "settings"},
              {"queries", queries},
              {"geometry", geometry_path},
              {"gravity_m_s2", {0.0, -gravity}},
              {"payload_mass_kg", payload_mass},
              {"max_torque_nm", limit},
              {"iterations", iterations},
              {"seed", seed},
              {"count", count},
              {"repeats", repeats},
              {"max_velocity_deg_s", options.max_velocity_deg_s},
              {"max_acceleration_deg_s2", options.max_acceleration_deg_s2},
              {"switch_duration_s", options.switch_duration_s},
              {"switch_spacing", switch_spacing},
              {"build", VAM_BUILD_TYPE}});

        std::vector<double> compute_cpu_ms, slowdown, single_duration_ratio, compute_ms, kin_compute_ms, duration_s, kin_ratio, gains, single_ratio;
        int schedule_errors = 0, untimed = 0, untimed_internal = 0, untimed_single = 0, planned = 0, skipped = 0, skipped_torque = 0, no_path = 0, exceeding = 0, single_solvable = 0, vam_lower = 0;
        std::vector<bench::Query> list = bench::read_queries(queries);
        if (count > 0 && static_cast<std::size_t>(count) < list.size()) list.resize(static_cast<std::size_t>(count));
        const auto run_start = Clock::now();
        for (const bench::Query& q : list) {
            Json row = {{"record", "query"}, {"id", q.id}, {"class", q.cls}};
            planner::PlanRequest r;
            r.start = q.start;
            r.goal = q.goal;
            r.iterations = static_cast<std::size_t>(iterations);
            r.seed = seed;
            r.settings = settings;
            PlanResult plan;
            try {
                plan = planner::plan(r);
            } catch (const Error& e) {
                // Under gravity a start or goal may hold its pose in no mode within the limit.
                if (e.kind() != Error::Kind::InvalidInput) throw;
                // Whether the torque limit is the cause: the same query without it.
                const bool by_torque = planner::describe_endpoint_problem("start", q.start, std::nullopt, kinematic).empty() &&
                                       planner::describe_endpoint_problem("goal", q.goal, std::nullopt, kinematic).empty();
                row["skipped"] = by_torque ? "static torque" : "indices";
                row["reason"] = std::string(e.what()).substr(0, 160);
                ++(by_torque ? skipped_torque : skipped);
                emit(row);
                continue;
            }
            if (plan.status != PlanStatus::Solved) {
                row["no_path"] = plan.reason;
                ++no_path;
                emit(row);
                continue;
            }
            ++planned;
            row["modes"] = mode_numbers(plan.path);
            row["switches"] = plan.switches;

            Timed free;  // the kinematic-only timing of (b), used again by (d)
            double limited_duration = 0.0;
            try {
                // (a) torque-limited timing.
                const Timed limited = time_it(settings, plan.path, options, repeats);
                row["duration_s"] = limited.trajectory.duration;
                limited_duration = limited.trajectory.duration;
                row["compute_ms"] = 1e3 * limited.compute_s;
                row["compute_cpu_ms"] = 1e3 * limited.compute_cpu_s;
                compute_cpu_ms.push_back(1e3 * limited.compute_cpu_s);
                row["peak_torque_nm"] = limited.trajectory.peak_torque;
                compute_ms.push_back(1e3 * limited.compute_s);
                duration_s.push_back(limited.trajectory.duration);

                // (b) the kinematic-only timing of the same path, judged by the same torques.
                free = time_it(kinematic, plan.path, options, repeats);
                row["kinematic_compute_ms"] = 1e3 * free.compute_s;
                kin_compute_ms.push_back(1e3 * free.compute_s);
                const double ratio = peak_ratio(free.trajectory, limit);
                row["kinematic_duration_s"] = free.trajectory.duration;
                slowdown.push_back(limited.trajectory.duration / free.trajectory.duration);
                row["kinematic_peak_ratio"] = ratio;
                kin_ratio.push_back(ratio);
                if (ratio > 1.0) ++exceeding;

            } catch (const Error& e) {
                // A planned path the torque-limited timing refuses (invalid input: not
                // slow-feasible) or whose output fails its own check (internal): counted.
                row["timing_error"] = std::string(e.kind() == Error::Kind::Internal ? "internal: " : "") +
                                      std::string(e.what()).substr(0, 200);
                ++(e.kind() == Error::Kind::Internal ? untimed_internal : untimed);
                emit(row);
                continue;
            }

            // (c) the time schedule against the default one.
            if (schedule) {
                try {
                    const auto t0 = Clock::now();
                    const TimeSchedule ts =
                        schedule_by_time(settings, plan.path, options, std::nullopt, std::nullopt, switch_spacing);
                    row["schedule_ms"] = 1e3 * since(t0);
                    row["default_schedule_s"] = ts.given_duration;
                    row["time_schedule_s"] = ts.duration;
                    row["time_schedule_modes"] = mode_numbers(ts.path);
                    row["runs_timed"] = ts.runs_timed;
                    row["candidate_poses"] = ts.candidate_poses;
                    gains.push_back(1.0 - ts.duration / ts.given_duration);
                } catch (const Error& e) {  // a run whose timing fails its own output check
                    row["schedule_error"] = std::string(e.kind() == Error::Kind::Internal ? "internal: " : "") +
                                            std::string(e.what()).substr(0, 200);
                    ++schedule_errors;
                }
            }

            // (d) the best single mode's effort against the VAM's. Each is timed by the
            // joint limits alone (kinematic), so the peak torque is what the motion asks of
            // the motors; the peak static torque is what holding the path against gravity does.
            if (single_modes) {
                Json modes = Json::object();
                std::optional<double> best_peak, best_static, best_duration;
                int best_mode = 0;
                for (const ActuatingMode& m : all_actuating_modes()) {
                    planner::PlanRequest one = r;
                    one.settings.modes = ModeSet(static_cast<std::uint8_t>(1u << (m.number() - 1)));
                    PlanResult p;
                    try {
                        p = planner::plan(one);
                    } catch (const Error& e) {
                        if (e.kind() != Error::Kind::InvalidInput) throw;
                        continue;  // the start or goal is not valid in this mode
                    }
                    if (p.status != PlanStatus::Solved) continue;
                    PlanningSettings kin_one = kinematic;
                    kin_one.modes = one.settings.modes;
                    const Trajectory t = time_parameterize(kin_one, p.path, options);
                    const double peak = peak_abs(t), stat = peak_static(model, t);
                    Json entry = {{"peak_torque_nm", peak}, {"peak_static_nm", stat}};
                    try {
                        const double d = time_parameterize(one.settings, p.path, options).duration;
                        entry["duration_s"] = d;
                        if (!best_duration || d < *best_duration) best_duration = d;
                    } catch (const Error& e) {
                        entry["timing_error"] = std::string(e.kind() == Error::Kind::Internal ? "internal: " : "") +
                                                std::string(e.what()).substr(0, 200);
                        ++untimed_single;
                    }
                    modes[std::to_string(m.number())] = entry;
                    if (!best_peak || peak < *best_peak) {
                        best_peak = peak;
                        best_mode = m.number();
                    }
                    if (!best_static || stat < *best_static) best_static = stat;
                }
                row["single_modes"] = modes;
                if (best_peak) {
                    ++single_solvable;
                    const double vam_peak = peak_abs(free.trajectory);
                    row["vam_peak_torque_nm"] = vam_peak;
                    row["vam_peak_static_nm"] = peak_static(model, free.trajectory);
                    row["best_single_mode"] = best_mode;
                    row["best_single_peak_torque_nm"] = *best_peak;
                    row["best_single_peak_static_nm"] = *best_static;
                    single_ratio.push_back(vam_peak / *best_peak);
                    if (best_duration) {  // the torque-limited durations, VAM against the fastest single mode
                        row["best_single_duration_s"] = *best_duration;
                        single_duration_ratio.push_back(limited_duration / *best_duration);
                    }
                    if (vam_peak < *best_peak) ++vam_lower;
                }
            }
            emit(row);
        }

        Json summary = {{"record", "summary"},
                        {"queries", list.size()},
                        {"planned", planned},
                        {"skipped_endpoint_indices", skipped},
                        {"skipped_endpoint_static_torque", skipped_torque},
                        {"no_path", no_path},
                        {"torque_timing_refused", untimed},
                        {"torque_timing_internal_error", untimed_internal},
                        {"single_mode_torque_timing_refused", untimed_single},
                        {"torque_limited_compute_ms_median", median(compute_ms)},
                        {"torque_limited_compute_ms_max", max_of(compute_ms)},
                        {"torque_limited_compute_cpu_ms_median", median(compute_cpu_ms)},
                        {"torque_limited_compute_cpu_ms_max", max_of(compute_cpu_ms)},
                        {"kinematic_compute_ms_median", median(kin_compute_ms)},
                        {"torque_limited_over_kinematic_duration_median", median(slowdown)},
                        {"torque_limited_over_kinematic_duration_max", max_of(slowdown)},
                        {"torque_limited_duration_s_median", median(duration_s)},
                        {"kinematic_exceeding", exceeding},
                        {"kinematic_peak_ratio_median", median(kin_ratio)},
                        {"kinematic_peak_ratio_max", max_of(kin_ratio)},
                        {"wall_s", since(run_start)}};
        if (schedule) {
            summary["time_schedule_gain_median"] = median(gains);
            summary["time_schedule_gain_best"] = max_of(gains);
            summary["time_schedule_errors"] = schedule_errors;
            summary["time_schedule_improved"] = std::count_if(gains.begin(), gains.end(), [](double x) { return x > 1e-9; });
        }
        if (single_modes) {
            summary["single_mode_solvable"] = single_solvable;
            summary["vam_over_best_single_peak_median"] = median(single_ratio);
            summary["vam_over_best_single_peak_min"] = single_ratio.empty() ? Json(nullptr) : Json(*std::min_element(single_ratio.begin(), single_ratio.end()));
            summary["vam_over_best_single_peak_max"] = max_of(single_ratio);
            summary["vam_lower_than_best_single"] = vam_lower;
            summary["vam_over_fastest_single_duration_median"] = median(single_duration_ratio);
            summary["vam_over_fastest_single_duration_min"] =
                single_duration_ratio.empty() ? Json(nullptr)
                                              : Json(*std::min_element(single_duration_ratio.begin(), single_duration_ratio.end()));
        }
        emit(summary);
    } catch (const std::exception& e) {
        std::cerr << "vam-dynamics-figures: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
