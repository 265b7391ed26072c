// PreparedRoadmap::plan(): join the ends, search, finish as plan() does.

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "planner_internal.hpp"
#include "prepared_roadmap_data.hpp"
#include "prepared_roadmap_graph.hpp"
#include "vam/path/screened_motion.hpp"
#include "vam/base/error.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/path/simplify.hpp"

namespace vam::planner {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A way onto (or off) the roadmap from an end pose: a nearby roadmap pose and the modes
/// valid at both. The motion between them is checked lazily, the first time a search's
/// best path uses it, in all those modes at once (the motion check of a plan); most
/// candidates are never checked, since a search's best path uses only one per end.
struct Candidate {
    std::uint32_t pose;
    double length;
    ModeSet modes;  ///< before the check: valid at both ends; after: the modes the motion passes in
    bool checked;
};

struct End {
    Pose pose;
    ModeSet required;  ///< the modes the path may start (end) in; another one costs a switch here
    std::vector<Candidate> candidates;

    /// The candidate joining roadmap pose `p`.
    Candidate& at(std::uint32_t p) {
        return *std::find_if(candidates.begin(), candidates.end(), [p](const Candidate& c) { return c.pose == p; });
    }
};

End end_candidates(const PreparedRoadmap::Data& d, const ModeEvaluator& evaluator, const Pose& pose,
                   ModeSet required) {
    End end{pose, required, {}};
    if (d.poses.empty()) return end;
    const ModeSet at_end = evaluator.valid_modes(pose) | required;
    std::vector<PoseTree::Near> near;
    // Four times the build's neighbours: a query pose has no later samples to join it,
    // and where the valid region near an end is narrow in a mode (pegs s05: mode 3 at the
    // goal) only a farther pose joins it; unused candidates are never checked (lazy).
    d.nearest.nearest(d.poses, pose, 4 * static_cast<std::size_t>(d.neighbours), near);
    for (const auto& [distance, p] : near) {
        const ModeSet modes = at_end & ModeSet(d.modes[p]);
        if (!modes.empty()) end.candidates.push_back({p, distance, modes, false});
    }
    return end;
}

void check_candidate(const PreparedRoadmap::Data& d, const ModeEvaluator& evaluator, const Pose& end, Candidate& c) {
    if (c.checked) return;
    c.modes = motion::screened_motion_valid_modes(evaluator, end, d.poses[c.pose], c.modes,
                                                  d.settings.mechanism.characteristic_length(), d.settings.check_step);
    c.checked = true;
}

/// Per-thread search arrays, one entry per vertex (h: per pose), kept between queries so
/// that a query neither allocates nor clears anything in proportion to the roadmap: an
/// entry counts only when its stamp is the current search's (or query's), else it reads
/// as unreached.
struct Scratch {
    std::vector<double> dist, to_goal, h;
    std::vector<std::uint32_t> pred, stamp, h_stamp;
    std::vector<boost::default_color_type> color;
    std::vector<std::uint32_t> sources;
    std::uint32_t search = 0, query = 0;

