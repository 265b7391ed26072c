#include "vam/planner/schedule.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include "vam/path/motion_check.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/kinematics/number_text.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam::planner {
namespace {

/// Lexicographic schedule cost: switches, then clutch changes.
struct ScheduleCost {
    int switches = 0;
    int clutches = 0;
    friend bool operator<(const ScheduleCost& a, const ScheduleCost& b) {
        return a.switches != b.switches ? a.switches < b.switches : a.clutches < b.clutches;
    }
    friend ScheduleCost operator+(const ScheduleCost& a, const ScheduleCost& b) {
        constexpr int kMax = std::numeric_limits<int>::max();
        if (a.switches == kMax || b.switches == kMax) return ScheduleCost{kMax, kMax};
        return ScheduleCost{a.switches + b.switches, a.clutches + b.clutches};
    }
};

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, ScheduleCost>>;

std::string describe(const Pose& p) { return pose_text(p); }

std::string why_no_mode(const ModeEvaluator& ev, const Pose& p) {
    const Reachability r = reachability(ev.mechanism(), p);
    if (!r.reachable) return "not reachable: " + r.describe();
    if (const Feasibility* f = ev.feasibility()) {
        const FeasibilityReport fr = f->check(p);
        if (!fr.feasible()) return "infeasible: " + fr.cause;
    }
    PoseEvaluation e;
    ev.evaluate(p, e);
    double best_k = 0.0, best_psi = 90.0;
    for (const ModeIndices& m : e.modes) {
        best_k = std::max(best_k, m.inv_kappa);
        best_psi = std::min(best_psi, m.psi_deg());
    }
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "reachable but valid in no actuating mode (best kappa_F^-1 %.4g, need > %.4g; best psi %.4g deg, "
                  "need < %.4g deg, planning margins included)",
                  best_k, ev.thresholds().min_inv_kappa, best_psi, ev.thresholds().max_psi_deg);
    return buf;
}

}  // namespace

void ScheduleOptions::validate() const {
    require_finite("schedule.max_segment", max_segment);
    if (max_segment < 0.0) throw_invalid("schedule.max_segment", "must not be negative");
}

