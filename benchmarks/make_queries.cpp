// Generates vam-bench's query sets and their lattice optima, deterministically for a
// seed (the lattice is an exact search), so the committed files can be regenerated:
//
//     vam_make_queries --seed 7 --out-dir benchmarks/queries           # queries.csv
//     vam_make_queries scenes --seed 11 --out-dir benchmarks/queries   # scene_queries.csv
//
// Free-space queries (queries.csv, lattice_optima.csv): seeded start / goal pairs spread
// over the workspace, labelled by what a path between them needs (query_classes() in
// queries.hpp), classified on a coarse lattice for speed: the optimum with switch cost 1
// says whether switching pays; the optimum with a prohibitive switch cost gives the
// fewest switches any path needs.
//
// Scene queries (scene_queries.csv, scene_lattice_optima.csv): over each committed
// scene, pairs both feasible and valid in some mode, whose straight motion collides (a
// pose on it, sampled at the re-check step, is not collision-free), and which the coarse
// lattice solves; class "scene_<name>" for examples/scenes/<name>.json.
//
// Both sets then get their optimum on the planner's default lattice (with feasibility
// for the scenes), re-checked exactly before a query is kept.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "queries.hpp"
#include "vam/collision/feasibility.hpp"
#include "vam/base/parallel.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/simplify.hpp"
#include "vam/path/verify.hpp"
#include "workload.hpp"

namespace {

using namespace vam;
using namespace vam::planner;

constexpr double kProhibitiveSwitchCost = 1000.0;  // above any path length in the workspace

// A query being generated: its endpoints and class, what classification found, and
// its optimum on the fine lattice.
struct Candidate {
    bench::Query query;
    int switches_at_unit_cost = 0;
    int min_switches = 0;
    LatticeResult optimum;
    double simplified_cost = 0.0;
    bool ok = false;  // the optimum and its simplification passed the exact re-check
};

// A pose valid as a start or goal (in the settings' scene, if any), rounded so that the
// file shows short decimals and reading it back gives exactly the pose that was
// classified.
bool draw_pose(std::mt19937_64& rng, const PlanningSettings& settings, Pose& out) {
    const double phi_deg = bench::uniform(rng, 0.0, 30.0);
    const Box2 box = settings.mechanism.reachable_box(deg_to_rad(phi_deg));
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f %.3f %.1f", bench::uniform(rng, box.lo.x(), box.hi.x()),
                  bench::uniform(rng, box.lo.y(), box.hi.y()), phi_deg);
    double x, y, p;
    std::sscanf(buf, "%lf %lf %lf", &x, &y, &p);
    out = Pose{x, y, deg_to_rad(p)};
    return describe_endpoint_problem("start", out, std::nullopt, settings).empty();
}

LatticeResult lattice(const PlanningSettings& base, const bench::Query& q, double switch_cost,
                      const LatticeOptions& options) {
    PlanningSettings s = base;
    s.switch_cost = switch_cost;
    return plan_lattice(s, q.start, q.goal, options);
}