    void begin_query(std::size_t vertices, std::size_t poses) {
        if (stamp.size() != vertices) {
            dist.resize(vertices);
            to_goal.resize(vertices);
            pred.resize(vertices);
            color.resize(vertices);
            stamp.assign(vertices, 0);
            search = 0;
        }
        if (h_stamp.size() != poses) {
            h.resize(poses);
            h_stamp.assign(poses, 0);
            query = 0;
        }
        if (++query == 0) {  // wrapped: forget every stamp
            std::fill(h_stamp.begin(), h_stamp.end(), 0);
            query = 1;
        }
    }
    void begin_search() {
        if (++search == 0) {
            std::fill(stamp.begin(), stamp.end(), 0);
            search = 1;
        }
        sources.clear();
    }
    bool reached(std::uint32_t v) const { return stamp[v] == search; }
    void touch(std::uint32_t v) {
        if (stamp[v] == search) return;
        stamp[v] = search;
        dist[v] = kInfinity;
        to_goal[v] = kInfinity;
        pred[v] = v;
        color[v] = boost::white_color;
    }
};

/// Property maps over the scratch for Boost's Dijkstra: what a search has not touched
/// reads as infinitely far and white. Not iterator_property_maps over the arrays: the
/// first write of a search to an entry stamps it and resets its other arrays (touch),
/// which is what keeps a query from clearing anything in proportion to the roadmap.
/// boost::property_traits reads the nested types.
template <class Value>
struct ScratchMap {
    using key_type = std::uint32_t;
    using value_type = Value;
    using reference = Value;
    using category = boost::read_write_property_map_tag;
    Scratch* s;
};
struct DistanceMap : ScratchMap<double> {};
struct ColorMap : ScratchMap<boost::default_color_type> {};
struct PredecessorMap : ScratchMap<std::uint32_t> {};

double get(const DistanceMap& m, std::uint32_t v) { return m.s->reached(v) ? m.s->dist[v] : kInfinity; }
void put(const DistanceMap& m, std::uint32_t v, double x) {
    m.s->touch(v);
    m.s->dist[v] = x;
}
boost::default_color_type get(const ColorMap& m, std::uint32_t v) {
    return m.s->reached(v) ? m.s->color[v] : boost::white_color;
}
void put(const ColorMap& m, std::uint32_t v, boost::default_color_type c) {
    m.s->touch(v);
    m.s->color[v] = c;
}
[[maybe_unused]] std::uint32_t get(const PredecessorMap& m, std::uint32_t v) { return m.s->reached(v) ? m.s->pred[v] : v; }
void put(const PredecessorMap& m, std::uint32_t v, std::uint32_t p) {
    m.s->touch(v);
    m.s->pred[v] = p;
}

/// The A* heuristic h(v): the metric distance from v's pose to the goal, plus one switch
/// cost when v's mode is not one the path may end in (some switch is then still ahead,
/// on the roadmap or at the goal). Both terms are lower bounds of what remains, and h
/// is consistent: along a motion the mode term is constant and the metric obeys the
/// triangle inequality; across a switch (cost sc) the mode term changes by at most sc.
struct Heuristic {
    const PreparedRoadmap::Data* d;
    Scratch* s;
    Pose goal;
    double rho, sc;
    std::uint8_t goal_bits;

