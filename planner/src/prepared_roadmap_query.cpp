// PreparedRoadmap::plan(): join the ends, search, finish as plan() does.

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <vector>

#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "planner_internal.hpp"
#include "prepared_roadmap_data.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A way onto (or off) the roadmap from an end pose: the vertex, the cost between
/// them, and the mode of the joining motion.
struct Join {
    std::uint32_t vertex;
    std::uint32_t pose;
    double cost;
    ActuatingMode mode;
};

/// Certified motions (the motion check of a plan) between `end` and its nearest
/// roadmap poses, in each mode valid at both; a mode outside `required` costs a switch
/// at the end pose.
std::vector<Join> joins(const PreparedRoadmap::Data& d, const ModeEvaluator& evaluator, const Pose& end,
                        ModeSet required, double switch_cost) {
    std::vector<Join> out;
    if (d.poses.empty()) return out;
    const double rho = d.settings.mechanism.characteristic_length();
    const ModeSet at_end = evaluator.valid_modes(end) | required;
    std::vector<PoseEntry> near;
    // Twice the build's neighbours: a query pose has no later samples to join it.
    d.nearest->nearestK({end, kNoPose}, 2 * static_cast<std::size_t>(d.neighbours), near);
    for (const PoseEntry& entry : near) {
        const ModeSet candidates = at_end & ModeSet(d.modes[entry.index]);
        if (candidates.empty()) continue;
        const ModeSet ok = motion::motion_valid_modes(evaluator, end, entry.pose, candidates, rho,
                                                      d.settings.check_step);
        const double length = pose_distance(end, entry.pose, rho);
        for (const ActuatingMode& m : all_actuating_modes()) {
            if (!ok.contains(m)) continue;
            out.push_back({d.vertex(entry.index, m), entry.index, length + (required.contains(m) ? 0.0 : switch_cost),
                           m});
        }
    }
    return out;
}

struct SearchDone {};

/// Ends the search once the next vertex's f = g + h is at least the best path to the
/// goal found so far: h is a lower bound of what remains, so no later vertex does better.
/// `dist` holds f (the reduced costs below), `to_goal` the goal joins' costs.
struct GoalVisitor : boost::default_dijkstra_visitor {
    const double* dist;
    const double* h;
    const double* to_goal;
    double* best;
    std::size_t* best_vertex;
    template <class Graph>
    void examine_vertex(std::uint32_t u, const Graph&) const {
        if (dist[u] >= *best) throw SearchDone{};
        const double cost = dist[u] - h[u] + to_goal[u];
        if (cost < *best) {
            *best = cost;
            *best_vertex = u;
        }
    }
};

/// The lowest mode of `set` (set not empty).
ActuatingMode first_mode(ModeSet set) {
    for (const ActuatingMode& m : all_actuating_modes())
        if (set.contains(m)) return m;
    return ActuatingMode::from_number(1);
}

/// The pose and mode of a vertex.
Waypoint waypoint_of(const PreparedRoadmap::Data& d, std::uint32_t v) {
    const auto it = std::upper_bound(d.offsets.begin(), d.offsets.end(), v);
    const auto p = static_cast<std::uint32_t>(it - d.offsets.begin() - 1);
    int rank = static_cast<int>(v - d.offsets[p]);
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!ModeSet(d.modes[p]).contains(m)) continue;
        if (rank-- == 0) return {d.poses[p], m};
    }
    return {d.poses[p], ActuatingMode::from_number(1)};
}

/// An end of the path in `mode`, preceded (start) or followed (goal) by a switch into a
/// required mode when `mode` is not one.
void add_end(std::vector<Waypoint>& w, const Pose& pose, ActuatingMode mode, ModeSet required, bool start) {
    if (required.contains(mode)) {
        w.push_back({pose, mode});
        return;
    }
    if (start) {
        w.push_back({pose, first_mode(required)});
        w.push_back({pose, mode});
    } else {
        w.push_back({pose, mode});
        w.push_back({pose, first_mode(required)});
    }
}

