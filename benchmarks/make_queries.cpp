// Generates vam-bench's query set (benchmarks/queries/queries.csv) and its lattice
// optima (lattice_optima.csv): seeded start / goal pairs spread over the workspace,
// labelled by what a path between them needs. Deterministic for a given seed (the
// lattice is an exact search), so the committed files can be regenerated:
//
//     make_queries --seed 7 --out-dir benchmarks/queries
//
// Classification (query_classes() in queries.hpp), on a coarse lattice for speed:
// the optimum with switch cost 1 says whether switching pays; the optimum with a
// prohibitive switch cost gives the fewest switches any path needs. The committed
// optimum is then computed on the planner's default lattice.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "queries.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/simplify.hpp"
#include "vam/path/verify.hpp"
#include "workload.hpp"

namespace {

using namespace vam;
using namespace vam::planner;

constexpr double kProhibitiveSwitchCost = 1000.0;  // above any path length in the workspace

struct Candidate {
    bench::Query query;
    int switches_at_unit_cost = 0;
    int min_switches = 0;
};

// A pose valid as a start or goal, rounded so that the file shows short decimals and
// reading it back gives exactly the pose that was classified.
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

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generates the vam-bench query set and its lattice optima"};
    std::uint64_t seed = 7;
    std::string out_dir = "benchmarks/queries";
    int per_class = 8;
    int max_candidates = 120;
    double min_distance = 2.0;
    app.add_option("--seed", seed, "seed of the pose draws");
    app.add_option("--out-dir", out_dir, "where queries.csv and lattice_optima.csv go");
    app.add_option("--per-class", per_class, "queries wanted per class");
    app.add_option("--max-candidates", max_candidates, "pairs classified at most");
    app.add_option("--min-distance", min_distance, "least start-goal distance (path metric)");
    CLI11_PARSE(app, argc, argv);

    const PlanningSettings settings;
    const ModeEvaluator planning = settings.planning_evaluator();
    const ModeEvaluator exact = settings.exact_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    LatticeOptions coarse;
    coarse.xy_resolution = 0.15;
    coarse.phi_resolution_deg = 5.0;
    const LatticeOptions fine;  // the planner's default lattice

    std::mt19937_64 rng(seed);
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
        if (kind == 1) return s.size() <= 2 && g.size() <= 2 && (s & g).empty() && d >= 2.0 * min_distance;
        if (kind == 2) return !(s & g).empty() && d >= 1.5 * min_distance && straight_fails(c, s & g);
        return true;
    };
    auto cap = [&](const std::string& cls) { return cls == "multi_switch" ? per_class : per_class + 2; };
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < max_candidates; ++n) {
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
            } while (pose_distance(c.query.start, c.query.goal, rho) < min_distance);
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

    // The optima on the fine lattice, two searches at a time (each is single-threaded).
    std::vector<Candidate*> order;
    for (const auto& cls : bench::query_classes()) {
        for (Candidate& c : chosen[cls]) order.push_back(&c);
    }
    struct Optimum {
        bool ok = false;
        LatticeResult raw;
        double simplified_cost = 0.0;
    };
    std::vector<Optimum> optimum(order.size());
    auto work = [&](std::size_t first) {
        for (std::size_t i = first; i < order.size(); i += 2) {
            Optimum& o = optimum[i];
            o.raw = lattice(settings, order[i]->query, 1.0, fine);
            if (!o.raw.solved) continue;
            const ModePath simplified = simplify_path(settings, o.raw.path);
            o.ok = verify_path(exact, o.raw.path).ok && verify_path(exact, simplified).ok;
            o.simplified_cost = simplified.cost(rho, settings.switch_cost);
            std::fprintf(stderr, "[%6.1f s] %s: optimum %.4f (%d switches), simplified %.4f\n", seconds_since(t0),
                         order[i]->query.cls.c_str(), o.raw.cost, o.raw.path.switches(), o.simplified_cost);
        }
    };
    std::thread second(work, 1);
    work(0);
    second.join();

    std::ofstream queries(out_dir + "/queries.csv"), optima(out_dir + "/lattice_optima.csv");
    if (!queries || !optima) {
        std::fprintf(stderr, "%s: cannot write\n", out_dir.c_str());
        return 1;
    }
    queries << bench::kQueryHeader << '\n';
    optima << bench::kOptimaHeader << '\n';
    int id = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const bench::Query& q = order[i]->query;
        const Optimum& o = optimum[i];
        if (!o.ok) {
            std::fprintf(stderr, "%s query dropped: %s\n", q.cls.c_str(),
                         o.raw.solved ? "a lattice path failed the re-check" : o.raw.reason.c_str());
            continue;
        }
        char name[16];
        std::snprintf(name, sizeof name, "q%02d", ++id);
        char row[256];
        std::snprintf(row, sizeof row, "%s,%s,%.3f,%.3f,%.1f,%.3f,%.3f,%.1f,%s,%s", name, q.cls.c_str(), q.start.x,
                      q.start.y, rad_to_deg(q.start.phi), q.goal.x, q.goal.y, rad_to_deg(q.goal.phi),
                      bench::mode_list(q.start_modes).c_str(), bench::mode_list(q.goal_modes).c_str());
        queries << row << '\n';
        optima << name << ',' << fine.xy_resolution << ',' << fine.phi_resolution_deg << ',' << fine.connect_radius
               << ',' << settings.switch_cost << ',' << bench::fmt(o.raw.cost) << ','
               << bench::fmt(o.raw.path.length(rho)) << ',' << o.raw.path.switches() << ','
               << bench::fmt(o.simplified_cost) << ',' << order[i]->min_switches << '\n';
    }
    return 0;
}