    double pose_part(std::uint32_t p) const {
        if (s->h_stamp[p] != s->query) {
            s->h_stamp[p] = s->query;
            s->h[p] = pose_distance(d->poses[p], goal, rho);
        }
        return s->h[p];
    }
    double mode_part_of_bit(std::uint8_t bit) const { return (goal_bits >> bit) & 1u ? 0.0 : sc; }
    double operator()(std::uint32_t v) const {
        const PreparedRoadmap::Data::VertexAt at = d->at(v);
        return pose_part(at.pose) + mode_part_of_bit(at.bit);
    }
};

struct SearchDone {};

/// Ends the search once the next vertex's f = g + h is at least the best path to the
/// goal found so far: h is a lower bound of what remains, so no later vertex does better.
/// The distances are f (the reduced costs below); to_goal holds the goal joins' costs.
struct GoalVisitor : boost::default_dijkstra_visitor {
    const Heuristic* h;
    double* best;
    std::size_t* best_vertex;
    template <class Graph>
    void examine_vertex(std::uint32_t u, const Graph&) const {
        const Scratch& s = *h->s;
        if (s.dist[u] >= *best) throw SearchDone{};
        const double cost = s.dist[u] - (*h)(u) + s.to_goal[u];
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

/// The pose of a vertex and its mode.
std::uint32_t pose_of(const PreparedRoadmap::Data& d, std::uint32_t v) { return d.at(v).pose; }
ActuatingMode mode_of(const PreparedRoadmap::Data& d, std::uint32_t v) { return ActuatingMode::from_number(d.at(v).bit + 1); }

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

/// The best path through the roadmap: its vertices from the start join to the goal join
/// (empty when there is none), and its cost. Joins not yet checked count as valid.
struct Found {
    std::vector<std::uint32_t> chain;
    double cost = kInfinity;
};

Found search_once(const PreparedRoadmap::Data& d, const End& start, const End& goal, const Heuristic& h,
                  double bound, Scratch& s) {
    const std::size_t n = d.vertex_count();
    const double sc = h.sc;
    s.begin_search();
    // A* as Dijkstra on reduced costs w + h(v) - h(u): h is consistent, so the reduced
    // costs are >= 0, and the distances hold f = g + h.
    for (const Candidate& c : start.candidates) {
        for (const ActuatingMode& m : all_actuating_modes()) {
            if (!c.modes.contains(m)) continue;
            const std::uint32_t v = d.vertex(c.pose, m);
            const double f = c.length + (start.required.contains(m) ? 0.0 : sc) + h(v);
            s.touch(v);
            if (f < s.dist[v]) {
                if (s.dist[v] == kInfinity) s.sources.push_back(v);
                s.dist[v] = f;
            }
        }
    }
    for (const Candidate& c : goal.candidates) {
        for (const ActuatingMode& m : all_actuating_modes()) {
            if (!c.modes.contains(m)) continue;
            const std::uint32_t v = d.vertex(c.pose, m);
            s.touch(v);
            s.to_goal[v] = std::min(s.to_goal[v], c.length + (goal.required.contains(m) ? 0.0 : sc));
        }
    }
    double best = bound;
    std::size_t best_vertex = n;
    if (!s.sources.empty()) {
        const auto weight =
            boost::make_function_property_map<PreparedArc, double>([&](const PreparedArc& e) {
                const double length = e.length;
                if (length == kSwitchArc)  // same pose
                    return sc + h.mode_part_of_bit(e.target_bit) - h.mode_part_of_bit(e.source_bit);
                // Rounding can take a reduced cost of a tight edge a hair below 0.
                return std::max(0.0, length + h.pose_part(e.target_pose) - h.pose_part(e.source_pose));
            });
        try {
            boost::dijkstra_shortest_paths_no_init(PreparedGraph{&d}, s.sources.begin(), s.sources.end(),
                                                   PredecessorMap{&s}, DistanceMap{&s}, weight,
                                                   boost::typed_identity_property_map<std::uint32_t>(),
                                                   std::less<double>(), std::plus<double>(), 0.0,
                                                   GoalVisitor{{}, &h, &best, &best_vertex}, ColorMap{&s});
        } catch (const SearchDone&) {
        }
    }
    Found found;
    if (best_vertex == n) return found;
    found.cost = best;
    for (std::uint32_t v = static_cast<std::uint32_t>(best_vertex);; v = s.pred[v]) {
        found.chain.push_back(v);
        if (s.pred[v] == v) break;
    }
    std::reverse(found.chain.begin(), found.chain.end());
    return found;
}

/// Lazy checks of the joins: search with every candidate join counted as valid, check
/// the two the best path uses, and search again while one of them failed. After this
/// many rounds every remaining candidate is checked at once (a scene can reject many
/// joins; each round is a search).
constexpr int kLazyRounds = 6;

/// The simplifier's effort on a roadmap path: the greedy shortcuts and corner cutting
/// (1 pass a round) over up to 4 rounds, no random shortcuts, 8 candidate poses per
/// switch. A roadmap path is already the best through a dense graph; what it loses is
/// at its corners, where it bends around what a straight shortcut cannot pass, and the
/// cuts there check only short motions. Deterministic. On the committed queries this
/// keeps the cost at the 1 s anytime plan's (median) at a query's time (BENCHMARKS.md).
SimplifyOptions query_simplify_options() {
    SimplifyOptions o;
    o.random_shortcuts = 0;
    o.rounds = 4;
    o.corner_passes = 1;
    o.switch_samples = 8;
    return o;
}
const SimplifyOptions kQuerySimplify = query_simplify_options();

detail::PlannerRun search(const PreparedRoadmap::Data& d, const ModeEvaluator& evaluator, const PlanRequest& q,
                          ModeSet start_modes, ModeSet goal_modes) {
    detail::PlannerRun run;
    const double rho = d.settings.mechanism.characteristic_length();
    const double sc = q.settings.switch_cost;
    End start = end_candidates(d, evaluator, q.start, start_modes);
    End goal = end_candidates(d, evaluator, q.goal, goal_modes);

    // The direct motion first: its cost bounds the search.
    double direct_cost = kInfinity;
    std::optional<ActuatingMode> direct;
    const ModeSet direct_modes =
        motion::screened_motion_valid_modes(evaluator, q.start, q.goal, evaluator.valid_modes(q.start) | start_modes,
                                            rho, d.settings.check_step);
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!direct_modes.contains(m) || !(evaluator.valid_modes(q.goal) | goal_modes).contains(m)) continue;
        const double cost = pose_distance(q.start, q.goal, rho) + (start_modes.contains(m) ? 0.0 : sc) +
                            (goal_modes.contains(m) ? 0.0 : sc);
        if (cost < direct_cost) {
            direct_cost = cost;
            direct = m;
        }
    }

