// vam-roadmap-bench: a prepared roadmap on the committed query set (benchmarks/queries/):
// build time and size, save and load time, then every query planned from the loaded
// roadmap (time, cost against the committed lattice optimum). Writes a markdown table to
// stdout and, with --json, a JSON summary. Exit status 1 when a query failed or a path
// failed the re-check; timings never fail it.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "queries.hpp"
#include "query_files.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace {

using namespace vam;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The q-quantile of `v` (nearest rank); 0 for an empty list.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vam-roadmap-bench: a prepared roadmap on the committed query set (BENCHMARKS.md)"};
    std::string queries_path, optima_path, json_path, file = "vam-roadmap-bench.bin";
    long long samples = 20000;
    std::uint32_t seed = 1;
    int repeats = 5;
    app.add_option("--queries", queries_path, "query set (CSV; default: the committed queries.csv)");
    app.add_option("--optima", optima_path, "lattice optima (CSV; default: the committed lattice_optima.csv)");
    app.add_option("--samples", samples, "poses drawn to build the roadmap")->check(CLI::PositiveNumber);
    app.add_option("--seed", seed, "seed of the roadmap's poses")->check(CLI::PositiveNumber);
    app.add_option("--repeats", repeats, "times each query is planned (the median time is kept)")
        ->check(CLI::PositiveNumber);
    app.add_option("--file", file, "where the roadmap is saved and loaded from (removed afterwards)");
    app.add_option("--json", json_path, "JSON summary file");
    CLI11_PARSE(app, argc, argv);

    for (auto [path, name] : {std::pair<std::string*, const char*>{&queries_path, "queries.csv"},
                              std::pair<std::string*, const char*>{&optima_path, "lattice_optima.csv"}}) {
        if (!path->empty()) continue;
        std::string error;
        *path = bench::default_query_file(name, error);
        if (path->empty()) {
            std::cerr << "vam-roadmap-bench: " << error << '\n';
            return 3;
        }
    }
    std::vector<bench::Query> queries;
    std::map<std::string, bench::LatticeOptimum> optima;
    try {
        queries = bench::read_queries(queries_path);
        optima = bench::read_optima(optima_path);
    } catch (const std::exception& e) {
        std::cerr << "vam-roadmap-bench: " << e.what() << '\n';
        return 3;
    }

    const PlanningSettings settings;
    planner::RoadmapBuildOptions options;
    options.samples = static_cast<std::size_t>(samples);
    options.seed = seed;
    Clock::time_point t0 = Clock::now();
    const planner::PreparedRoadmap built = planner::PreparedRoadmap::build(settings, options);
    const double build_s = since(t0);
    t0 = Clock::now();
    built.save(file);
    const double save_s = since(t0);
    const auto bytes = std::filesystem::file_size(file);
    t0 = Clock::now();
    const planner::PreparedRoadmap roadmap = planner::PreparedRoadmap::load(file);
    const double load_s = since(t0);
    std::filesystem::remove(file);

    const ModeEvaluator exact = settings.exact_evaluator();
    std::vector<double> times, ratios;
    int solved = 0, failed = 0;
    nlohmann::json runs = nlohmann::json::array();
    for (const bench::Query& q : queries) {
        planner::RoadmapQuery rq;
        rq.start = q.start;
        rq.goal = q.goal;
        std::vector<double> t;
        PlanResult r;
        for (int i = 0; i < repeats; ++i) {
            const Clock::time_point q0 = Clock::now();
            r = roadmap.plan(rq);
            t.push_back(since(q0));
        }
        const double time_s = quantile(t, 0.5);
        times.push_back(time_s);
        const bool ok = r.status == PlanStatus::Solved && verify_path(exact, r.path, 0.0, q.start, q.goal).ok;
        if (!ok) ++failed;
        if (r.status == PlanStatus::Solved) ++solved;
        const auto o = optima.find(q.id);
        const double ratio = o != optima.end() && ok ? r.cost / o->second.simplified_cost : 0.0;
        if (ratio > 0.0) ratios.push_back(ratio);
        runs.push_back({{"query", q.id}, {"class", q.cls}, {"solved", r.status == PlanStatus::Solved},
                        {"time_s", time_s}, {"cost", r.cost}, {"switches", r.switches}, {"cost_ratio", ratio}});
    }
    const planner::RoadmapStats& s = roadmap.stats();
    char line[512];
    std::printf("| samples | poses | nodes | motion edges | build (s) | file (MB) | save (ms) | load (ms) | "
                "queries solved | query median (ms) | p90 (ms) | max (ms) | cost / lattice simplified (median, "
                "max) |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    std::snprintf(line, sizeof line,
                  "| %zu | %zu | %zu | %zu | %.2f | %.2f | %.1f | %.1f | %d / %zu | %.2f | %.2f | %.2f | %.3f, %.3f |\n",
                  s.samples, s.poses, s.nodes, s.motion_edges, build_s, static_cast<double>(bytes) / 1e6, save_s * 1e3,
                  load_s * 1e3, solved, queries.size(), quantile(times, 0.5) * 1e3, quantile(times, 0.9) * 1e3,
                  quantile(times, 1.0) * 1e3, quantile(ratios, 0.5), quantile(ratios, 1.0));
    std::fputs(line, stdout);
    if (!json_path.empty()) {
        const nlohmann::json j = {{"samples", s.samples}, {"seed", seed}, {"poses", s.poses}, {"nodes", s.nodes},
                                  {"motion_edges", s.motion_edges}, {"switch_edges", s.switch_edges},
                                  {"build_s", build_s}, {"file_bytes", bytes}, {"save_s", save_s},
                                  {"load_s", load_s}, {"solved", solved}, {"failed", failed}, {"runs", runs}};
        std::ofstream(json_path) << j.dump(2) << '\n';
    }
    return failed > 0 ? 1 : 0;
}
