// vam-bench: the committed query set (benchmarks/queries/) against the mode-switching
// planner, OMPL's stock planners on the same space, checkers and objective (through
// vam::planner::plan()), a prepared roadmap (built once per scene before the runs, its
// build time reported apart), the mode-switching roadmap kept to each single actuating
// mode, and the committed lattice optimum. Writes one OMPL benchmark log per query (for
// ompl_benchmark_statistics), a JSON summary and a markdown table. Exit status 1 when a
// run crashed, raised an error or emitted a path that fails the re-check; timings never
// fail it.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_run.hpp"
#include "ompl_log.hpp"
#include "vam/collision/scene.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "queries.hpp"
#include "query_files.hpp"

namespace {

using namespace vam;
using namespace vam::bench;

struct Run {
    const Query* query;
    const PlannerConfig* config;
    std::uint32_t seed;
    RunRecord record;
};

// --long-time: every planner once more per query (seed 1) with a long budget, beside its
// seed-1 run at the main budget: an anytime planner must stay within its memory and never
// end worse than it was after the short budget.
struct LongRun {
    const Query* query;
    const PlannerConfig* config;
    RunRecord record;
    const RunRecord* short_record;  // the same query, planner and seed at the main budget
};

struct MemoryRow {
    std::string config;
    double short_time_s = 0.0, long_time_s = 0.0;
    int queries = 0, solved_short = 0, solved_long = 0, worse = 0;
    double short_peak_mb = 0.0, long_peak_mb = 0.0;
};

std::vector<MemoryRow> memory_rows(const std::vector<LongRun>& runs, const std::vector<PlannerConfig>& configs,
                                   double short_s, double long_s) {
    std::vector<MemoryRow> rows;
    for (const PlannerConfig& c : configs) {
        if (c.single_mode || c.planner == "roadmap") continue;  // a roadmap query is not anytime
        MemoryRow row{c.name, short_s, long_s};
        for (const LongRun& r : runs) {
            if (r.config != &c) continue;
            ++row.queries;
            const bool a = r.short_record->status == RunStatus::Solved, b = r.record.status == RunStatus::Solved;
            row.solved_short += a;
            row.solved_long += b;
            // Worse: solved after the short budget but not after the long one, or costlier.
            if (a && (!b || r.record.cost > r.short_record->cost + 1e-9)) ++row.worse;
            row.short_peak_mb = std::max(row.short_peak_mb, r.short_record->memory_mb);
            row.long_peak_mb = std::max(row.long_peak_mb, r.record.memory_mb);
        }
        if (row.queries > 0) rows.push_back(row);
    }
    return rows;
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string num(double v) { return std::isfinite(v) ? fmt(v) : "nan"; }

std::string host_name() {
    char buf[256] = {};
    gethostname(buf, sizeof buf - 1);
    return buf;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    }
    return "unknown";
}

// Per configuration and class: what the targets are stated in.
struct Summary {
    std::string config, cls;
    int runs = 0, solved = 0;
    double first_median = NAN, first_p90 = NAN, ratio_median = NAN, ratio_max = NAN;
    double switches_mean = NAN, memory_max_mb = 0.0;
};

Summary summarize(const std::vector<Run>& runs, const std::string& config, const std::string& cls,
                  const std::map<std::string, LatticeOptimum>& optima) {
    Summary s{config, cls};
    std::vector<double> first, ratio, switches;
    for (const Run& r : runs) {
        if (r.config->name != config || (cls != "all" && r.query->cls != cls)) continue;
        ++s.runs;
        s.memory_max_mb = std::max(s.memory_max_mb, r.record.memory_mb);
        if (r.record.status != RunStatus::Solved) continue;
        ++s.solved;
        first.push_back(r.record.first_s);
        switches.push_back(r.record.switches);
        const auto it = optima.find(r.query->id);
        if (it != optima.end()) ratio.push_back(r.record.cost / it->second.cost);
    }
    s.first_median = quantile(first, 0.5);
    s.first_p90 = quantile(first, 0.9);
    s.ratio_median = quantile(ratio, 0.5);
    s.ratio_max = ratio.empty() ? NAN : *std::max_element(ratio.begin(), ratio.end());
    double sum = 0.0;
    for (double v : switches) sum += v;
    s.switches_mean = switches.empty() ? NAN : sum / static_cast<double>(switches.size());
    return s;
}

OmplLogExperiment experiment_log(const Query& q, const std::vector<Run>& runs, const std::vector<PlannerConfig>& configs,
                                 const LatticeOptimum* optimum, double time_limit_s, int seeds) {
    OmplLogExperiment e;
    e.name = q.id;
    e.properties = {{"query_class TEXT", q.cls}};
    e.host = host_name();
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    e.date = date;
    std::ostringstream setup;
    setup << "vam-bench query " << q.id << " (" << q.cls << "): start (" << q.start.x << ", " << q.start.y << ", "
          << rad_to_deg(q.start.phi) << " deg) modes {" << mode_list(q.start_modes) << "}, goal (" << q.goal.x << ", "
          << q.goal.y << ", " << rad_to_deg(q.goal.phi) << " deg) modes {" << mode_list(q.goal_modes)
          << "}; default PlanningSettings, objective length + 1 x switches";
    e.setup = setup.str();
    e.cpu_info = cpu_model();
    e.seed = 1;
    e.time_limit_s = time_limit_s;
    e.runs_per_planner = seeds;
    e.enums = {{"status", "Exact solution", "No solution", "Not applicable", "Error", "Crash"}};
    const std::vector<std::string> props = {"time REAL",        "first solution time REAL", "solved BOOLEAN",
                                            "status ENUM",      "best cost REAL",           "solution length REAL",
                                            "switches INTEGER", "clutch changes INTEGER",   "cost ratio REAL",
                                            "correct solution BOOLEAN", "memory REAL",      "seed INTEGER"};
    for (const PlannerConfig& c : configs) {
        OmplLogPlanner p{c.name, {"planner = " + c.planner}, props, {}};
        if (c.single_mode) p.settings.push_back("single mode = " + std::to_string(c.single_mode->number()));
        for (const Run& r : runs) {
            if (r.query != &q || r.config != &c) continue;
            const RunRecord& x = r.record;
            e.total_time_s += x.time_s;
            const bool ok = x.status == RunStatus::Solved;
            p.runs.push_back({num(x.time_s), ok ? num(x.first_s) : "nan", ok ? "1" : "0",
                              std::to_string(static_cast<int>(x.status)), ok ? num(x.cost) : "nan",
                              ok ? num(x.length) : "nan", ok ? std::to_string(x.switches) : "",
                              ok ? std::to_string(x.clutch_changes) : "",
                              ok && optimum ? num(x.cost / optimum->cost) : "nan", x.verified ? "1" : "0",
                              num(x.memory_mb), std::to_string(r.seed)});
        }
        e.planners.push_back(p);
    }
    if (optimum) {  // the committed optimum, as a planner with one run and no timing
        OmplLogPlanner p{"lattice optimum", {"xy resolution = 0.05", "phi resolution deg = 1", "connect radius = 2"},
                         props, {}};
        p.runs.push_back({"nan", "nan", "1", "0", num(optimum->cost), num(optimum->length),
                          std::to_string(optimum->switches), "", "1", "1", "nan", "0"});
        e.planners.push_back(p);
    }
    return e;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vam-bench: planners on the committed query set (BENCHMARKS.md)"};
    std::string queries_path, optima_path;  // default: the committed set (query_files.hpp)
    std::string scene_queries_path, scene_optima_path;
    bool scenes = true;
    std::string log_dir = VAM_BENCH_LOG_DIR, json_path, markdown_path;
    std::vector<std::string> planners{"vamrm", "roadmap", "RRTConnect", "PRM", "LazyPRMstar", "RRTstar", "BITstar"};
    long long roadmap_samples = 20000;
    int seeds = 5;
    double time_limit_s = 1.0, long_time_s = 0.0;
    bool quick = false, single_modes = true;
    app.add_option("--queries", queries_path, "query set (CSV; default: the committed queries.csv)");
    app.add_option("--optima", optima_path, "lattice optima (CSV; default: the committed lattice_optima.csv)");
    app.add_option("--scene-queries", scene_queries_path,
                   "scene query set (CSV; default: the committed scene_queries.csv)");
    app.add_option("--scene-optima", scene_optima_path,
                   "their lattice optima (CSV; default: the committed scene_lattice_optima.csv)");
    app.add_flag("!--no-scenes", scenes, "skip the scene queries");
    app.add_option("--planners", planners, "plan() planners to run, and \"roadmap\" (a prepared roadmap)")
        ->delimiter(',');
    app.add_option("--roadmap-samples", roadmap_samples,
                   "poses drawn to build the prepared roadmap of each scene (seed 1; --quick: 5000)")
        ->check(CLI::PositiveNumber);
    app.add_option("--seeds", seeds, "runs per planner and query (seeds 1..N)")->check(CLI::PositiveNumber);
    app.add_option("--time", time_limit_s, "time limit per run, seconds")->check(CLI::PositiveNumber);
    app.add_option("--long-time", long_time_s,
                   "also run each planner once per query (seed 1) for this many seconds and report its peak memory "
                   "and cost beside the --time run's")
        ->check(CLI::PositiveNumber);
    app.add_flag("--quick", quick, "one query per class, 2 seeds, 0.5 s (for CI)");
    app.add_flag("!--no-single-modes", single_modes, "skip the single-mode runs");
    app.add_option("--log-dir", log_dir,
                   "directory for the OMPL benchmark logs (one per query; default: vam-bench-logs in the build folder)");
    app.add_option("--json", json_path, "JSON summary file");
    app.add_option("--markdown", markdown_path, "markdown table file (default: standard output)");
    CLI11_PARSE(app, argc, argv);
    if (quick) {
        seeds = 2;
        time_limit_s = 0.5;
        if (app.count("--roadmap-samples") == 0) roadmap_samples = 5000;
    }

    std::vector<Query> queries;
    std::map<std::string, LatticeOptimum> optima;
    if (!default_query_files({{&queries_path, "queries.csv"}, {&optima_path, "lattice_optima.csv"},
                              {&scene_queries_path, "scene_queries.csv"}, {&scene_optima_path, "scene_lattice_optima.csv"}},
                             scenes, "vam-bench"))
        return 3;
    try {
        queries = read_queries(queries_path);
        optima = read_optima(optima_path);
        if (scenes) {
            for (Query& q : read_queries(scene_queries_path)) queries.push_back(std::move(q));
            for (auto& [id, o] : read_optima(scene_optima_path)) optima[id] = o;
        }
    } catch (const std::exception& e) {
        std::cerr << "vam-bench: " << e.what() << '\n';
        return 3;
    }
    if (quick) {  // the first query of each class
        std::vector<Query> first;
        for (const auto& cls : query_classes()) {
            const auto it = std::find_if(queries.begin(), queries.end(), [&](const Query& q) { return q.cls == cls; });
            if (it != queries.end()) first.push_back(*it);
        }
        queries = first;
    }
    std::vector<PlannerConfig> configs;
    for (const auto& p : planners) configs.push_back({p, p, std::nullopt, {}});
    // The prepared roadmap of each scene the queries use, built before any run (what a
    // cell does once): its build time is reported apart from the queries'.
    nlohmann::json roadmap_builds = nlohmann::json::array();
    std::ostringstream roadmap_md;
    for (PlannerConfig& c : configs) {
        if (c.planner != "roadmap") continue;
        for (const Query& q : queries) {
            if (c.roadmaps.count(q.scene) > 0) continue;
            PlanningSettings settings;
            if (!q.scene_path.empty()) settings.scene = std::make_shared<const Scene>(Scene::load(q.scene_path));
            planner::RoadmapBuildOptions options;
            options.samples = static_cast<std::size_t>(roadmap_samples);
            const auto b0 = std::chrono::steady_clock::now();
            auto roadmap = std::make_shared<const planner::PreparedRoadmap>(planner::PreparedRoadmap::build(settings, options));
            const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();
            const planner::RoadmapStats& st = roadmap->stats();
            const std::string scene = q.scene.empty() ? "none" : q.scene;
            std::cerr << "roadmap for scene " << scene << ": " << st.samples << " samples, " << st.poses << " poses, "
                      << st.nodes << " nodes, built in " << build_s << " s\n";
            roadmap_builds.push_back({{"scene", scene}, {"samples", st.samples}, {"poses", st.poses},
                                      {"nodes", st.nodes}, {"motion_edges", st.motion_edges}, {"build_s", build_s},
                                      {"memory_mb", st.memory_mb}});
            char line[200];
            std::snprintf(line, sizeof line, "| %s | %zu | %zu | %zu | %.2f | %.1f |\n", scene.c_str(), st.samples,
                          st.poses, st.nodes, build_s, st.memory_mb);
            roadmap_md << line;
            c.roadmaps[q.scene] = std::move(roadmap);
        }
    }
    if (single_modes) {
        for (const ActuatingMode& m : all_actuating_modes()) {
            configs.push_back({"vamrm mode " + std::to_string(m.number()), "vamrm", m, {}});
        }
    }

    std::vector<Run> runs;
    int failures = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Query& q : queries) {
        for (const PlannerConfig& c : configs) {
            for (int s = 1; s <= seeds; ++s) {
                Run r{&q, &c, static_cast<std::uint32_t>(s), run_isolated(q, c, static_cast<std::uint32_t>(s), time_limit_s)};
                const RunRecord& x = r.record;
                const bool bad = x.status == RunStatus::Error || x.status == RunStatus::Crash ||
                                 (x.status == RunStatus::Solved && !x.verified);
                if (bad) {
                    ++failures;
                    std::cerr << "FAILED " << q.id << ' ' << c.name << " seed " << s << ": " << to_string(x.status) << ' '
                              << x.message << '\n';
                }
                runs.push_back(r);
            }
        }
        std::cerr << "[" << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s] "
                  << q.id << " done\n";
    }

    std::vector<LongRun> long_runs;
    if (long_time_s > 0.0) {
        for (const Query& q : queries) {
            for (const PlannerConfig& c : configs) {
                if (c.single_mode || c.planner == "roadmap") continue;
                const auto same = std::find_if(runs.begin(), runs.end(), [&](const Run& r) {
                    return r.query == &q && r.config == &c && r.seed == 1;
                });
                LongRun r{&q, &c, run_isolated(q, c, 1, long_time_s), &same->record};
                const RunRecord& x = r.record;
                if (x.status == RunStatus::Error || x.status == RunStatus::Crash ||
                    (x.status == RunStatus::Solved && !x.verified)) {
                    ++failures;
                    std::cerr << "FAILED " << q.id << ' ' << c.name << " long run: " << to_string(x.status) << ' '
                              << x.message << '\n';
                }
                long_runs.push_back(r);
            }
            std::cerr << "[" << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                      << " s] " << q.id << " long runs done\n";
        }
    }
    const std::vector<MemoryRow> memory = memory_rows(long_runs, configs, time_limit_s, long_time_s);

    std::filesystem::create_directories(log_dir);
    for (const Query& q : queries) {
        const auto it = optima.find(q.id);
        std::ofstream out(log_dir + "/" + q.id + ".log");
        write_ompl_log(out, experiment_log(q, runs, configs, it == optima.end() ? nullptr : &it->second, time_limit_s, seeds));
    }

    std::vector<std::string> classes = query_classes();
    classes.push_back("all");
    std::vector<Summary> table;
    for (const PlannerConfig& c : configs) {
        for (const auto& cls : classes) {
            const Summary s = summarize(runs, c.name, cls, optima);
            if (s.runs > 0) table.push_back(s);
        }
    }
    std::ostringstream md;
    md << "| planner | class | runs | solved | time to first median (ms) | p90 (ms) | cost / lattice optimum "
          "(median, max) | switches (mean) | peak memory (MB) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    auto ms = [](double s) {
        char b[32];
        std::snprintf(b, sizeof b, std::isfinite(s) ? "%.1f" : "-", s * 1000.0);
        return std::string(b);
    };
    auto two = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, std::isfinite(v) ? "%.3f" : "-", v);
        return std::string(b);
    };
    for (const Summary& s : table) {
        md << "| " << s.config << " | " << s.cls << " | " << s.runs << " | "
           << static_cast<int>(std::lround(100.0 * s.solved / s.runs)) << "% | " << ms(s.first_median) << " | "
           << ms(s.first_p90) << " | " << two(s.ratio_median) << ", " << two(s.ratio_max) << " | "
           << two(s.switches_mean) << " | " << two(s.memory_max_mb) << " |\n";
    }
    if (!memory.empty()) {
        md << "\n| planner | queries | solved at " << two(time_limit_s) << " s / " << two(long_time_s)
           << " s | peak memory at " << two(time_limit_s) << " s (MB, max) | at " << two(long_time_s)
           << " s (MB, max) | queries worse after the long run |\n|---|---:|---:|---:|---:|---:|\n";
        for (const MemoryRow& r : memory) {
            md << "| " << r.config << " | " << r.queries << " | " << r.solved_short << " / " << r.solved_long << " | "
               << two(r.short_peak_mb) << " | " << two(r.long_peak_mb) << " | " << r.worse << " |\n";
        }
    }
    if (!roadmap_md.str().empty()) {
        md << "\nPrepared roadmaps (built once before the runs; the roadmap rows above time the queries alone):\n\n"
              "| scene | samples | poses | nodes | build (s) | memory (MB) |\n|---|---:|---:|---:|---:|---:|\n"
           << roadmap_md.str();
    }
    if (markdown_path.empty()) {
        std::cout << md.str();
    } else {
        std::ofstream(markdown_path) << md.str();
    }
    if (!json_path.empty()) {
        nlohmann::json j;
        j["machine"] = {{"host", host_name()}, {"cpu", cpu_model()}, {"cpus", sysconf(_SC_NPROCESSORS_ONLN)}};
        j["settings"] = {{"time_limit_s", time_limit_s}, {"seeds", seeds}, {"queries", queries.size()},
                         {"quick", quick}};
        for (const Summary& s : table) {
            j["summary"].push_back({{"planner", s.config}, {"class", s.cls}, {"runs", s.runs}, {"solved", s.solved},
                                    {"time_to_first_median_s", s.first_median}, {"time_to_first_p90_s", s.first_p90},
                                    {"cost_ratio_median", s.ratio_median}, {"cost_ratio_max", s.ratio_max},
                                    {"switches_mean", s.switches_mean}, {"peak_memory_mb", s.memory_max_mb}});
        }
        for (const Run& r : runs) {
            const RunRecord& x = r.record;
            j["runs"].push_back({{"query", r.query->id}, {"class", r.query->cls}, {"planner", r.config->name},
                                 {"seed", r.seed}, {"status", to_string(x.status)}, {"time_s", x.time_s},
                                 {"time_to_first_s", x.first_s}, {"cost", x.cost}, {"switches", x.switches},
                                 {"verified", x.verified}, {"peak_memory_mb", x.memory_mb}, {"message", x.message}});
        }
        for (const MemoryRow& r : memory) {
            j["memory"].push_back({{"planner", r.config}, {"queries", r.queries}, {"short_time_s", r.short_time_s},
                                   {"long_time_s", r.long_time_s}, {"solved_short", r.solved_short},
                                   {"solved_long", r.solved_long}, {"peak_memory_short_mb", r.short_peak_mb},
                                   {"peak_memory_long_mb", r.long_peak_mb}, {"worse_after_long", r.worse}});
        }
        for (const LongRun& r : long_runs) {
            const RunRecord& x = r.record;
            j["long_runs"].push_back({{"query", r.query->id}, {"planner", r.config->name}, {"time_limit_s", long_time_s},
                                      {"status", to_string(x.status)}, {"cost", x.cost},
                                      {"cost_at_short", r.short_record->cost}, {"verified", x.verified},
                                      {"peak_memory_mb", x.memory_mb}, {"peak_memory_short_mb", r.short_record->memory_mb}});
        }
        j["settings"]["long_time_s"] = long_time_s;
        j["roadmap_builds"] = roadmap_builds;
        j["failures"] = failures;
        std::ofstream(json_path) << j.dump(1) << '\n';
    }
    if (failures > 0) std::cerr << "vam-bench: " << failures << " run(s) crashed, failed or emitted an invalid path\n";
    return failures > 0 ? 1 : 0;
}