// The class, or empty when the query has no path on the coarse lattice.
std::string classify(const PlanningSettings& settings, Candidate& c, const LatticeOptions& coarse) {
    const LatticeResult unit = lattice(settings, c.query, 1.0, coarse);
    if (!unit.solved) return {};
    c.switches_at_unit_cost = unit.path.switches();
    const bool common = !(c.query.start_modes & c.query.goal_modes).empty();
    if (common && c.switches_at_unit_cost == 0) {
        c.min_switches = 0;
        return "single_mode";
    }
    if (!common && c.switches_at_unit_cost == 1) {
        c.min_switches = 1;
        return "needs_switch";
    }
    const LatticeResult fewest = lattice(settings, c.query, kProhibitiveSwitchCost, coarse);
    c.min_switches = fewest.solved ? fewest.path.switches() : c.switches_at_unit_cost;
    if (c.min_switches >= 2) return "multi_switch";
    // A mode is valid at both ends but the optimum switches; min_switches (committed
    // beside the optimum) says whether the coarse lattice found a single-mode path at all.
    return common ? "single_mode_but_switch_helps" : "needs_switch";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool straight_motion_collides(const Feasibility& feasibility, const Pose& a, const Pose& b, double rho) {
    const int n = 2 + static_cast<int>(pose_distance(a, b, rho) / verification_step(rho));
    for (int i = 1; i < n; ++i) {
        if (!feasibility.check(interpolate(a, b, static_cast<double>(i) / n)).collision_free) return true;
    }
    return false;
}

// The optimum of every candidate on the fine lattice, two searches at a time (each is
// single-threaded); settings_of(i) gives candidate i's settings.
template <class SettingsOf>
void compute_optima(std::vector<Candidate>& candidates, SettingsOf&& settings_of, const LatticeOptions& fine,
                    std::chrono::steady_clock::time_point t0) {
    parallel_for(candidates.size(), ParallelOptions{2, {}}, [&](std::size_t i, int) {
        Candidate& c = candidates[i];
        const PlanningSettings& settings = settings_of(i);
        const double rho = settings.mechanism.characteristic_length();
        c.optimum = lattice(settings, c.query, settings.switch_cost, fine);
        if (!c.optimum.solved) return;
        const ModePath simplified = simplify_path(settings, c.optimum.path);
        const ModeEvaluator exact = settings.exact_evaluator();
        c.ok = verify_path(exact, c.optimum.path).ok && verify_path(exact, simplified).ok;
        c.simplified_cost = simplified.cost(rho, settings.switch_cost);
        std::fprintf(stderr, "[%6.1f s] %s: optimum %.4f (%d switches), simplified %.4f%s\n", seconds_since(t0),
                     c.query.cls.c_str(), c.optimum.cost, c.optimum.path.switches(), c.simplified_cost,
                     c.ok ? "" : " (failed the re-check)");
    });
}

// Writes the queries that passed the re-check, named <prefix>01, <prefix>02, ..., and
// their optima. A scene query's row carries its scene after the class.
template <class SettingsOf>
int write_sets(const std::string& out_dir, const std::string& stem, const char* query_header, char prefix,
               const std::vector<Candidate>& candidates, SettingsOf&& settings_of, const LatticeOptions& fine) {
    const std::string optima_stem = stem.empty() ? "lattice_optima.csv" : stem + "_lattice_optima.csv";
    std::ofstream queries(out_dir + "/" + (stem.empty() ? "queries" : stem + "_queries") + ".csv"),
        optima(out_dir + "/" + optima_stem);
    if (!queries || !optima) {
        std::fprintf(stderr, "%s: cannot write\n", out_dir.c_str());
        return -1;
    }
    queries << query_header << '\n';
    optima << bench::kOptimaHeader << '\n';
    int id = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        const bench::Query& q = c.query;
        if (!c.ok) {
            std::fprintf(stderr, "%s query dropped: %s\n", q.cls.c_str(),
                         c.optimum.solved ? "a lattice path failed the re-check" : c.optimum.reason.c_str());
            continue;
        }
        const PlanningSettings& settings = settings_of(i);
        const double rho = settings.mechanism.characteristic_length();
        char name[16];
        std::snprintf(name, sizeof name, "%c%02d", prefix, ++id);
        const std::string cls = q.scene.empty() ? q.cls : q.cls + "," + q.scene;
        char row[320];
        std::snprintf(row, sizeof row, "%s,%s,%.3f,%.3f,%.1f,%.3f,%.3f,%.1f,%s,%s", name, cls.c_str(), q.start.x,
                      q.start.y, rad_to_deg(q.start.phi), q.goal.x, q.goal.y, rad_to_deg(q.goal.phi),
                      bench::mode_list(q.start_modes).c_str(), bench::mode_list(q.goal_modes).c_str());
        queries << row << '\n';
        optima << name << ',' << fine.xy_resolution << ',' << fine.phi_resolution_deg << ',' << fine.connect_radius
               << ',' << settings.switch_cost << ',' << bench::fmt(c.optimum.cost) << ','
               << bench::fmt(c.optimum.path.length(rho)) << ',' << c.optimum.path.switches() << ','
               << bench::fmt(c.simplified_cost) << ',' << c.min_switches << '\n';
    }
    return id;
}

