// vam-jerk-reference: the library's jerk-limited timing of smoothed curves against an
// independent reference (jerk_reference.hpp: a direct transcription of the time-optimal
// problem solved by SLSQP). The curves: every curve between rests of the demonstration
// query (planned under an iteration budget) without a scene and with
// examples/scenes/pegs.json, smoothed (blends as large as validity allows) and rest to
// rest (--blend 0), and the 4-corner zig-zag of vam-trajectory-bench with --blend 0.1.
// Writes one JSON record per curve and jerk limit, and a summary; with --check R, exits 1
// when any library duration exceeds R times the reference's.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "jerk_reference.hpp"
#include "vam/collision/scene.hpp"
#include "vam/planner/planner.hpp"
#include "vam/trajectory/curve_validator.hpp"
#include "vam/trajectory/time_curve.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace {

using namespace vam;
using Clock = std::chrono::steady_clock;

struct Curve {
    std::string id;
    PlanningSettings settings;
    SmoothCurve curve;
    int blends = 0;
};

// The curves between rests of `path`'s same-mode runs, smoothed by `blend` (as
// time_parameterize smooths them, before its choice between blends and stops).
void add_curves(const std::string& id, const PlanningSettings& settings, const ModePath& path,
                const std::optional<double>& blend, std::vector<Curve>& out) {
    const CurveValidator validator = make_curve_validator(settings);
    const auto& w = path.waypoints;
    std::vector<Pose> run{w[0].pose};
    int index = 0;
    auto close = [&](ActuatingMode mode) {
        const SmoothRun r = smooth_run(validator, run, mode, blend);
        for (const SmoothCurve& c : r.curves) {
            const auto& p = c.pieces();
            const int blends = static_cast<int>(std::count_if(p.begin(), p.end(), [](const auto& x) { return x.blend; }));
            out.push_back({id + "/" + std::to_string(index++), settings, c, blends});
        }
    };
    for (std::size_t i = 1; i < w.size(); ++i) {
        if (w[i].mode == w[i - 1].mode) {
            run.push_back(w[i].pose);
            continue;
        }
        close(w[i - 1].mode);
        run.assign(1, w[i].pose);
    }
    close(w.back().mode);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Jerk-limited timing of smoothed curves against an independent reference"};
    std::vector<double> jerks{500.0, 5000.0};
    std::vector<int> segments{40, 80, 160};
    std::string out, scene = std::string(VAM_SOURCE_DIR) + "/examples/scenes/pegs.json";
    int iterations = 3000, plain_iterations = 1000, seed = 1, intervals = 20000;
    std::string only;
    double check = 0.0;
    bool quick = false;
    app.add_option("--max-joint-jerk", jerks, "Jerk limits (deg/s^3), each a run")->capture_default_str();
    app.add_option("--segments", segments, "The reference's levels (segments, each a multiple of the last)")
        ->capture_default_str();
    app.add_option("--intervals", intervals, "The reference's table of q', q'', q''' (steps along s)")
        ->capture_default_str();
    app.add_option("--iterations", iterations, "vamrm roadmap samples of the demonstration query with the scene")
        ->capture_default_str();
    app.add_option("--plain-iterations", plain_iterations, "... and without a scene")->capture_default_str();
    app.add_option("--only", only, "Only the curves whose id contains this");
    app.add_option("--seed", seed, "Its seed")->capture_default_str();
    app.add_option("--scene", scene, "The scene of the second demonstration plan")->capture_default_str();
    app.add_option("--check", check, "Exit 1 when a library duration exceeds this times the reference's");
    app.add_flag("--quick", quick, "Only the smoothed demonstration curves without a scene and the zig-zag");
    app.add_option("--json", out, "Write the JSON here instead of stdout");
    CLI11_PARSE(app, argc, argv);
    planner::set_log_level(planner::LogLevel::Warn);

    std::vector<Curve> curves;
    for (const bool with_scene : {false, true}) {
        if (with_scene && quick) continue;
        planner::PlanRequest r = planner::demonstration_request();
        if (with_scene) r.settings.scene = std::make_shared<const Scene>(Scene::load(scene));
        r.iterations = static_cast<std::size_t>(with_scene ? iterations : plain_iterations);
        r.seed = static_cast<unsigned>(seed);
        const PlanResult plan = planner::plan(r);
        if (plan.status != PlanStatus::Solved) {
            std::cerr << "demonstration query: no path\n";
            return 2;
        }
        const std::string id = with_scene ? "demo_pegs" : "demo";
        add_curves(id + "_smoothed", r.settings, plan.path, std::nullopt, curves);
        if (!quick) add_curves(id + "_rest_to_rest", r.settings, plan.path, 0.0, curves);
    }
    {
        std::vector<Pose> poses;
        const int corners = 4;
        const double step = 2.0 / (corners + 1);
        for (int k = 0; k <= corners + 1; ++k) poses.push_back(Pose{4.0 + step * k, k % 2 ? 3.1 : 2.7, deg_to_rad(10.0 + k)});
        planner::PlanRequest r;
        r.set_along(poses);
        const PlanResult plan = planner::plan(r);
        add_curves("zigzag_4_blend_0.1", r.settings, plan.path, 0.1, curves);
    }

    nlohmann::json rows = nlohmann::json::array();
    double worst = 0.0, sum_library = 0.0, sum_reference = 0.0;
    int over = 0;
    for (const double jerk : jerks) {
        TrajectoryOptions o;
        o.set_jerk_limit(jerk);
        for (const Curve& c : curves) {
            if (!only.empty() && c.id.find(only) == std::string::npos) continue;
            const auto t0 = Clock::now();
            const double library = time_curve(c.settings, c.curve, o).duration();
            const double library_s = std::chrono::duration<double>(Clock::now() - t0).count();
            const bench::JointDerivatives path(c.settings.mechanism, c.curve, intervals);
            bench::JerkReferenceLimits limits;
            const auto v = o.velocity_limits_deg_s(), a = o.acceleration_limits_deg_s2(), j = o.jerk_limits_deg_s3();
            for (int i = 0; i < 3; ++i) {
                limits.velocity[i] = deg_to_rad(v[i]);
                limits.acceleration[i] = deg_to_rad(a[i]);
                limits.jerk[i] = deg_to_rad(j[i]);
            }
            const auto t1 = Clock::now();
            const bench::JerkReference ref = bench::jerk_reference(path, limits, segments);
            const double reference_s = std::chrono::duration<double>(Clock::now() - t1).count();
            nlohmann::json levels = nlohmann::json::array();
            for (const auto& l : ref.levels)
                levels.push_back({{"segments", l.segments},
                                  {"duration_s", l.duration},
                                  {"worst_ratio", l.worst_ratio},
                                  {"evaluations", l.evaluations},
                                  {"result", l.result}});
            const double reference = ref.levels.empty() ? ref.start_duration : ref.levels.back().duration;
            const double ratio = library / reference;
            worst = std::max(worst, ratio);
            sum_library += library;
            sum_reference += reference;
            if (check > 0.0 && ratio > check) ++over;
            rows.push_back({{"id", c.id},
                            {"max_jerk_deg_s3", jerk},
                            {"blends", c.blends},
                            {"length", c.curve.length()},
                            {"library_s", library},
                            {"reference_s", reference},
                            {"reference_feasible_s", ref.feasible_duration()},
                            {"start_s", ref.start_duration},
                            {"septic_start", ref.septic_start},
                            {"ratio", ratio},
                            {"levels", levels},
                            {"compute_library_ms", 1e3 * library_s},
                            {"compute_reference_ms", 1e3 * reference_s}});
            std::cerr << c.id << " J " << jerk << ": library " << library << " s, reference " << reference
                      << " s (feasible " << ref.feasible_duration() << "), ratio " << ratio << "\n";
        }
    }
    const nlohmann::json doc = {{"settings",
                                 {{"iterations", iterations},
                                  {"plain_iterations", plain_iterations},
                                  {"seed", seed},
                                  {"segments", segments},
                                  {"intervals", intervals},
                                  {"build", VAM_BUILD_TYPE}}},
                                {"curves", rows},
                                {"worst_ratio", worst},
                                {"total_ratio", sum_reference > 0.0 ? sum_library / sum_reference : 0.0}};
    if (out.empty()) {
        std::cout << doc.dump(2) << "\n";
    } else {
        std::ofstream(out) << doc.dump(2) << "\n";
    }
    return over > 0 ? 1 : 0;
}
