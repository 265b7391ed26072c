#include "vam/base/number_text.hpp"
#include "vam/planner/lattice.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <boost/graph/astar_search.hpp>
#include <boost/property_map/property_map.hpp>

#include "vam/base/deadline.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/path/angle.hpp"

namespace vam::planner {
namespace {

using Vertex = std::uint32_t;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct LatticeEdge {
    Vertex source = 0, target = 0;
    double weight = 0.0;
    friend bool operator==(const LatticeEdge& a, const LatticeEdge& b) {
        return a.source == b.source && a.target == b.target && a.weight == b.weight;
    }
    friend bool operator!=(const LatticeEdge& a, const LatticeEdge& b) { return !(a == b); }
};

class LatticeSearch;
/// The implicit graph handed to Boost's A*: vertices are created as A* reaches them.
struct LatticeGraph {
    LatticeSearch* search;
};

}  // namespace
}  // namespace vam::planner

namespace boost {
template <>
struct graph_traits<vam::planner::LatticeGraph> {
    using vertex_descriptor = vam::planner::Vertex;
    using edge_descriptor = vam::planner::LatticeEdge;
    using directed_category = directed_tag;
    using edge_parallel_category = allow_parallel_edge_tag;
    using traversal_category = incidence_graph_tag;
    using out_edge_iterator = std::vector<vam::planner::LatticeEdge>::const_iterator;
    using degree_size_type = std::size_t;
    using vertices_size_type = std::size_t;
    using edges_size_type = std::size_t;
    using in_edge_iterator = void;
    using vertex_iterator = void;
    using edge_iterator = void;
    using adjacency_iterator = void;
    static vertex_descriptor null_vertex() { return std::numeric_limits<vertex_descriptor>::max(); }
};
}  // namespace boost

namespace vam::planner {
namespace {

/// Per-vertex storage of the search as a Boost property map; grows with the graph.
template <class T>
struct GrowingMap {
    using key_type = Vertex;
    using value_type = T;
    using reference = T;
    using category = boost::read_write_property_map_tag;
    std::vector<T>* values;
    friend T get(const GrowingMap& m, Vertex v) { return (*m.values)[v]; }
    friend void put(const GrowingMap& m, Vertex v, const T& value) { (*m.values)[v] = value; }
};

struct EdgeWeight {
    using key_type = LatticeEdge;
    using value_type = double;
    using reference = double;
    using category = boost::readable_property_map_tag;
    friend double get(const EdgeWeight&, const LatticeEdge& e) { return e.weight; }
};

struct Found {};
struct OutOfBudget {};
struct OutOfMemory {};
struct OutOfTime {};
struct Cancelled {};
using Clock = std::chrono::steady_clock;

// Bytes per lattice vertex (its key, hash-map entry, A* distance, cost, predecessor and
// colour, queue slot) and per cache entry (an unordered_map node and its bucket),
// 64-bit glibc; measured against the peak resident set on the committed queries.
constexpr std::size_t kLatticeVertexBytes = 120;
constexpr std::size_t kLatticeCacheBytes = 48;

ModeSet only(ActuatingMode m) {
    ModeSet s;
    s.insert(m);
    return s;
}

class LatticeSearch {
public:
    LatticeSearch(const PlanningSettings& settings, const Pose& start, const Pose& goal, const LatticeOptions& opt)
        : settings_(settings), opt_(opt), evaluator_(settings.planning_evaluator()),
          rho_(settings.mechanism.characteristic_length()), start_(start), goal_(goal) {
        const Box2 box = settings.mechanism.reachable_box();
        memory_budget_ = static_cast<std::size_t>(opt.max_memory_mb * 1e6);
        if (opt.time_limit_s > 0.0) deadline_ = Deadline::after(opt.time_limit_s);
        h_ = opt.xy_resolution;
        x0_ = box.lo.x();
        y0_ = box.lo.y();
        nx_ = static_cast<int>(std::floor((box.hi.x() - box.lo.x()) / h_)) + 1;
        ny_ = static_cast<int>(std::floor((box.hi.y() - box.lo.y()) / h_)) + 1;
        nk_ = static_cast<int>(std::lround(360.0 / opt.phi_resolution_deg));
        hphi_ = 2.0 * kPi / nk_;
        special_ = static_cast<std::uint64_t>(nx_) * ny_ * nk_ * 8;
        start_valid_ = evaluator_.valid_modes(start);
        goal_valid_ = evaluator_.valid_modes(goal);
        start_allowed_ = opt.start_mode ? start_valid_ & only(*opt.start_mode) : start_valid_;
        goal_allowed_ = opt.goal_mode ? goal_valid_ & only(*opt.goal_mode) : goal_valid_;
        for (std::uint64_t p : near_nodes(goal)) goal_nodes_.insert(p);
    }