struct FreeOptions {
    std::uint64_t seed = 7;
    std::string out_dir = "benchmarks/queries";
    int per_class = 8;
    int max_candidates = 120;
    double min_distance = 2.0;
};

struct SceneOptions {
    std::uint64_t seed = 11;
    std::string out_dir = "benchmarks/queries";
    std::string scene_dir = "examples/scenes";
    std::vector<std::string> scenes{"pegs", "wall_gap"};
    int per_scene = 8;
    int max_candidates = 200;
    double min_distance = 1.5;
};

int generate_free(const FreeOptions& o) {
    const PlanningSettings settings;
    const ModeEvaluator planning = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    LatticeOptions coarse;
    coarse.xy_resolution = 0.15;
    coarse.phi_resolution_deg = 5.0;
    const LatticeOptions fine;  // the planner's default lattice

    std::mt19937_64 rng(o.seed);
    std::map<std::string, std::vector<Candidate>> chosen;
    // Uniform pairs are mostly single-mode queries. Queries needing two switches, or
    // where a switch beats a detour, are rare among them, so candidates rotate over
    // three kinds: uniform; far-apart poses valid in at most two modes each, none
    // shared; poses sharing a mode in which the straight motion between them fails.
    auto straight_fails = [&](const Candidate& c, ModeSet common) {
        const bench::Motion m0{c.query.start, c.query.goal, ActuatingMode{}};
        const int n = bench::motion_samples(m0, rho, settings.check_step);
        for (const ActuatingMode& m : all_actuating_modes()) {
            if (!common.contains(m)) continue;
            bool ok = true;
            for (int i = 0; i < n && ok; ++i) ok = planning.is_valid(interpolate(m0.from, m0.to, double(i) / (n - 1)), m);
            if (ok) return false;
        }
        return true;
    };
    auto of_kind = [&](const Candidate& c, int kind) {
        const ModeSet s = planning.valid_modes(c.query.start), g = planning.valid_modes(c.query.goal);
        const double d = pose_distance(c.query.start, c.query.goal, rho);
        if (kind == 1) return s.size() <= 2 && g.size() <= 2 && (s & g).empty() && d >= 2.0 * o.min_distance;
        if (kind == 2) return !(s & g).empty() && d >= 1.5 * o.min_distance && straight_fails(c, s & g);
        return true;
    };
    auto cap = [&](const std::string& cls) { return cls == "multi_switch" ? o.per_class : o.per_class + 2; };
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < o.max_candidates; ++n) {
        bool full = true;
        for (const auto& c : bench::query_classes()) full = full && static_cast<int>(chosen[c].size()) >= cap(c);
        if (full) break;
        Candidate c;
        for (int tries = 0; tries < 100000; ++tries) {
            while (!draw_pose(rng, settings, c.query.start)) {
            }
            do {
                while (!draw_pose(rng, settings, c.query.goal)) {
                }
            } while (pose_distance(c.query.start, c.query.goal, rho) < o.min_distance);
            if (of_kind(c, n % 3)) break;
        }
        c.query.start_modes = planning.valid_modes(c.query.start);
        c.query.goal_modes = planning.valid_modes(c.query.goal);
        const std::string cls = classify(settings, c, coarse);
        std::fprintf(stderr, "[%6.1f s] candidate %d: %s (unit-cost switches %d, fewest %d)\n", seconds_since(t0), n,
                     cls.empty() ? "no path" : cls.c_str(), c.switches_at_unit_cost, c.min_switches);
        if (cls.empty() || static_cast<int>(chosen[cls].size()) >= cap(cls)) continue;
        c.query.cls = cls;
        chosen[cls].push_back(c);
    }

    std::vector<Candidate> ordered;  // class by class, in query_classes() order
    for (const auto& cls : bench::query_classes()) {
        for (const Candidate& c : chosen[cls]) ordered.push_back(c);
    }
    const auto settings_of = [&](std::size_t) -> const PlanningSettings& { return settings; };
    compute_optima(ordered, settings_of, fine, t0);
    return write_sets(o.out_dir, "", bench::kQueryHeader, 'q', ordered, settings_of, fine) < 0 ? 1 : 0;
}

