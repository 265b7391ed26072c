// vam-roadmap-bench: a prepared roadmap on the committed query set (benchmarks/queries/):
// per scene of the set (none, and each scene of the scene queries) a roadmap is built,
// saved and loaded back (build time, file size, save and load times), then every query
// of that scene is planned from the loaded roadmap (wall and CPU time, cost against the
// committed lattice optimum). Writes a markdown table to stdout and, with --json, a JSON
// summary. Each scene's roadmap is also repaired for one more obstacle and timed against
// a rebuild (stderr, JSON). Exit status 1 when a query failed or a path failed the
// re-check; timings never fail it.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "clock.hpp"
#include "queries.hpp"
#include "query_files.hpp"
#include "vam/io/files.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace {

using namespace vam;
using bench::Clock;
using bench::since;
using bench::thread_cpu_s;

/// The q-quantile of `v` (nearest rank); 0 for an empty list.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vam-roadmap-bench: a prepared roadmap on the committed query set (BENCHMARKS.md)"};
    std::string queries_path, optima_path, scene_queries_path, scene_optima_path, json_path,
        file = "vam-roadmap-bench.bin";
    long long samples = 20000;
    std::uint32_t seed = 1;
    int repeats = 5, loads = 3, neighbours = planner::RoadmapBuildOptions{}.neighbours;
    bool scenes = true, keep = false, repair = true;
    std::vector<double> repair_disc{3.5, 2.0, 0.1};
    int repair_layer = -1;
    app.add_option("--queries", queries_path, "query set (CSV; default: the committed queries.csv)");
    app.add_option("--optima", optima_path, "lattice optima (CSV; default: the committed lattice_optima.csv)");
    app.add_option("--scene-queries", scene_queries_path,
                   "scene query set (CSV; default: the committed scene_queries.csv)");
    app.add_option("--scene-optima", scene_optima_path,
                   "their lattice optima (CSV; default: the committed scene_lattice_optima.csv)");
    app.add_flag("!--no-scenes", scenes, "skip the scene queries (and their roadmaps)");
    app.add_option("--samples", samples, "poses drawn to build each roadmap")->check(CLI::PositiveNumber);
    app.add_option("--neighbours", neighbours, "nearest poses each pose is joined to")->check(CLI::Range(1, 1000));
    app.add_option("--seed", seed, "seed of the roadmap's poses")->check(CLI::PositiveNumber);
    app.add_option("--repeats", repeats, "times each query is planned (the median time is kept)")
        ->check(CLI::PositiveNumber);
    app.add_option("--loads", loads, "times each file is loaded (the median time is kept)")->check(CLI::PositiveNumber);
    app.add_option("--file", file, "where the roadmap is saved and loaded from (removed afterwards)");
    app.add_flag("--keep", keep, "keep the file of the last roadmap");
    app.add_flag("!--no-repair", repair,
                 "skip repairing each scene's roadmap for one more obstacle (timed against a rebuild, on stderr)");
    app.add_option("--repair-disc", repair_disc, "x,y,radius of the obstacle the repair adds")
        ->delimiter(',')
        ->expected(3);
    app.add_option("--repair-layer", repair_layer, "the layer of that obstacle (-1: every layer; the platform's: 2)");
    app.add_option("--json", json_path, "JSON summary file");
    CLI11_PARSE(app, argc, argv);

    if (!bench::default_query_files({{&queries_path, "queries.csv"}, {&optima_path, "lattice_optima.csv"},
                                     {&scene_queries_path, "scene_queries.csv"},
                                     {&scene_optima_path, "scene_lattice_optima.csv"}},
                                    scenes, "vam-roadmap-bench"))
        return 3;
    std::vector<bench::Query> queries;
    std::map<std::string, bench::LatticeOptimum> optima;
    try {
        queries = bench::read_queries(queries_path);
        optima = bench::read_optima(optima_path);
        if (scenes) {
            for (bench::Query& q : bench::read_queries(scene_queries_path)) queries.push_back(std::move(q));
            for (auto& [id, o] : bench::read_optima(scene_optima_path)) optima[id] = o;
        }
    } catch (const std::exception& e) {
        std::cerr << "vam-roadmap-bench: " << e.what() << '\n';
        return 3;
    }
    // The scenes in order of first use; "" (no scene) first.
    std::vector<std::pair<std::string, std::string>> scene_list;  // name, file
    for (const bench::Query& q : queries) {
        if (std::none_of(scene_list.begin(), scene_list.end(), [&](const auto& s) { return s.first == q.scene; }))
            scene_list.emplace_back(q.scene, q.scene_path);
    }

    std::printf("| scene | samples | poses | nodes | motion edges | build (s) | file (MB) | save (ms) | load (ms) | load CPU (ms) | "
                "queries solved | query median (ms) | p99 (ms) | max (ms) | CPU median (ms) | CPU max (ms) | "
                "cost / lattice simplified (median, max) |\n"
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    int failed = 0;
    nlohmann::json roadmaps = nlohmann::json::array(), runs = nlohmann::json::array(),
                   repairs = nlohmann::json::array();
    std::vector<double> all_times, all_cpu, all_ratios;
    for (const auto& [scene, scene_path] : scene_list) {
        PlanningSettings settings;
        if (!scene_path.empty()) settings.scene = std::make_shared<const Scene>(Scene::load(scene_path));
        planner::RoadmapBuildOptions options;
        options.samples = static_cast<std::size_t>(samples);
        options.seed = seed;
        options.neighbours = neighbours;
        Clock::time_point t0 = Clock::now();
        const planner::PreparedRoadmap built = planner::PreparedRoadmap::build(settings, options);
        const double build_s = since(t0);
        t0 = Clock::now();
        vam::io::write_file_atomically(file, built.to_bytes());
        const double save_s = since(t0);
        const auto bytes = std::filesystem::file_size(file);
        std::vector<double> load_times, load_cpu;
        std::optional<planner::PreparedRoadmap> loaded;
        for (int i = 0; i < loads; ++i) {
            loaded.reset();
            t0 = Clock::now();
            const double c0 = thread_cpu_s();
            loaded.emplace(planner::PreparedRoadmap::load(file));
            load_cpu.push_back(thread_cpu_s() - c0);
            load_times.push_back(since(t0));
        }
        const double load_s = quantile(load_times, 0.5), load_cpu_s = quantile(load_cpu, 0.5);
        if (!keep) std::filesystem::remove(file);
        const planner::PreparedRoadmap& roadmap = *loaded;

        const ModeEvaluator exact = settings.exact_evaluator();
        std::vector<double> times, cpu, ratios;
        int solved = 0, count = 0;
        for (const bench::Query& q : queries) {
            if (q.scene != scene) continue;
            ++count;
            planner::PlanQuery rq;
            rq.start = q.start;
            rq.goal = q.goal;
            std::vector<double> t, c;
            PlanResult r;
            for (int i = 0; i < repeats; ++i) {
                const Clock::time_point q0 = Clock::now();
                const double c0 = thread_cpu_s();
                r = roadmap.plan(rq);
                c.push_back(thread_cpu_s() - c0);
                t.push_back(since(q0));
            }
            const double time_s = quantile(t, 0.5), cpu_s = quantile(c, 0.5);
            times.push_back(time_s);
            cpu.push_back(cpu_s);
            const bool ok = r.status == PlanStatus::Solved && verify_path(exact, r.path, 0.0, q.start, q.goal).ok;
            if (!ok) ++failed;
            if (r.status == PlanStatus::Solved) ++solved;
            const auto o = optima.find(q.id);
            const double ratio = o != optima.end() && ok ? r.cost / o->second.simplified_cost : 0.0;
            if (ratio > 0.0) ratios.push_back(ratio);
            runs.push_back({{"query", q.id}, {"class", q.cls}, {"scene", scene}, {"solved", r.status == PlanStatus::Solved},
                            {"time_s", time_s}, {"cpu_s", cpu_s}, {"cost", r.cost}, {"switches", r.switches},
                            {"cost_ratio", ratio}});
        }
        all_times.insert(all_times.end(), times.begin(), times.end());
        all_cpu.insert(all_cpu.end(), cpu.begin(), cpu.end());
        all_ratios.insert(all_ratios.end(), ratios.begin(), ratios.end());
        const planner::RoadmapStats& s = roadmap.stats();
        char line[640];
        std::snprintf(line, sizeof line,
                      "| %s | %zu | %zu | %zu | %zu | %.2f | %.2f | %.1f | %.1f | %.1f | %d / %d | %.2f | %.2f | %.2f | %.2f | "
                      "%.2f | %.3f, %.3f |\n",
                      scene.empty() ? "none" : scene.c_str(), s.samples, s.poses, s.nodes, s.motion_edges, build_s,
                      static_cast<double>(bytes) / 1e6, save_s * 1e3, load_s * 1e3, load_cpu_s * 1e3, solved, count,
                      quantile(times, 0.5) * 1e3, quantile(times, 0.99) * 1e3, quantile(times, 1.0) * 1e3,
                      quantile(cpu, 0.5) * 1e3, quantile(cpu, 1.0) * 1e3, quantile(ratios, 0.5), quantile(ratios, 1.0));
        std::fputs(line, stdout);
        std::fflush(stdout);
        if (repair && !scene_path.empty() && settings.scene) {
            // One obstacle more (a disc, --repair-disc): the roadmap repaired for it against
            // one built for it from nothing.
            PlanningSettings changed = settings;
            Scene more = *settings.scene;
            Obstacle disc;
            disc.shape = Obstacle::Shape::Circle;
            disc.center = Vec2(repair_disc[0], repair_disc[1]);
            disc.radius = repair_disc[2];
            if (repair_layer >= 0) disc.layers = std::vector<int>{repair_layer};
            more.obstacles.push_back(disc);
            changed.scene = std::make_shared<const Scene>(more);
            planner::RoadmapRepair report;
            t0 = Clock::now();
            const planner::PreparedRoadmap fixed = roadmap.repaired(changed, &report);
            const double repair_s = since(t0);
            t0 = Clock::now();
            const planner::PreparedRoadmap rebuilt = planner::PreparedRoadmap::build(changed, options);
            const double rebuild_s = since(t0);
            // Every plan of the repaired roadmap must pass the new scene's exact re-check.
            const ModeEvaluator new_exact = changed.exact_evaluator(), new_planning = changed.planning_evaluator();
            int fixed_solved = 0, rebuilt_solved = 0, usable = 0;
            for (const bench::Query& q : queries) {
                if (q.scene != scene || new_planning.valid_modes(q.start).empty() ||
                    new_planning.valid_modes(q.goal).empty())
                    continue;
                ++usable;
                planner::PlanQuery rq;
                rq.start = q.start;
                rq.goal = q.goal;
                const PlanResult a = fixed.plan(rq), b = rebuilt.plan(rq);
                if (a.status == PlanStatus::Solved) {
                    ++fixed_solved;
                    if (!verify_path(new_exact, a.path, 0.0, q.start, q.goal).ok) ++failed;
                }
                if (b.status == PlanStatus::Solved) ++rebuilt_solved;
            }
            std::fprintf(stderr,
                         "repair of the %s roadmap for one more obstacle: %.3f s (re-checked %zu of %zu poses, %zu "
                         "motions; dropped %zu poses, %zu pose-mode motions); rebuild %.2f s (%.1f %%); queries "
                         "solved %d (repaired) and %d (rebuilt) of %d\n",
                         scene.c_str(), repair_s, report.poses_checked, s.poses, report.edges_checked,
                         report.poses_dropped, report.motion_edges_dropped, rebuild_s, 100.0 * repair_s / rebuild_s,
                         fixed_solved, rebuilt_solved, usable);
            repairs.push_back({{"scene", scene}, {"repair_s", repair_s}, {"rebuild_s", rebuild_s},
                               {"poses_checked", report.poses_checked}, {"edges_checked", report.edges_checked},
                               {"poses_dropped", report.poses_dropped},
                               {"motion_edges_dropped", report.motion_edges_dropped}, {"solved_repaired", fixed_solved},
                               {"solved_rebuilt", rebuilt_solved}, {"queries", usable}});
        }
        roadmaps.push_back({{"scene", scene}, {"samples", s.samples}, {"poses", s.poses}, {"nodes", s.nodes},
                            {"motion_edges", s.motion_edges}, {"switch_edges", s.switch_edges}, {"build_s", build_s},
                            {"file_bytes", bytes}, {"save_s", save_s}, {"load_s", load_s}, {"load_cpu_s", load_cpu_s}, {"solved", solved},
                            {"queries", count}});
    }
    if (scene_list.size() > 1) {
        std::printf("| all | | | | | | | | | | | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f, %.3f |\n",
                    quantile(all_times, 0.5) * 1e3, quantile(all_times, 0.99) * 1e3, quantile(all_times, 1.0) * 1e3,
                    quantile(all_cpu, 0.5) * 1e3, quantile(all_cpu, 1.0) * 1e3, quantile(all_ratios, 0.5),
                    quantile(all_ratios, 1.0));
    }
    if (!json_path.empty()) {
        const nlohmann::json j = {{"samples", samples}, {"seed", seed}, {"repeats", repeats}, {"roadmaps", roadmaps},
                                  {"failed", failed}, {"runs", runs}, {"repairs", repairs}};
        std::ofstream(json_path) << j.dump(2) << '\n';
    }
    return failed > 0 ? 1 : 0;
}
