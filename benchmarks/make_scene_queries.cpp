// Generates vam-bench's scene queries (benchmarks/queries/scene_queries.csv) and their
// lattice optima computed with feasibility (scene_lattice_optima.csv): over each
// committed scene, seeded start / goal pairs, both feasible and valid in some mode,
// whose straight motion collides (a pose on it, sampled at the re-check step, is
// not collision-free), and which the lattice solves. Deterministic for a seed:
//
//     vam_make_scene_queries --seed 11 --out-dir benchmarks/queries
//
// Class "scene_<name>" for examples/scenes/<name>.json.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "queries.hpp"
#include "vam/kinematics/feasibility.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/simplify.hpp"
#include "vam/path/verify.hpp"
#include "workload.hpp"

namespace {

using namespace vam;
using namespace vam::planner;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A pose rounded to the file's decimals (so that reading it back gives this pose) that
// can be a start or goal in the scene.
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

bool straight_motion_collides(const Feasibility& feasibility, const Pose& a, const Pose& b, double rho) {
    const int n = 2 + static_cast<int>(pose_distance(a, b, rho) / verification_step(rho));
    for (int i = 1; i < n; ++i) {
        if (!feasibility.check(interpolate(a, b, static_cast<double>(i) / n)).collision_free) return true;
    }
    return false;
}

struct Chosen {
    bench::Query query;
    LatticeResult optimum;
    double simplified_cost = 0.0;
    int min_switches = 0;
    bool ok = false;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generates the vam-bench scene queries and their lattice optima"};
    std::uint64_t seed = 11;
    std::string out_dir = "benchmarks/queries";
    std::string scene_dir = "examples/scenes";
    std::vector<std::string> scenes{"pegs", "wall_gap"};
    int per_scene = 8;
    int max_candidates = 200;
    double min_distance = 1.5;
    app.add_option("--seed", seed, "seed of the pose draws");
    app.add_option("--out-dir", out_dir, "where scene_queries.csv and scene_lattice_optima.csv go");
    app.add_option("--scene-dir", scene_dir, "where the scenes <name>.json are");
    app.add_option("--scenes", scenes, "scene names")->delimiter(',');
    app.add_option("--per-scene", per_scene, "queries wanted per scene");
    app.add_option("--max-candidates", max_candidates, "pairs tried on the coarse lattice per scene, at most");
    app.add_option("--min-distance", min_distance, "least start-goal distance (path metric)");
    CLI11_PARSE(app, argc, argv);

    LatticeOptions coarse;
    coarse.xy_resolution = 0.15;
    coarse.phi_resolution_deg = 5.0;
    coarse.max_memory_mb = 4000.0;
    LatticeOptions fine;  // the planner's default lattice, given room
    fine.max_memory_mb = 4000.0;
    const auto t0 = std::chrono::steady_clock::now();

    std::vector<Chosen> chosen;
    std::vector<PlanningSettings> settings_of;
    for (const std::string& name : scenes) {
        PlanningSettings settings;
        try {
            settings.scene = std::make_shared<const Scene>(Scene::load(scene_dir + "/" + name + ".json"));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s\n", e.what());
            return 3;
        }
        const Feasibility feasibility(settings.mechanism, settings.scene);
        const ModeEvaluator planning = settings.planning_evaluator();
        const double rho = settings.mechanism.characteristic_length();
        std::mt19937_64 rng(seed);
        int found = 0;
        for (int n = 0; n < max_candidates && found < per_scene; ++n) {
            bench::Query q;
            for (;;) {
                while (!draw_pose(rng, settings, q.start)) {
                }
                while (!draw_pose(rng, settings, q.goal)) {
                }
                if (pose_distance(q.start, q.goal, rho) >= min_distance &&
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
            Chosen c;
            c.query = q;
            c.min_switches = (q.start_modes & q.goal_modes).empty() ? 1 : 0;
            chosen.push_back(c);
            settings_of.push_back(settings);
            ++found;
        }
    }

    // The optima on the fine lattice with feasibility, two searches at a time.
    auto work = [&](std::size_t first) {
        for (std::size_t i = first; i < chosen.size(); i += 2) {
            Chosen& c = chosen[i];
            const PlanningSettings& settings = settings_of[i];
            const ModeEvaluator exact = settings.exact_evaluator();
            const double rho = settings.mechanism.characteristic_length();
            c.optimum = plan_lattice(settings, c.query.start, c.query.goal, fine);
            if (!c.optimum.solved) continue;
            const ModePath simplified = simplify_path(settings, c.optimum.path);
            c.ok = verify_path(exact, c.optimum.path).ok && verify_path(exact, simplified).ok;
            c.simplified_cost = simplified.cost(rho, settings.switch_cost);
            std::fprintf(stderr, "[%6.1f s] %s: optimum %.4f (%d switches), simplified %.4f%s\n", seconds_since(t0),
                         c.query.cls.c_str(), c.optimum.cost, c.optimum.path.switches(), c.simplified_cost,
                         c.ok ? "" : " (failed the re-check)");
        }
    };
    std::thread second(work, 1);
    work(0);
    second.join();

    std::ofstream queries(out_dir + "/scene_queries.csv"), optima(out_dir + "/scene_lattice_optima.csv");
    if (!queries || !optima) {
        std::fprintf(stderr, "%s: cannot write\n", out_dir.c_str());
        return 1;
    }
    queries << bench::kSceneQueryHeader << '\n';
    optima << bench::kOptimaHeader << '\n';
    int id = 0;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const Chosen& c = chosen[i];
        const bench::Query& q = c.query;
        if (!c.ok) {
            std::fprintf(stderr, "%s query dropped: %s\n", q.cls.c_str(),
                         c.optimum.solved ? "a lattice path failed the re-check" : c.optimum.reason.c_str());
            continue;
        }
        const double rho = settings_of[i].mechanism.characteristic_length();
        char name[16];
        std::snprintf(name, sizeof name, "s%02d", ++id);
        char row[320];
        std::snprintf(row, sizeof row, "%s,%s,%s,%.3f,%.3f,%.1f,%.3f,%.3f,%.1f,%s,%s", name, q.cls.c_str(),
                      q.scene.c_str(), q.start.x, q.start.y, rad_to_deg(q.start.phi), q.goal.x, q.goal.y,
                      rad_to_deg(q.goal.phi), bench::mode_list(q.start_modes).c_str(),
                      bench::mode_list(q.goal_modes).c_str());
        queries << row << '\n';
        optima << name << ',' << fine.xy_resolution << ',' << fine.phi_resolution_deg << ',' << fine.connect_radius
               << ',' << settings_of[i].switch_cost << ',' << bench::fmt(c.optimum.cost) << ','
               << bench::fmt(c.optimum.path.length(rho)) << ',' << c.optimum.path.switches() << ','
               << bench::fmt(c.simplified_cost) << ',' << c.min_switches << '\n';
    }
    std::fprintf(stderr, "[%6.1f s] wrote %d scene queries\n", seconds_since(t0), id);
    return 0;
}