int generate_scenes(const SceneOptions& o) {
    LatticeOptions coarse;
    coarse.xy_resolution = 0.15;
    coarse.phi_resolution_deg = 5.0;
    coarse.max_memory_mb = 4000.0;
    LatticeOptions fine;  // the planner's default lattice, given room
    fine.max_memory_mb = 4000.0;
    const auto t0 = std::chrono::steady_clock::now();

    std::vector<Candidate> chosen;
    std::vector<PlanningSettings> settings_of;
    for (const std::string& name : o.scenes) {
        PlanningSettings settings;
        try {
            settings.scene = std::make_shared<const Scene>(Scene::load(o.scene_dir + "/" + name + ".json"));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s\n", e.what());
            return 3;
        }
        const Feasibility feasibility(settings.mechanism, settings.scene);
        const ModeEvaluator planning = settings.planning_evaluator();
        const double rho = settings.mechanism.characteristic_length();
        std::mt19937_64 rng(o.seed);
        int found = 0;
        for (int n = 0; n < o.max_candidates && found < o.per_scene; ++n) {
            bench::Query q;
            for (;;) {
                while (!draw_pose(rng, settings, q.start)) {
                }
                while (!draw_pose(rng, settings, q.goal)) {
                }
                if (pose_distance(q.start, q.goal, rho) >= o.min_distance &&
                    straight_motion_collides(feasibility, q.start, q.goal, rho)) {
                    break;
                }
            }
            const LatticeResult r = plan_lattice(settings, q.start, q.goal, coarse);
            std::fprintf(stderr, "[%6.1f s] %s candidate %d: %s\n", seconds_since(t0), name.c_str(), n,
                         r.solved ? "solved on the coarse lattice" : r.reason.c_str());
            if (!r.solved) continue;
            q.cls = "scene_" + name;
            q.scene = name;
            q.start_modes = planning.valid_modes(q.start);
            q.goal_modes = planning.valid_modes(q.goal);
            Candidate c;
            c.query = q;
            c.min_switches = (q.start_modes & q.goal_modes).empty() ? 1 : 0;
            chosen.push_back(c);
            settings_of.push_back(settings);
            ++found;
        }
    }
    const auto settings_at = [&](std::size_t i) -> const PlanningSettings& { return settings_of[i]; };
    compute_optima(chosen, settings_at, fine, t0);
    const int written = write_sets(o.out_dir, "scene", bench::kSceneQueryHeader, 's', chosen, settings_at, fine);
    if (written < 0) return 1;
    std::fprintf(stderr, "[%6.1f s] wrote %d scene queries\n", seconds_since(t0), written);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generates the vam-bench query sets and their lattice optima"};
    app.require_subcommand(0, 1);
    FreeOptions free_set;
    app.add_option("--seed", free_set.seed, "seed of the pose draws");
    app.add_option("--out-dir", free_set.out_dir, "where queries.csv and lattice_optima.csv go");
    app.add_option("--per-class", free_set.per_class, "queries wanted per class");
    app.add_option("--max-candidates", free_set.max_candidates, "pairs classified at most");
    app.add_option("--min-distance", free_set.min_distance, "least start-goal distance (path metric)");

    SceneOptions scene_set;
    CLI::App* scenes = app.add_subcommand("scenes", "the scene queries (scene_queries.csv) instead");
    scenes->add_option("--seed", scene_set.seed, "seed of the pose draws");
    scenes->add_option("--out-dir", scene_set.out_dir, "where scene_queries.csv and scene_lattice_optima.csv go");
    scenes->add_option("--scene-dir", scene_set.scene_dir, "where the scenes <name>.json are");
    scenes->add_option("--scenes", scene_set.scenes, "scene names")->delimiter(',');
    scenes->add_option("--per-scene", scene_set.per_scene, "queries wanted per scene");
    scenes->add_option("--max-candidates", scene_set.max_candidates, "pairs tried on the coarse lattice per scene, at most");
    scenes->add_option("--min-distance", scene_set.min_distance, "least start-goal distance (path metric)");
    CLI11_PARSE(app, argc, argv);
    return scenes->parsed() ? generate_scenes(scene_set) : generate_free(free_set);
}