    LatticeResult run();

    const std::vector<LatticeEdge>& out_edges(Vertex v);
    double heuristic(Vertex v) const;
    void examine(Vertex v) {
        if (keys_[v] == special_ + 17) throw Found{};
        if (++expanded_ > opt_.max_expansions) throw OutOfBudget{};
        if (memory_bytes() > memory_budget_) throw OutOfMemory{};
        if (opt_.time_limit_s > 0.0 && expanded_ % 32 == 0 && deadline_.expired()) throw OutOfTime{};
        if (opt_.cancel && expanded_ % 32 == 0 && opt_.cancel->load(std::memory_order_relaxed)) throw Cancelled{};
    }
    std::size_t memory_bytes() const {
        return keys_.size() * kLatticeVertexBytes +
               (node_cache_.size() + edge_cache_.size() + goal_link_.size()) * kLatticeCacheBytes;
    }

    std::vector<double> dist_, cost_;
    std::vector<Vertex> pred_;
    std::vector<boost::default_color_type> color_;

private:
    struct Node {
        int kind;  // 0 lattice, 1 start, 2 goal, 3 source, 4 sink
        std::uint64_t pose_key;
        int mode;  // 1..8 (0 for source and sink)
    };
    Node decode(std::uint64_t key) const {
        if (key < special_) return Node{0, key / 8, static_cast<int>(key % 8) + 1};
        const std::uint64_t s = key - special_;
        if (s < 16) return Node{s < 8 ? 1 : 2, 0, static_cast<int>(s % 8) + 1};
        return Node{s == 16 ? 3 : 4, 0, 0};
    }
    Vertex id(std::uint64_t key) {
        auto [it, inserted] = ids_.try_emplace(key, static_cast<Vertex>(keys_.size()));
        if (inserted) {
            keys_.push_back(key);
            dist_.push_back(kInf);
            cost_.push_back(kInf);
            pred_.push_back(it->second);
            color_.push_back(boost::white_color);
        }
        return it->second;
    }
    std::uint64_t pose_key(int i, int j, int k) const {
        return (static_cast<std::uint64_t>(i) * ny_ + j) * nk_ + k;
    }
    void indices(std::uint64_t p, int& i, int& j, int& k) const {
        k = static_cast<int>(p % nk_);
        j = static_cast<int>((p / nk_) % ny_);
        i = static_cast<int>(p / nk_ / ny_);
    }
    Pose lattice_pose(std::uint64_t p) const {
        int i, j, k;
        indices(p, i, j, k);
        return Pose{x0_ + i * h_, y0_ + j * h_, (k <= nk_ / 2 ? k : k - nk_) * hphi_};
    }
    Pose pose_of(const Node& n) const {
        return n.kind == 0 ? lattice_pose(n.pose_key) : n.kind == 2 ? goal_ : start_;
    }
    // Lattice nodes within connect_radius cells of a pose, along each axis.
    std::vector<std::uint64_t> near_nodes(const Pose& q) const {
        std::vector<std::uint64_t> out;
        const int r = opt_.connect_radius;
        const int i0 = static_cast<int>(std::floor((q.x - x0_) / h_));
        const int j0 = static_cast<int>(std::floor((q.y - y0_) / h_));
        const int k0 = static_cast<int>(std::floor(wrap_angle(q.phi) / hphi_));
        for (int i = i0 - r + 1; i <= i0 + r; ++i)
            for (int j = j0 - r + 1; j <= j0 + r; ++j)
                for (int k = k0 - r + 1; k <= k0 + r; ++k)
                    if (i >= 0 && i < nx_ && j >= 0 && j < ny_) out.push_back(pose_key(i, j, ((k % nk_) + nk_) % nk_));
        return out;
    }
    ModeSet node_modes(std::uint64_t p) {
        auto it = node_cache_.find(p);
        if (it != node_cache_.end()) return ModeSet(it->second);
        const ModeSet s = evaluator_.valid_modes(lattice_pose(p));
        node_cache_.emplace(p, s.bits());
        return s;
    }
    ModeSet motion_modes(const Pose& a, const Pose& b, ModeSet candidates) {
        ++motion_checks_;
        return motion::motion_valid_modes(evaluator_, a, b, candidates, rho_, settings_.check_step);
    }
    // Motion between neighbouring nodes, checked once for every mode valid at both.
    ModeSet edge_modes(std::uint64_t p, std::uint64_t q, int dir) {
        const std::uint64_t key = (p < q ? p : q) * 32 + static_cast<std::uint64_t>(p < q ? dir : 25 - dir);
        auto it = edge_cache_.find(key);
        if (it != edge_cache_.end()) return ModeSet(it->second);
        const ModeSet s = motion_modes(lattice_pose(std::min(p, q)), lattice_pose(std::max(p, q)),
                                       node_modes(p) & node_modes(q));
        edge_cache_.emplace(key, s.bits());
        return s;
    }
    ModeSet goal_link(std::uint64_t p) {
        auto it = goal_link_.find(p);
        if (it != goal_link_.end()) return ModeSet(it->second);
        const ModeSet s = motion_modes(lattice_pose(p), goal_, node_modes(p) & goal_valid_);
        goal_link_.emplace(p, s.bits());
        return s;
    }
    void ensure_start_links() {
        if (start_links_done_) return;
        start_links_done_ = true;
        for (std::uint64_t p : near_nodes(start_))
            start_links_.emplace_back(p, motion_modes(start_, lattice_pose(p), node_modes(p) & start_valid_));
        direct_ = motion_modes(start_, goal_, start_valid_ & goal_valid_);
    }
    void push(Vertex from, std::uint64_t to_key, double w) { buffer_.push_back(LatticeEdge{from, id(to_key), w}); }
    void push_switches(Vertex v, std::uint64_t base, ModeSet valid, ActuatingMode m) {
        for (ActuatingMode o : all_actuating_modes())
            if (o != m && valid.contains(o)) push(v, base + (o.number() - 1), settings_.switch_cost);
    }
    ModePath extract_path(Vertex sink);
    std::string resolution_text() const {
        char text[64];
        std::snprintf(text, sizeof text, "spacing %g, %g deg", opt_.xy_resolution, opt_.phi_resolution_deg);
        return text;
    }