ScheduleResult schedule_modes(const PlanningSettings& settings, const std::vector<Pose>& given,
                              const ScheduleOptions& options) {
    settings.validate();
    options.validate();
    if (given.size() < 2) throw_invalid("poses", "needs at least two poses");
    for (std::size_t i = 0; i < given.size(); ++i) {
        const std::string f = "poses[" + std::to_string(i) + "]";
        require_finite(f + ".x", given[i].x);
        require_finite(f + ".y", given[i].y);
        require_finite(f + ".phi", given[i].phi);
    }
    const ModeEvaluator ev = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();

    // Subdivide; origin[i] is the given pose a subdivided pose follows (or is).
    std::vector<Pose> poses{given[0]};
    std::vector<int> origin{0};
    std::vector<bool> is_given{true};
    for (std::size_t i = 0; i + 1 < given.size(); ++i) {
        const int n = options.max_segment > 0.0
                          ? motion::segment_count(pose_distance(given[i], given[i + 1], rho), options.max_segment)
                          : 1;
        for (int j = 1; j <= n; ++j) {
            poses.push_back(motion::motion_sample(given[i], given[i + 1], j, n));
            origin.push_back(j == n ? static_cast<int>(i) + 1 : static_cast<int>(i));
            is_given.push_back(j == n);
        }
    }

    ScheduleResult result;
    const std::size_t n = poses.size();
    std::vector<ModeSet> valid(n);
    for (std::size_t i = 0; i < n; ++i) {
        valid[i] = ev.valid_modes(poses[i]);
        if (valid[i].empty()) {
            result.failure = ScheduleFailure{is_given[i] ? origin[i] : -1, is_given[i] ? -1 : origin[i], poses[i],
                                             "pose " + describe(poses[i]) + " is " + why_no_mode(ev, poses[i])};
            return result;
        }
    }
    auto fixed = [&](const std::optional<ActuatingMode>& m, std::size_t i, const char* which) {
        if (m && !valid[i].contains(*m)) {
            result.failure = ScheduleFailure{origin[i], -1, poses[i],
                                             std::string("the ") + which + " pose " + describe(poses[i]) +
                                                 " is not valid in mode " + std::to_string(m->number()) +
                                                 " (valid in " + valid[i].str() + ")"};
            return false;
        }
        return true;
    };
    if (!fixed(options.start_mode, 0, "first") || !fixed(options.goal_mode, n - 1, "last")) return result;

    // Layered graph: vertex i * 8 + (m - 1) is pose i in mode m; then source and sink.
    const std::size_t source = 8 * n, sink = 8 * n + 1;
    Graph g(8 * n + 2);
    for (std::size_t i = 0; i < n; ++i) {
        for (ActuatingMode a : all_actuating_modes()) {
            if (!valid[i].contains(a)) continue;
            const std::size_t va = 8 * i + (a.number() - 1);
            for (ActuatingMode b : all_actuating_modes())
                if (b != a && valid[i].contains(b))
                    boost::add_edge(va, 8 * i + (b.number() - 1), ScheduleCost{1, a.clutch_changes_to(b)}, g);
            if (i == 0 && (!options.start_mode || *options.start_mode == a)) boost::add_edge(source, va, ScheduleCost{}, g);
            if (i + 1 == n && (!options.goal_mode || *options.goal_mode == a)) boost::add_edge(va, sink, ScheduleCost{}, g);
        }
        if (i + 1 == n) break;
        const ModeSet both = valid[i] & valid[i + 1];
        const ModeSet along = motion::motion_valid_modes(ev, poses[i], poses[i + 1], both, rho, settings.check_step);
        if (along.empty()) {
            // Name the motion and, for each mode valid at both ends, where it fails.
            std::string why = "no actuating mode keeps the motion from " + describe(poses[i]) + " to " +
                              describe(poses[i + 1]) + " valid";
            Pose first_bad = poses[i + 1];
            bool have_bad = false;
            if (both.empty()) why += " (no mode is valid at both ends: " + valid[i].str() + " and " + valid[i + 1].str() +
                                     "; ScheduleOptions::max_segment allows switches in between)";
            for (ActuatingMode m : all_actuating_modes()) {
                if (!both.contains(m)) continue;
                const double t = motion::last_valid_fraction(ev, poses[i], poses[i + 1], m, rho, settings.check_step);
                const int steps = motion::segment_count(pose_distance(poses[i], poses[i + 1], rho), settings.check_step);
                const Pose bad = interpolate(poses[i], poses[i + 1], std::min(1.0, t + 1.0 / steps));
                if (!have_bad) first_bad = bad;
                have_bad = true;
                char buf[96];
                std::snprintf(buf, sizeof buf, "; mode %d fails after t = %.4g at ", m.number(), t);
                why += buf + describe(bad);
            }
            result.failure = ScheduleFailure{-1, origin[i], first_bad, why};
            return result;
        }
        for (ActuatingMode m : all_actuating_modes())
            if (along.contains(m))
                boost::add_edge(8 * i + (m.number() - 1), 8 * (i + 1) + (m.number() - 1), ScheduleCost{}, g);
    }

    std::vector<std::size_t> pred(boost::num_vertices(g));
    std::vector<ScheduleCost> dist(boost::num_vertices(g));
    const ScheduleCost inf{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    boost::dijkstra_shortest_paths(
        g, source,
        boost::predecessor_map(pred.data())
            .distance_map(dist.data())
            .distance_compare(std::less<ScheduleCost>())
            .distance_combine(std::plus<ScheduleCost>())
            .distance_inf(inf)
            .distance_zero(ScheduleCost{}));
    if (pred[sink] == sink) {
        result.failure = ScheduleFailure{-1, -1, poses.back(), "no schedule joins the first and last pose"};
        return result;
    }
    std::vector<std::size_t> chain;
    for (std::size_t v = pred[sink]; v != source; v = pred[v]) chain.push_back(v);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const std::size_t i = *it / 8;
        const ActuatingMode m = ActuatingMode::from_number(static_cast<int>(*it % 8) + 1);
        const bool switch_here = it + 1 != chain.rend() && *(it + 1) / 8 == i;
        const bool switched_in = it != chain.rbegin() && *(it - 1) / 8 == i;
        // Subdivision poses stay only where a switch happens.
        if (is_given[i] || switch_here || switched_in) result.path.waypoints.push_back(Waypoint{poses[i], m});
    }
    result.ok = true;
    return result;
}

}  // namespace vam::planner