    thread_local Scratch scratch;
    scratch.begin_query(d.vertex_count(), d.poses.size());  // the goal is fixed: h holds across rounds
    const Heuristic h{&d, &scratch, q.goal, rho, sc, goal_modes.bits()};
    Found found;
    for (int round = 0;; ++round) {
        if (round == kLazyRounds) {
            for (Candidate& c : start.candidates) check_candidate(d, evaluator, q.start, c);
            for (Candidate& c : goal.candidates) check_candidate(d, evaluator, q.goal, c);
        }
        found = search_once(d, start, goal, h, direct_cost, scratch);
        if (found.chain.empty()) break;
        Candidate& first = start.at(pose_of(d, found.chain.front()));
        Candidate& last = goal.at(pose_of(d, found.chain.back()));
        if (first.checked && last.checked) break;  // both joins passed their checks
        check_candidate(d, evaluator, q.start, first);
        check_candidate(d, evaluator, q.goal, last);
        if (first.modes.contains(mode_of(d, found.chain.front())) && last.modes.contains(mode_of(d, found.chain.back())))
            break;
    }
    if (found.chain.empty() && !direct) {
        run.reason = "the roadmap (" + std::to_string(d.poses.size()) + " poses) joins no path from start to goal";
        return run;
    }
    std::vector<Waypoint> w;
    if (found.chain.empty()) {
        add_end(w, q.start, *direct, start_modes, true);
        add_end(w, q.goal, *direct, goal_modes, false);
    } else {
        add_end(w, q.start, mode_of(d, found.chain.front()), start_modes, true);
        for (const std::uint32_t v : found.chain) w.push_back({d.poses[pose_of(d, v)], mode_of(d, v)});
        add_end(w, q.goal, mode_of(d, found.chain.back()), goal_modes, false);
    }
    run.path.waypoints = std::move(w);
    run.solved = true;
    return run;
}

}  // namespace

PlanRequest PreparedRoadmap::request() const {
    PlanRequest r;
    r.settings = data_->settings;
    return r;
}

PlanResult PreparedRoadmap::plan(const PlanQuery& query, double switch_cost) const {
    PlanRequest r = request();
    static_cast<PlanQuery&>(r) = query;
    r.settings.switch_cost = switch_cost;
    return plan(r);
}

PlanResult PreparedRoadmap::plan(const PlanRequest& query) const {
    query.validate();
    const auto t0 = std::chrono::steady_clock::now();
    const Data& d = *data_;
    // The roadmap is the planner: a request that asks for another, or for settings the
    // roadmap was not built for, would get an answer to another question.
    if (!query.along.empty()) throw_invalid("along", "a given pose path is scheduled with plan(), not on a roadmap");
    if (query.planner != PlannerKind::Vamrm)
        throw_invalid("planner", "does not go with a prepared roadmap (the roadmap is the planner)");
    if (!query.planner_params.empty())
        throw_invalid("planner_params." + query.planner_params.begin()->first, "does not go with a prepared roadmap");
    if (query.objective == Objective::Clearance)
        throw_invalid("objective", "only length and duration go with a prepared roadmap");
    if (!(query.settings.modes == ModeSet::all()))
        throw_invalid("settings.modes", "a prepared roadmap is built over every actuating mode");
    if (query.settings.payload_wrench)
        throw_invalid("settings.payload_wrench", "a prepared roadmap is built without a payload wrench");
    // Its motions were checked without a deflection bound, and the final re-check would
    // only refuse the paths that break it: a bound would turn solvable queries into
    // failures rather than find the paths within it.
    if (query.settings.max_deflection)
        throw_invalid("settings.max_deflection", "a prepared roadmap is built without a deflection bound");
    const std::string other = difference(query.settings);
    if (!other.empty()) throw_invalid("settings", other);
    PlanRequest request = query;
    request.settings = d.settings;
    request.settings.switch_cost = query.settings.switch_cost;
    request.settings.process_wrench = query.settings.process_wrench;  // reported only, without a bound
    request.max_memory_mb = std::max(kMinMemoryBudgetMb, d.stats.memory_mb);
    const ModeSet start_modes = detail::endpoint_modes("start", query.start, query.start_mode, request.settings);
    const ModeSet goal_modes = detail::endpoint_modes("goal", query.goal, query.goal_mode, request.settings);
    if (query.objective == Objective::Duration) {
        // The roadmap's own search is by length: its candidates are the length plans of
        // the sweep (docs/planner.md, "Plans chosen by duration").
        return detail::plan_by_duration(request, [this](const PlanRequest& r) { return plan(r); }, nullptr);
    }

    const ModeEvaluator evaluator = request.settings.planning_evaluator();
    detail::PlannerRun run = search(d, evaluator, request, start_modes, goal_modes);
    if (run.solved && query.simplify) {
        // The simplifier with a query's effort (kQuerySimplify); finish() re-checks its
        // path and falls back to the raw one if that fails.
        SimplifyOptions o = kQuerySimplify;
        o.seed = query.seed;
        run.improvements.push_back(simplify_path(request.settings, run.path, o));
    }
    run.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.time_to_first_s = run.solved ? run.planning_time_s : -1.0;
    run.memory_mb = d.stats.memory_mb;
    return detail::finish(request, "roadmap", run, start_modes, goal_modes, query.simplify);
}

}  // namespace vam::planner