    const PlanningSettings& settings_;
    const LatticeOptions& opt_;
    ModeEvaluator evaluator_;
    double rho_;
    Pose start_, goal_;
    double h_, x0_, y0_, hphi_;
    int nx_, ny_, nk_;
    std::uint64_t special_;
    ModeSet start_valid_, goal_valid_, start_allowed_, goal_allowed_, direct_;
    std::unordered_set<std::uint64_t> goal_nodes_;
    std::vector<std::pair<std::uint64_t, ModeSet>> start_links_;
    bool start_links_done_ = false;
    std::unordered_map<std::uint64_t, Vertex> ids_;
    std::vector<std::uint64_t> keys_;
    std::unordered_map<std::uint64_t, std::uint8_t> node_cache_, edge_cache_, goal_link_;
    // One buffer: Boost's A* finishes iterating a vertex's out-edges before it asks
    // for the next vertex's.
    std::vector<LatticeEdge> buffer_;
    std::size_t expanded_ = 0, motion_checks_ = 0;
    std::size_t memory_budget_ = 0;
    Deadline deadline_;

    friend LatticeResult plan_lattice(const PlanningSettings&, const Pose&, const Pose&, const LatticeOptions&);
};

std::pair<std::vector<LatticeEdge>::const_iterator, std::vector<LatticeEdge>::const_iterator> out_edges(
    Vertex v, const LatticeGraph& g) {
    const auto& e = g.search->out_edges(v);
    return {e.begin(), e.end()};
}
std::size_t out_degree(Vertex v, const LatticeGraph& g) { return g.search->out_edges(v).size(); }
Vertex source(const LatticeEdge& e, const LatticeGraph&) { return e.source; }
Vertex target(const LatticeEdge& e, const LatticeGraph&) { return e.target; }

const std::vector<LatticeEdge>& LatticeSearch::out_edges(Vertex v) {
    buffer_.clear();
    const Node n = decode(keys_[v]);
    const ActuatingMode m = n.mode > 0 ? ActuatingMode::from_number(n.mode) : ActuatingMode();
    switch (n.kind) {
        case 3:  // source: the allowed start modes
            for (ActuatingMode o : all_actuating_modes())
                if (start_allowed_.contains(o)) push(v, special_ + (o.number() - 1), 0.0);
            break;
        case 1:  // start in mode m
            ensure_start_links();
            push_switches(v, special_, start_valid_, m);
            for (const auto& [p, modes] : start_links_)
                if (modes.contains(m)) push(v, p * 8 + (n.mode - 1), pose_distance(start_, lattice_pose(p), rho_));
            if (direct_.contains(m)) push(v, special_ + 8 + (n.mode - 1), pose_distance(start_, goal_, rho_));
            break;
        case 2:  // goal in mode m
            push_switches(v, special_ + 8, goal_valid_, m);
            if (goal_allowed_.contains(m)) push(v, special_ + 17, 0.0);
            break;
        case 0: {  // lattice node
            const std::uint64_t p = n.pose_key;
            push_switches(v, p * 8, node_modes(p), m);
            int i, j, k;
            indices(p, i, j, k);
            const Pose here = lattice_pose(p);
            int dir = 0;
            for (int di = -1; di <= 1; ++di)
                for (int dj = -1; dj <= 1; ++dj)
                    for (int dk = -1; dk <= 1; ++dk) {
                        if (di == 0 && dj == 0 && dk == 0) continue;
                        const int d = dir++;
                        const int ii = i + di, jj = j + dj, kk = (k + dk + nk_) % nk_;
                        if (ii < 0 || ii >= nx_ || jj < 0 || jj >= ny_) continue;
                        const std::uint64_t q = pose_key(ii, jj, kk);
                        if (!node_modes(q).contains(m) || !edge_modes(p, q, d).contains(m)) continue;
                        push(v, q * 8 + (n.mode - 1), pose_distance(here, lattice_pose(q), rho_));
                    }
            if (goal_nodes_.count(p) && goal_link(p).contains(m))
                push(v, special_ + 8 + (n.mode - 1), pose_distance(here, goal_, rho_));
            break;
        }
        default:
            break;
    }
    return buffer_;
}

double LatticeSearch::heuristic(Vertex v) const {
    const Node n = decode(keys_[v]);
    if (n.kind == 4) return 0.0;
    double h = pose_distance(pose_of(n), goal_, rho_);
    // A fixed goal mode needs one more switch from any other mode: still a lower bound.
    if (opt_.goal_mode && n.mode > 0 && n.mode != opt_.goal_mode->number()) h += settings_.switch_cost;
    return h;
}

ModePath LatticeSearch::extract_path(Vertex sink) {
    std::vector<Node> nodes;
    for (Vertex v = pred_[sink]; decode(keys_[v]).kind != 3; v = pred_[v]) nodes.push_back(decode(keys_[v]));
    struct Item {
        Waypoint w;
        bool lattice;
        int i, j, k;
        std::array<int, 3> step;  // lattice step that reached it in the same mode
        int run;                  // lattice steps merged into the motion that reached it
    };
    std::vector<Item> out;
    for (auto n = nodes.rbegin(); n != nodes.rend(); ++n) {
        Item it{Waypoint{pose_of(*n), ActuatingMode::from_number(n->mode)}, n->kind == 0, 0, 0, 0, {0, 0, 0}, 0};
        if (it.lattice) indices(n->pose_key, it.i, it.j, it.k);
        if (it.lattice && !out.empty() && out.back().lattice && out.back().w.mode == it.w.mode &&
            !motion::same_pose(out.back().w.pose, it.w.pose)) {
            Item& last = out.back();
            int dk = it.k - last.k;
            if (dk > 1) dk -= nk_;
            if (dk < -1) dk += nk_;
            it.step = {it.i - last.i, it.j - last.j, dk};
            it.run = 1;
            // Collinear steps in one mode are one straight motion; the phi span of a
            // merged motion stays under 90 degrees so its shortest arc is the lattice's.
            if (last.run > 0 && last.step == it.step && (last.run + 1) * std::abs(dk) * hphi_ < kPi / 2) {
                it.run = last.run + 1;
                last = it;
                continue;
            }
        }
        out.push_back(it);
    }
    ModePath path;
    for (const Item& it : out) path.waypoints.push_back(it.w);
    return path;
}

LatticeResult LatticeSearch::run() {
    LatticeResult result;
    if (start_allowed_.empty())
        result.reason = opt_.start_mode ? "the start is not valid in mode " + std::to_string(opt_.start_mode->number())
                                        : "the start is valid in no actuating mode";
    else if (goal_allowed_.empty())
        result.reason = opt_.goal_mode ? "the goal is not valid in mode " + std::to_string(opt_.goal_mode->number())
                                       : "the goal is valid in no actuating mode";
    if (!result.reason.empty()) return result;

    LatticeGraph graph{this};
    const Vertex s = id(special_ + 16);
    dist_[s] = 0.0;
    cost_[s] = heuristic(s);
    struct Heuristic : boost::astar_heuristic<LatticeGraph, double> {
        LatticeSearch* search;
        double operator()(Vertex v) const { return search->heuristic(v); }
    } heuristic_fn;
    heuristic_fn.search = this;
    struct Visitor : boost::default_astar_visitor {
        LatticeSearch* search;
        void examine_vertex(Vertex v, const LatticeGraph&) const { search->examine(v); }
    } visitor;
    visitor.search = this;
    try {
        boost::astar_search_no_init(graph, s, heuristic_fn, visitor, GrowingMap<Vertex>{&pred_},
                                    GrowingMap<double>{&cost_}, GrowingMap<double>{&dist_}, EdgeWeight{},
                                    GrowingMap<boost::default_color_type>{&color_},
                                    boost::typed_identity_property_map<Vertex>(), std::less<double>(),
                                    boost::closed_plus<double>(kInf), kInf, 0.0);
        result.reason = "no path on the lattice (every reachable lattice state was searched)";
    } catch (const Found&) {
        result.solved = true;
        result.path = extract_path(ids_.at(special_ + 17));
        result.cost = result.path.cost(rho_, settings_.switch_cost);
    } catch (const OutOfBudget&) {
        result.reason = "search budget of " + std::to_string(opt_.max_expansions) + " expansions exhausted";
    } catch (const OutOfMemory&) {
        result.reason = "memory budget of " + short_number_text(opt_.max_memory_mb) + " MB reached after " + std::to_string(expanded_) +
                        " expansions (" + std::to_string(keys_.size()) + " lattice states at " + resolution_text() +
                        "); raise the budget (max_memory_mb) or coarsen the lattice (planner_params "
                        "xy_resolution=..., phi_resolution_deg=...)";
    } catch (const Cancelled&) {
        result.reason = "cancelled after " + std::to_string(expanded_) + " expansions at " + resolution_text();
    } catch (const OutOfTime&) {
        result.reason = "time limit of " + short_number_text(opt_.time_limit_s) + " s reached after " + std::to_string(expanded_) +
                        " expansions at " + resolution_text() +
                        "; allow more time (time_limit_s) or coarsen the lattice (planner_params xy_resolution=..., "
                        "phi_resolution_deg=...)";
    }
    result.xy_resolution = opt_.xy_resolution;
    result.phi_resolution_deg = opt_.phi_resolution_deg;
    result.memory_bytes = memory_bytes();
    result.expanded = expanded_;
    result.motion_checks = motion_checks_;
    return result;
}

}  // namespace

void LatticeOptions::validate() const {
    require_finite("lattice.xy_resolution", xy_resolution);
    if (!(xy_resolution > 0.0)) throw_invalid("lattice.xy_resolution", "must be positive");
    require_finite("lattice.phi_resolution_deg", phi_resolution_deg);
    if (!(phi_resolution_deg > 0.0 && phi_resolution_deg <= 90.0))
        throw_invalid("lattice.phi_resolution_deg", "must be in (0, 90]");
    const double n = 360.0 / phi_resolution_deg;
    if (std::abs(n - std::round(n)) > 1e-9 * n)
        throw_invalid("lattice.phi_resolution_deg", "360 must be an integer multiple of it");
    if (connect_radius < 1 || connect_radius > 4) throw_invalid("lattice.connect_radius", "must be in 1..4");
    if (max_expansions == 0) throw_invalid("lattice.max_expansions", "must be positive");
    require_finite("lattice.time_limit_s", time_limit_s);
    if (time_limit_s < 0.0) throw_invalid("lattice.time_limit_s", "must not be negative (0: no limit)");
    require_finite("lattice.max_memory_mb", max_memory_mb);
    if (!(max_memory_mb >= kMinMemoryBudgetMb)) {
        throw_invalid("lattice.max_memory_mb", "must be at least " + std::to_string(static_cast<int>(kMinMemoryBudgetMb)) + " MB");
    }
}

LatticeResult plan_lattice(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                           const LatticeOptions& options) {
    settings.validate();
    options.validate();
    for (const auto& [name, p] : {std::pair<const char*, const Pose*>{"start", &start}, {"goal", &goal}}) {
        require_finite(std::string(name) + ".x", p->x);
        require_finite(std::string(name) + ".y", p->y);
        require_finite(std::string(name) + ".phi", p->phi);
    }
    const Box2 box = settings.mechanism.reachable_box();
    const double cells = (box.hi.x() - box.lo.x()) / options.xy_resolution *
                         (box.hi.y() - box.lo.y()) / options.xy_resolution * (360.0 / options.phi_resolution_deg) * 8;
    if (cells > 4e18) throw_invalid("lattice.xy_resolution", "makes the lattice too large to index");
    LatticeSearch search(settings, start, goal, options);
    return search.run();
}

LatticeResult plan_lattice_coarse_to_fine(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                                          const LatticeOptions& options) {
    options.validate();
    const Clock::time_point t0 = Clock::now();
    const auto elapsed = [&t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    LatticeResult best;
    LatticeResult last;
    std::size_t memory = 0, expanded = 0, checks = 0;
    std::string stages;
    for (const int factor : {4, 2, 1}) {
        LatticeOptions stage = options;
        stage.xy_resolution = options.xy_resolution * factor;
        stage.phi_resolution_deg = options.phi_resolution_deg * factor;
        if (factor > 1) {
            const double n = 360.0 / stage.phi_resolution_deg;
            if (stage.phi_resolution_deg > 90.0 || std::abs(n - std::round(n)) > 1e-9 * n) continue;
        }
        if (options.time_limit_s > 0.0) {
            stage.time_limit_s = options.time_limit_s - elapsed();
            if (!(stage.time_limit_s > 0.0)) break;
        }
        last = plan_lattice(settings, start, goal, stage);
        memory = std::max(memory, last.memory_bytes);
        expanded += last.expanded;
        checks += last.motion_checks;
        char line[96];
        std::snprintf(line, sizeof line, "%g, %g deg: ", stage.xy_resolution, stage.phi_resolution_deg);
        stages += line;
        if (last.solved) {
            std::snprintf(line, sizeof line, "solved, cost %.6g\n", last.cost);
            stages += line;
            if (!best.solved) best.time_to_first_s = elapsed();
            if (!best.solved || last.cost < best.cost) {
                const double first = best.time_to_first_s;
                best = last;
                best.time_to_first_s = first;
            }
            continue;
        }
        stages += last.reason + "\n";
        // Only a completed search (no path on this lattice) lets a finer one try.
        if (last.reason.rfind("no path on the lattice", 0) != 0) break;
    }
    LatticeResult result = best.solved ? best : last;
    result.memory_bytes = memory;
    result.expanded = expanded;
    result.motion_checks = checks;
    result.stages = stages;
    return result;
}

}  // namespace vam::planner
