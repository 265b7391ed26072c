// vam-duration-bench: the duration objective (docs/planner.md, "Plans chosen by duration")
// against the best of the length objective swept over switch costs 0.1, 1, 3 and 10 under
// both schedules, each timed here with time_parameterize, on a committed dynamic query set
// (benchmarks/queries/dynamic_queries.csv: table-top geometries with torque limits that
// bind) and on the committed kinematic queries (the paper's mechanism, no dynamics).
// Writes JSON: one record per query and a summary per set.
//
//   vam-duration-bench [--count N] [--iterations N] [--json FILE]
//                      [--reference-count N] [--anytime-count N]
// With --reference-count, the first N dynamic queries of each geometry are also compared
// with an independent time-optimal reference over lattice paths (duration_reference.hpp);
// with --anytime-count, the first N are also planned under wall-clock budgets of 1 s and
// 10 s (half of each the planners' time, the cap the whole): the first solution's time,
// and the duration reached within each.
//   vam-duration-bench --write-dynamic-set FILE   (derives the dynamic set: see below)

#include <algorithm>
#include <cmath>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "duration_reference.hpp"
#include "queries.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/duration.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/time_schedule.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace {

using namespace vam;
using Clock = std::chrono::steady_clock;
using planner::PlanRequest;
using planner::duration_choice;

// The dynamic set's geometries (examples/geometries/) and the timing that makes their
// torque limits bind.
const std::vector<std::string> kDynamicGeometries{"tabletop_upright.json", "tabletop_wall.json"};

TrajectoryOptions dynamic_timing() {
    TrajectoryOptions t;
    t.max_velocity_deg_s = 360.0;
    t.max_acceleration_deg_s2 = 3600.0;
    return t;
}

struct DynamicQuery {
    std::string id, geometry;
    Pose start, goal;
};

std::string geometry_path(const std::string& name) { return std::string(VAM_SOURCE_DIR) + "/examples/geometries/" + name; }

std::vector<DynamicQuery> read_dynamic(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    std::string line;
    std::getline(in, line);
    if (line != "id,geometry,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg")
        throw std::runtime_error(path + ": unexpected header");
    std::vector<DynamicQuery> out;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto f = bench::split_csv(line);
        if (f.size() != 8) throw std::runtime_error(path + ": malformed row: " + line);
        out.push_back({f[0], f[1], {std::stod(f[2]), std::stod(f[3]), deg_to_rad(std::stod(f[4]))},
                       {std::stod(f[5]), std::stod(f[6]), deg_to_rad(std::stod(f[7]))}});
    }
    return out;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// This thread's CPU time, s: less sensitive than the wall time to other work on the machine.