detail::PlannerRun search(const PreparedRoadmap::Data& d, const ModeEvaluator& evaluator, const RoadmapQuery& q,
                          ModeSet start_modes, ModeSet goal_modes) {
    detail::PlannerRun run;
    const double rho = d.settings.mechanism.characteristic_length();
    const double sc = q.switch_cost;
    const std::vector<Join> from = joins(d, evaluator, q.start, start_modes, sc);
    const std::vector<Join> to = joins(d, evaluator, q.goal, goal_modes, sc);

    const std::size_t n = d.offsets.back();
    std::vector<double> dist(n, kInfinity);
    std::vector<std::uint32_t> pred(n);
    for (std::size_t v = 0; v < n; ++v) pred[v] = static_cast<std::uint32_t>(v);
    // A* as Dijkstra on reduced costs w + h(v) - h(u), h = the metric distance to the
    // goal: a lower bound of any remaining cost (a metric, switches cost >= 0), so the
    // reduced costs are >= 0 and dist holds f = g + h.
    std::vector<double> h(n, -1.0);
    const auto heuristic = [&](std::size_t v) {
        if (h[v] < 0.0) h[v] = pose_distance(d.poses[d.vertex_pose[v]], q.goal, rho);
        return h[v];
    };
    std::vector<ActuatingMode> start_join(n, ActuatingMode::from_number(1));
    std::vector<std::uint32_t> sources;
    for (const Join& j : from) {
        const double f = j.cost + heuristic(j.vertex);
        if (f < dist[j.vertex]) {
            if (dist[j.vertex] == kInfinity) sources.push_back(j.vertex);
            dist[j.vertex] = f;
            start_join[j.vertex] = j.mode;
        }
    }
    // The goal side: the cost from each joined vertex to the goal.
    std::vector<double> to_goal(n, kInfinity);
    for (const Join& j : to) to_goal[j.vertex] = std::min(to_goal[j.vertex], j.cost);
    // The direct motion first: its cost bounds the search.
    double best = kInfinity;
    std::size_t best_vertex = n;
    const ModeSet direct_modes =
        motion::motion_valid_modes(evaluator, q.start, q.goal, evaluator.valid_modes(q.start) | start_modes,
                                   rho, d.settings.check_step);
    std::optional<ActuatingMode> direct;
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!direct_modes.contains(m) || !(evaluator.valid_modes(q.goal) | goal_modes).contains(m)) continue;
        const double cost = pose_distance(q.start, q.goal, rho) + (start_modes.contains(m) ? 0.0 : sc) +
                            (goal_modes.contains(m) ? 0.0 : sc);
        if (cost < best) {
            best = cost;
            direct = m;
        }
    }
    if (!sources.empty()) {
        const auto weight = boost::make_function_property_map<PreparedGraph::edge_descriptor, double>(
            [&](const PreparedGraph::edge_descriptor& e) {
                const GraphEdge& g = d.graph[e];
                if (g.length == kSwitchArc) return sc;  // same pose: h does not change
                // Rounding can take a reduced cost of a tight edge a hair below 0.
                const std::size_t u = boost::source(e, d.graph), v = boost::target(e, d.graph);
                return std::max(0.0, g.length + heuristic(v) - heuristic(u));
            });
        try {
            boost::dijkstra_shortest_paths_no_init(
                d.graph, sources.begin(), sources.end(), pred.data(), dist.data(), weight,
                boost::get(boost::vertex_index, d.graph), std::less<double>(), std::plus<double>(), 0.0,
                GoalVisitor{{}, dist.data(), h.data(), to_goal.data(), &best, &best_vertex});
        } catch (const SearchDone&) {
        }
    }
    const Join* best_to = nullptr;
    for (const Join& j : to)
        if (j.vertex == best_vertex && (best_to == nullptr || j.cost < best_to->cost)) best_to = &j;
    if (best_to != nullptr) direct.reset();  // the roadmap path beat the direct motion

    if (best == kInfinity) {
        run.reason = "the roadmap (" + std::to_string(d.poses.size()) + " poses) joins no path from start to goal";
        return run;
    }
    std::vector<Waypoint> w;
    if (direct) {
        add_end(w, q.start, *direct, start_modes, true);
        add_end(w, q.goal, *direct, goal_modes, false);
    } else {
        std::vector<std::uint32_t> chain;
        for (std::uint32_t v = best_to->vertex;; v = pred[v]) {
            chain.push_back(v);
            if (pred[v] == v) break;
        }
        std::reverse(chain.begin(), chain.end());
        add_end(w, q.start, start_join[chain.front()], start_modes, true);
        for (const std::uint32_t v : chain) w.push_back(waypoint_of(d, v));
        add_end(w, q.goal, best_to->mode, goal_modes, false);
    }
    run.path.waypoints = std::move(w);
    run.solved = true;
    return run;
}

}  // namespace

PlanResult PreparedRoadmap::plan(const RoadmapQuery& query) const {
    query.validate();
    const auto t0 = std::chrono::steady_clock::now();
    const Data& d = *data_;
    PlanRequest request;
    request.start = query.start;
    request.goal = query.goal;
    request.start_mode = query.start_mode;
    request.goal_mode = query.goal_mode;
    request.seed = query.seed;
    request.settings = d.settings;
    request.settings.switch_cost = query.switch_cost;
    request.max_memory_mb = std::max(kMinMemoryBudgetMb, d.stats.memory_mb);
    request.validate_values();
    const ModeSet start_modes = detail::endpoint_modes("start", query.start, query.start_mode, request.settings);
    const ModeSet goal_modes = detail::endpoint_modes("goal", query.goal, query.goal_mode, request.settings);

    const ModeEvaluator evaluator = request.settings.planning_evaluator();
    detail::PlannerRun run = search(d, evaluator, query, start_modes, goal_modes);
    run.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.time_to_first_s = run.solved ? run.planning_time_s : -1.0;
    run.memory_mb = d.stats.memory_mb;
    return detail::finish(request, "roadmap", run, start_modes, goal_modes, query.simplify);
}

}  // namespace vam::planner
