// vam-trajectory-bench: on the committed queries, the duration of the rest-to-rest
// trajectory (a stop at every corner: --blend 0) against the smoothed one (corner blends as
// large as validity allows), and the time each takes to compute; the same on an `--along`
// zig-zag with --blend 0.1 and with free blends. Writes JSON (one record per path and
// summaries). Corners are counted after dropping collinear points and micro-motions
// (smooth_path.hpp), so the rest-to-rest figure stops only at real corners.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "queries.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace {

using namespace vam;
using Clock = std::chrono::steady_clock;

struct Timed {
    vam::Trajectory trajectory;
    double compute_s = 0.0;
};

// The best of `repeats` runs (the machine is shared; the minimum is the least disturbed).
Timed time_it(const vam::PlanningSettings& settings, const vam::ModePath& path,
              const vam::TrajectoryOptions& options, int repeats) {
    Timed best;
    best.compute_s = 1e300;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        vam::Trajectory tr = vam::time_parameterize(settings, path, options);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        if (s < best.compute_s) best = Timed{std::move(tr), s};
    }
    return best;
}

nlohmann::json compare(const std::string& id, const vam::PlanningSettings& settings, const vam::ModePath& path,
                       vam::TrajectoryOptions smooth, int repeats) {
    vam::TrajectoryOptions stop = smooth;
    stop.blend = 0.0;
    const Timed a = time_it(settings, path, stop, repeats);
    const Timed b = time_it(settings, path, smooth, repeats);
    return {{"id", id},
            {"waypoints", path.waypoints.size()},
            {"switches", path.switches()},
            {"rest_to_rest_s", a.trajectory.duration},
            {"smoothed_s", b.trajectory.duration},
            {"ratio", b.trajectory.duration / a.trajectory.duration},
            {"corner_stops_rest_to_rest", a.trajectory.stops.size()},
            {"stops_smoothed", b.trajectory.stops.size()},
            {"blends", b.trajectory.blends},
            {"shrunk_blends", b.trajectory.shrunk_blends},
            {"compute_rest_to_rest_ms", 1e3 * a.compute_s},
            {"compute_smoothed_ms", 1e3 * b.compute_s},
            {"min_inv_kappa", b.trajectory.min_inv_kappa},
            {"max_psi_deg", b.trajectory.max_psi_deg}};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json summary(const nlohmann::json& rows) {
    if (rows.empty()) return {{"paths", 0}};
    std::vector<double> ratio, ta, tb;
    for (const auto& r : rows) {
        ratio.push_back(r["ratio"]);
        ta.push_back(r["compute_rest_to_rest_ms"]);
        tb.push_back(r["compute_smoothed_ms"]);
    }
    return {{"paths", rows.size()},
            {"median_ratio", median(ratio)},
            {"worst_ratio", *std::max_element(ratio.begin(), ratio.end())},
            {"best_ratio", *std::min_element(ratio.begin(), ratio.end())},
            {"median_compute_rest_to_rest_ms", median(ta)},
            {"median_compute_smoothed_ms", median(tb)},
            {"max_compute_smoothed_ms", *std::max_element(tb.begin(), tb.end())}};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Rest-to-rest against smoothed trajectories on the committed queries"};
    std::string queries = "benchmarks/queries/queries.csv", out;
    int iterations = 300, repeats = 3;
    double jerk = 0.0;
    app.add_option("--queries", queries, "Query set (CSV)")->capture_default_str();
    app.add_option("--iterations", iterations, "vamrm roadmap samples per query (seed 1)")->capture_default_str();
    app.add_option("--repeats", repeats, "Runs per timing; the fastest is reported")->capture_default_str();
    app.add_option("--max-joint-jerk", jerk, "Also apply this jerk limit (deg/s^3) to both")->capture_default_str();
    app.add_option("--json", out, "Write the JSON here instead of stdout");
    CLI11_PARSE(app, argc, argv);
    vam::planner::set_log_level(vam::planner::LogLevel::Warn);

    vam::TrajectoryOptions options;
    options.max_jerk_deg_s3 = jerk;
    nlohmann::json rows = nlohmann::json::array();
    for (const bench::Query& q : bench::read_queries(queries)) {
        planner::PlanRequest r;
        r.start = q.start;
        r.goal = q.goal;
        r.iterations = static_cast<std::size_t>(iterations);
        r.seed = 1;
        const vam::PlanResult plan = planner::plan(r);
        if (plan.status != vam::PlanStatus::Solved) {
            std::cerr << q.id << ": no path\n";
            continue;
        }
        rows.push_back(compare(q.id, r.settings, plan.path, options, repeats));
        std::cerr << q.id << " ratio " << rows.back()["ratio"] << "\n";
    }

    nlohmann::json with_corners = nlohmann::json::array();
    for (const auto& row : rows)
        if (row["corner_stops_rest_to_rest"].get<int>() > 0) with_corners.push_back(row);

    // The zig-zag of tests/cli/test_cli_trajectory.cpp, scheduled like `vam plan --along`,
    // and a longer one with 11 corners.
    nlohmann::json along = nlohmann::json::array();
    for (const int corners : {4, 11}) {
        std::vector<Pose> poses;
        const double step = 2.0 / (corners + 1);
        for (int k = 0; k <= corners + 1; ++k)
            poses.push_back(Pose{4.0 + step * k, k % 2 ? 3.1 : 2.7, deg_to_rad(10.0 + k)});
        planner::PlanRequest r;
        r.set_along(poses);
        const vam::PlanResult plan = planner::plan(r);
        vam::TrajectoryOptions o = options;
        o.blend = 0.1;  // vam plan --along's default
        along.push_back(compare("zigzag_" + std::to_string(corners) + "_blend_0.1", r.settings, plan.path, o, repeats));
        o.blend.reset();  // as large as validity and the segments allow
        along.push_back(compare("zigzag_" + std::to_string(corners) + "_blend_free", r.settings, plan.path, o, repeats));
    }

    const nlohmann::json doc = {{"settings",
                                 {{"queries", queries},
                                  {"iterations", iterations},
                                  {"seed", 1},
                                  {"repeats", repeats},
                                  {"max_velocity_deg_s", options.max_velocity_deg_s},
                                  {"max_acceleration_deg_s2", options.max_acceleration_deg_s2},
                                  {"max_jerk_deg_s3", jerk},
                                  {"switch_duration_s", options.switch_duration_s},
                                  {"build", VAM_BUILD_TYPE}}},
                                {"queries", rows},
                                {"queries_summary", summary(rows)},
                                {"queries_with_corners_summary", summary(with_corners)},
                                {"along", along}};
    if (out.empty()) {
        std::cout << doc.dump(2) << "\n";
    } else {
        std::ofstream(out) << doc.dump(2) << "\n";
    }
    return 0;
}