double thread_cpu_s() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// What else a query is measured for (the options of the same names).
struct Extras {
    bool reference = false;
    bool anytime = false;
    std::vector<double> budgets{1.0, 10.0};  ///< the wall-clock budgets, s (a key "1s" below 5 s, "10s" above)
    bool anytime_only = false;  ///< only the wall-clock budgets (no iteration-budget plan, no sweep)
    bench::DurationReferenceOptions reference_options;
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The duration plan of `d` under wall-clock budgets (1 s and 10 s unless told).
nlohmann::json anytime_record(const PlanRequest& d, const std::vector<double>& budgets) {
    // A time budget instead of iterations (not reproducible: a figure, not a test).
    nlohmann::json j = nlohmann::json::object();
    for (const double budget : budgets) {
        PlanRequest a = d;
        // `budget` of wall clock for the whole plan (a cap on the runs, the candidates'
        // timing and their rescheduling together), half of it the runs' planning time.
        a.iterations = 0;
        a.time_limit_s = 0.5 * budget;
        a.max_wall_time_s = budget;
        const double a_cpu0 = thread_cpu_s();
        const PlanResult p = planner::plan(a);
        const double a_cpu = thread_cpu_s() - a_cpu0;
        const std::string k = budget < 5.0 ? "1s" : "10s";
        if (p.status != PlanStatus::Solved) {
            j["unsolved_" + k] = p.reason;
            continue;
        }
        j["duration_" + k] = p.cost;
        j["wall_" + k] = p.planning_time_s;
        j["time_to_first_" + k] = p.time_to_first_s;
        j["cpu_" + k] = a_cpu;
        j["candidate_" + k] = duration_choice(p)->candidate;
        j["first_timed_" + k] = duration_choice(p)->first_timed_s;
        j["first_timed_cpu_" + k] = duration_choice(p)->first_timed_cpu_s;
        j["first_duration_" + k] = duration_choice(p)->first_duration_s;
        j["first_candidate_" + k] = duration_choice(p)->first_candidate;
    }
    if (j.contains("duration_1s") && j.contains("duration_10s"))
        j["ratio_1s_10s"] = j["duration_1s"].get<double>() / j["duration_10s"].get<double>();
    return j;
}

/// One query: the duration plan, the sweep, each timed.
nlohmann::json run_query(const std::string& id, const PlanningSettings& settings, const Pose& start,
                         const Pose& goal, const TrajectoryOptions& timing, std::size_t iterations,
                         std::uint32_t seed, const Extras& extras = {}) {
    PlanRequest r;
    r.start = start;
    r.goal = goal;
    r.settings = settings;
    r.iterations = iterations;
    r.seed = seed;
    nlohmann::json rec{{"id", id}};
    PlanRequest d = r;
    d.objective = planner::Objective::Duration;
    d.timing = timing;
    if (extras.anytime_only) {
        rec["anytime"] = anytime_record(d, extras.budgets);
        return rec;
    }
    const auto t0 = Clock::now();
    const double cpu0 = thread_cpu_s();
    PlanResult by_duration;
    try {
        by_duration = planner::plan(d);
    } catch (const Error& e) {
        if (e.kind() != Error::Kind::InvalidInput) throw;
        rec["skipped"] = e.what();
        return rec;
    }
    rec["duration_wall_s"] = seconds_since(t0);
    rec["duration_cpu_s"] = thread_cpu_s() - cpu0;
    if (by_duration.status != PlanStatus::Solved) {
        rec["skipped"] = "no path: " + by_duration.reason;
        return rec;
    }
    rec["duration_s"] = by_duration.cost;
    rec["switches"] = by_duration.switches;
    rec["length"] = by_duration.length;
    rec["candidate"] = duration_choice(by_duration)->candidate;
    rec["time_to_first_s"] = by_duration.time_to_first_s;
    rec["candidates"] = duration_choice(by_duration)->candidates;
    rec["timed"] = duration_choice(by_duration)->timed;
    rec["first_timed_s"] = duration_choice(by_duration)->first_timed_s;
    rec["first_timed_cpu_s"] = duration_choice(by_duration)->first_timed_cpu_s;
    {
        // What one exact timing of the returned path costs, one on the refinement's grid
        // twice as coarse, and the first plan's coarse timing (duration_first_timing)
        // with the duration it gives (the least CPU time of three: the machine is shared).
        TrajectoryOptions rough = timing;
        rough.grid_step = 2.0 * timing.grid_step;
        rec["coarse_duration_s"] = time_parameterize(settings, by_duration.path, planner::duration_first_timing(timing)).duration;
        for (const auto& [key, options] : {std::make_pair("exact_timing_cpu_s", timing), std::make_pair("rough_timing_cpu_s", rough),
                                           std::make_pair("coarse_timing_cpu_s", planner::duration_first_timing(timing))}) {
            double least = 1e300;
            for (int k = 0; k < 3; ++k) {
                const double c0 = thread_cpu_s();
                (void)time_parameterize(settings, by_duration.path, options);
                least = std::min(least, thread_cpu_s() - c0);
            }
            rec[key] = least;
        }
        rec["poses"] = by_duration.path.waypoints.size();
    }
    double best = 1e300;
    nlohmann::json sweep = nlohmann::json::array();
    const auto t1 = Clock::now();
    for (const double c : {0.1, 1.0, 3.0, 10.0}) {
        PlanRequest l = r;
        l.settings.switch_cost = c;
        PlanResult p = planner::plan(l);
        if (p.status != PlanStatus::Solved) continue;
        const double by_switches = time_parameterize(settings, p.path, timing).duration;
        double by_time = by_switches;
        try {
            reschedule_by_time(l.settings, timing, std::nullopt, std::nullopt, p);
            by_time = time_parameterize(settings, p.path, timing).duration;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
        }
        sweep.push_back({{"switch_cost", c}, {"schedule_switches_s", by_switches}, {"schedule_time_s", by_time}});
        best = std::min({best, by_switches, by_time});
    }
    rec["sweep_wall_s"] = seconds_since(t1);
    rec["sweep"] = sweep;
    rec["sweep_best_s"] = best;
    rec["ratio"] = by_duration.cost / best;
    if (extras.reference) {
        const bench::DurationReference ref =
            bench::duration_reference(settings, start, goal, timing, extras.reference_options);
        nlohmann::json j{{"nodes", ref.nodes},           {"sequences", ref.sequences}, {"pruned", ref.pruned},
                         {"runs_timed", ref.runs_timed}, {"complete", ref.complete},   {"seconds", ref.seconds}};
        if (std::isfinite(ref.duration)) {
            j["duration_s"] = ref.duration;
            j["switches"] = ref.path.switches();
            j["ratio"] = by_duration.cost / ref.duration;
        }
        rec["reference"] = j;
    }
    if (extras.anytime) rec["anytime"] = anytime_record(d, extras.budgets);
    return rec;
}

nlohmann::json summarize(const nlohmann::json& records) {
    std::vector<double> ratio, first, wall, cpu, ref_ratio, any_ratio, any_first, first_timed, first_timed_cpu, any_wall1;
    int ref_incomplete = 0;
    int estimate_wins = 0, skipped = 0, longer = 0;
    for (const auto& r : records) {
        if (!r.contains("ratio")) {
            ++skipped;
            continue;
        }
        ratio.push_back(r["ratio"].get<double>());
        first.push_back(r["time_to_first_s"].get<double>());
        wall.push_back(r["duration_wall_s"].get<double>());
        cpu.push_back(r["duration_cpu_s"].get<double>());
        if (r.contains("first_timed_s")) first_timed.push_back(r["first_timed_s"].get<double>());
        if (r.contains("first_timed_cpu_s")) first_timed_cpu.push_back(r["first_timed_cpu_s"].get<double>());
        if (r.contains("reference") && r["reference"].contains("ratio")) {
            ref_ratio.push_back(r["reference"]["ratio"].get<double>());
            ref_incomplete += r["reference"]["complete"].get<bool>() ? 0 : 1;
        }
        if (r.contains("anytime")) {
            const auto& a = r["anytime"];
            if (a.contains("ratio_1s_10s")) any_ratio.push_back(a["ratio_1s_10s"].get<double>());
            if (a.contains("wall_1s")) any_wall1.push_back(a["wall_1s"].get<double>());
            for (const char* k : {"time_to_first_1s", "time_to_first_10s"})
                if (a.contains(k)) any_first.push_back(a[k].get<double>());
        }
        if (r["ratio"].get<double>() > 1.0) ++longer;
        if (r["candidate"].get<std::string>().rfind("duration estimate", 0) == 0) ++estimate_wins;
    }
    const auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
    const auto min_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); };
    nlohmann::json out = {{"queries", ratio.size()},
            {"skipped", skipped},
            {"longer_than_sweep", longer},
            {"median_ratio", median(ratio)},
            {"min_ratio", ratio.empty() ? 0.0 : *std::min_element(ratio.begin(), ratio.end())},
            {"max_ratio", ratio.empty() ? 0.0 : *std::max_element(ratio.begin(), ratio.end())},
            {"estimate_search_wins", estimate_wins},
            {"median_time_to_first_s", median(first)},
            {"max_time_to_first_s", first.empty() ? 0.0 : *std::max_element(first.begin(), first.end())},
            {"median_first_timed_s", median(first_timed)},
            {"max_first_timed_s", first_timed.empty() ? 0.0 : *std::max_element(first_timed.begin(), first_timed.end())},
            {"median_first_timed_cpu_s", median(first_timed_cpu)},
            {"max_first_timed_cpu_s", first_timed_cpu.empty() ? 0.0 : *std::max_element(first_timed_cpu.begin(), first_timed_cpu.end())},
            {"median_wall_s", median(wall)},
            {"median_cpu_s", median(cpu)},
            {"total_cpu_s", [&] { double t = 0.0; for (double c : cpu) t += c; return t; }()}};
    if (!ref_ratio.empty())
        out["reference"] = {{"queries", ref_ratio.size()}, {"incomplete", ref_incomplete},
                            {"median_ratio", median(ref_ratio)}, {"min_ratio", min_of(ref_ratio)},
                            {"max_ratio", max_of(ref_ratio)}};
    if (!any_first.empty())
        out["anytime"] = {{"queries", any_ratio.size()}, {"median_ratio_1s_10s", median(any_ratio)},
                          {"min_ratio_1s_10s", min_of(any_ratio)}, {"max_ratio_1s_10s", max_of(any_ratio)},
                          {"median_time_to_first_s", median(any_first)}, {"max_time_to_first_s", max_of(any_first)},
                          {"max_wall_1s", max_of(any_wall1)}};
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The duration objective against the length objective's switch-cost sweep"};
    std::string queries = std::string(VAM_SOURCE_QUERIES_DIR) + "/queries.csv";
    std::string dynamic = std::string(VAM_SOURCE_QUERIES_DIR) + "/dynamic_queries.csv";
    std::string json_out, write_dynamic;
    std::size_t iterations = 1000;
    int count = 12;
    std::uint32_t seed = 1;
    std::string sets = "dynamic,kinematic";
    int reference_count = 0, anytime_count = 0;
    bench::DurationReferenceOptions reference_options;
    app.add_option("--queries", queries, "Kinematic query set (queries.csv)")->capture_default_str();
    app.add_option("--dynamic-queries", dynamic, "Dynamic query set")->capture_default_str();
    app.add_option("--count", count, "Queries per set and geometry (0: all)")->capture_default_str();
    app.add_option("--iterations", iterations, "Planner iterations of every run")->capture_default_str();
    app.add_option("--seed", seed, "Seed of every run")->capture_default_str();
    app.add_option("--sets", sets, "dynamic, kinematic or both")->capture_default_str();
    app.add_option("--reference-count", reference_count,
                   "Dynamic queries per geometry also compared with the lattice reference")
        ->capture_default_str();
    app.add_option("--reference-grid", reference_options.grid_xy, "The reference lattice's x-y nodes per side")
        ->capture_default_str();
    app.add_option("--reference-phi", reference_options.grid_phi, "The reference lattice's orientations")
        ->capture_default_str();
    app.add_option("--reference-via", reference_options.max_via, "The reference paths' intermediate nodes, at most")
        ->capture_default_str();
    app.add_option("--reference-time", reference_options.time_limit_s, "The reference search's time limit per query, s")
        ->capture_default_str();
    app.add_option("--anytime-count", anytime_count,
                   "Dynamic queries per geometry also planned with 1 s and 10 s budgets")
        ->capture_default_str();
    bool anytime_only = false;
    std::vector<double> budgets{1.0, 10.0};
    app.add_option("--anytime-budgets", budgets, "The wall-clock budgets of --anytime-count, s (at most one below 5 s and one above)")
        ->capture_default_str();
    app.add_flag("--anytime-only", anytime_only,
                 "Only the 1 s and 10 s budgets of the --anytime-count queries (no iteration-budget plan, no sweep)");
    app.add_option("--json", json_out, "Write the JSON here (default: stdout)");
    app.add_option("--write-dynamic-set", write_dynamic,
                   "Derive the dynamic set and write it: for each dynamic geometry, the demonstration query and "
                   "the committed queries whose ends are valid under its torque limit");
    CLI11_PARSE(app, argc, argv);
    try {
        planner::set_log_level(planner::LogLevel::None);
        const std::vector<bench::Query> kinematic = bench::read_queries(queries);
        if (!write_dynamic.empty()) {
            std::ofstream out(write_dynamic);
            out << "id,geometry,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg\n";
            for (const std::string& g : kDynamicGeometries) {
                PlanningSettings s;
                s.mechanism = Mechanism(Geometry::load(geometry_path(g)));
                const ModeEvaluator ev = s.planning_evaluator();
                std::vector<std::pair<std::string, std::pair<Pose, Pose>>> list;
                const PlanRequest demo = planner::demonstration_request();
                list.push_back({"demo", {demo.start, demo.goal}});
                for (const bench::Query& q : kinematic) list.push_back({q.id, {q.start, q.goal}});
                for (const auto& [id, ends] : list) {
                    if (ev.valid_modes(ends.first).empty() || ev.valid_modes(ends.second).empty()) continue;
                    out << id << "," << g << "," << bench::fmt(ends.first.x) << "," << bench::fmt(ends.first.y) << ","
                        << bench::fmt(rad_to_deg(ends.first.phi)) << "," << bench::fmt(ends.second.x) << ","
                        << bench::fmt(ends.second.y) << "," << bench::fmt(rad_to_deg(ends.second.phi)) << "\n";
                }
            }
            return 0;
        }
        nlohmann::json doc{{"iterations", iterations}, {"seed", seed}, {"count", count}, {"sets", nlohmann::json::object()}};
        if (sets.find("dynamic") != std::string::npos) {
            nlohmann::json records = nlohmann::json::array();
            const std::vector<DynamicQuery> list = read_dynamic(dynamic);
            for (const std::string& g : kDynamicGeometries) {
                PlanningSettings s;
                s.mechanism = Mechanism(Geometry::load(geometry_path(g)));
                int n = 0;
                for (const DynamicQuery& q : list) {
                    if (q.geometry != g || (count > 0 && n >= count)) continue;
                    Extras extras;
                    extras.reference = n < reference_count;
                    extras.anytime = n < anytime_count;
                    extras.anytime_only = anytime_only;
                    extras.budgets = budgets;
                    if (anytime_only && !extras.anytime) continue;
                    extras.reference_options = reference_options;
                    ++n;
                    nlohmann::json rec =
                        run_query(q.id, s, q.start, q.goal, dynamic_timing(), iterations, seed, extras);
                    rec["geometry"] = g;
                    std::cerr << g << " " << rec.dump() << "\n";
                    records.push_back(rec);
                }
            }
            doc["sets"]["dynamic"] = {{"timing", {{"max_joint_velocity", 360}, {"max_joint_acceleration", 3600}}},
                                      {"summary", summarize(records)},
                                      {"records", records}};
        }
        if (sets.find("kinematic") != std::string::npos) {
            nlohmann::json records = nlohmann::json::array();
            int n = 0;
            for (const bench::Query& q : kinematic) {
                if (count > 0 && n >= count) break;
                ++n;
                nlohmann::json rec = run_query(q.id, PlanningSettings{}, q.start, q.goal, TrajectoryOptions{},
                                               iterations, seed);
                std::cerr << "kinematic " << rec.dump() << "\n";
                records.push_back(rec);
            }
            doc["sets"]["kinematic"] = {{"timing", "defaults"}, {"summary", summarize(records)}, {"records", records}};
        }
        if (json_out.empty()) std::cout << doc.dump(2) << "\n";
        else std::ofstream(json_out) << doc.dump(2) << "\n";
    } catch (const std::exception& e) {
        std::cerr << "vam-duration-bench: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
