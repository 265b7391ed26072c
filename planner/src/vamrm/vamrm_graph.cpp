#include "vamrm_graph.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <boost/graph/astar_search.hpp>
#include <boost/pending/disjoint_sets.hpp>
#include <boost/property_map/property_map.hpp>

#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"

namespace vam::planner::detail {
namespace {

struct SinkReached {};

/// Stops A* as soon as the sink is expanded: its distance is then final.
class SinkVisitor : public boost::default_astar_visitor {
public:
    explicit SinkVisitor(Vertex sink) : sink_(sink) {}
    void examine_vertex(Vertex v, const VamrmAdjacency&) const {
        if (v == sink_) throw SinkReached{};
    }

private:
    Vertex sink_;
};

/// Cost-to-go lower bound: the objective's motion heuristic to the nearest goal pose,
/// plus one switch for a vertex whose mode is not a goal mode (it must switch at least
/// once). Consistent: a switch edge lowers it by at most one switch bound, a motion
/// edge by at most the motion heuristic of its ends (triangle inequality of the metric).
class GoalHeuristic : public boost::astar_heuristic<VamrmAdjacency, double> {
public:
    GoalHeuristic(const VamrmAdjacency& graph, const std::vector<PoseNode>& poses, ModeSet goal_modes,
                  double switch_bound)
        : graph_(&graph), poses_(&poses), goal_bits_(goal_modes.bits()), switch_bound_(switch_bound) {}

    double operator()(Vertex v) const {
        const VamrmVertex& d = (*graph_)[v];
        if (d.mode == 0) return 0.0;
        const double h = (*poses_)[d.pose].heuristic;
        return ((goal_bits_ >> (d.mode - 1)) & 1u) ? h : h + switch_bound_;
    }

private:
    const VamrmAdjacency* graph_;
    const std::vector<PoseNode>* poses_;
    unsigned goal_bits_;
    double switch_bound_;
};

// Property maps over the rank and parent arrays. Bare pointers would do, but their get()
// is found by ordinary lookup only, which the CSR graph's header hides inside
// boost::detail when both are in one translation unit; these are found by ADL.
using ArrayMap = boost::iterator_property_map<std::size_t*, boost::typed_identity_property_map<std::size_t>>;
using DisjointSets = boost::disjoint_sets<ArrayMap, ArrayMap>;
DisjointSets sets_over(std::vector<std::size_t>& rank, std::vector<std::size_t>& parent) {
    return DisjointSets(ArrayMap(rank.data()), ArrayMap(parent.data()));
}

}  // namespace

VamrmGraph::VamrmGraph(ompl::base::SpaceInformationPtr si, ompl::base::OptimizationObjectivePtr objective, double rho)
    : si_(std::move(si)), objective_(std::move(objective)), rho_(rho) {
    if (!si_) throw_invalid("roadmap.space_information", "is null");
    if (!objective_) throw_invalid("roadmap.objective", "is null");
    if (!(rho_ > 0.0) || !std::isfinite(rho_)) throw_invalid("roadmap.rho", "must be positive and finite");
    source_ = add_vertex(0, ActuatingMode{});
    sink_ = add_vertex(0, ActuatingMode{});
    graph_[source_].mode = 0;
    graph_[sink_].mode = 0;
    nn_.setDistanceFunction([this](const std::size_t& a, const std::size_t& b) {
        return pose_distance(poses_[a].pose, poses_[b].pose, rho_);
    });
    scratch_a_ = si_->allocState();
    scratch_b_ = si_->allocState();
}

VamrmGraph::~VamrmGraph() {
    for (Vertex v : boost::make_iterator_range(boost::vertices(graph_))) {
        if (graph_[v].state != nullptr) si_->freeState(graph_[v].state);
    }
    si_->freeState(scratch_a_);
    si_->freeState(scratch_b_);
}

Vertex VamrmGraph::add_vertex(std::size_t pose_id, ActuatingMode mode) {
    const Vertex v = boost::add_vertex(graph_);
    graph_[v].pose = pose_id;
    graph_[v].mode = mode.number();
    // The virtual source and sink are created before any pose and carry no state.
    if (pose_id < poses_.size()) {
        graph_[v].state = si_->allocState();
        ModeStateSpace::set(graph_[v].state, poses_[pose_id].pose, mode);
    }
    parent_.push_back(v);
    rank_.push_back(0);
    return v;
}

void VamrmGraph::add_edge(Vertex a, Vertex b, double weight, EdgeStatus status) {
    boost::add_edge(a, b, VamrmEdge{weight, status}, graph_);
    unite(a, b);
}

void VamrmGraph::unite(Vertex a, Vertex b) {
    DisjointSets sets = sets_over(rank_, parent_);
    sets.union_set(a, b);
}

bool VamrmGraph::maybe_connected() {
    DisjointSets sets = sets_over(rank_, parent_);
    return sets.find_set(source_) == sets.find_set(sink_);
}

void VamrmGraph::rebuild_components() {
    for (std::size_t v = 0; v < parent_.size(); ++v) {
        parent_[v] = v;
        rank_[v] = 0;
    }
    for (auto e : boost::make_iterator_range(boost::edges(graph_))) {
        unite(boost::source(e, graph_), boost::target(e, graph_));
    }
}

double VamrmGraph::heuristic_between(const Pose& a, const Pose& b) const {
    // Same mode at both ends: the heuristic of a motion, without a switch.
    ModeStateSpace::set(scratch_a_, a, ActuatingMode{});
    ModeStateSpace::set(scratch_b_, b, ActuatingMode{});
    return std::max(objective_->motionCostHeuristic(scratch_a_, scratch_b_).value(), 0.0);
}

double VamrmGraph::pose_heuristic(const Pose& pose) const {
    double best = goal_poses_.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    for (std::size_t g : goal_poses_) best = std::min(best, heuristic_between(pose, poses_[g].pose));
    return best;
}

double VamrmGraph::cost_bound_through(const Pose& pose) const {
    if (start_poses_.empty() || goal_poses_.empty()) return 0.0;
    double from_start = std::numeric_limits<double>::infinity();
    for (std::size_t s : start_poses_) from_start = std::min(from_start, heuristic_between(poses_[s].pose, pose));
    const bool must_switch = (start_modes_ & goal_modes_).empty();
    return from_start + pose_heuristic(pose) + (must_switch ? switch_bound_ : 0.0);
}

void VamrmGraph::update_heuristics() {
    switch_bound_ = 0.0;
    if (!goal_poses_.empty()) {
        // A switch costs the same wherever it happens; bound it once at a goal pose.
        const Pose& g = poses_[goal_poses_.front()].pose;
        ModeStateSpace::set(scratch_a_, g, ActuatingMode::from_number(1));
        ModeStateSpace::set(scratch_b_, g, ActuatingMode::from_number(2));
        switch_bound_ = std::max(0.0, objective_->motionCostHeuristic(scratch_a_, scratch_b_).value());
    }
    for (PoseNode& node : poses_) node.heuristic = pose_heuristic(node.pose);
}

namespace {
// Bytes per item (glibc malloc, 64-bit): a pose (PoseNode, its slot in the
// nearest-neighbour tree), a vertex (boost's stored vertex with its out-edge vector, an
// OMPL compound state of several allocations, the union-find slots) and an undirected
// edge (boost's 64-byte list node and its two out-edge entries with the vectors' growth
// slack, about 110 bytes, rounded up for the allocator's fragmentation after lazy edge
// removals and prunings). Against the peak resident set of the demonstration query
// (docs/planner.md): the estimate is within -5 % .. +45 % of the resident growth, so a
// budget bounds the process with a margin. Edges are ~90 % of the total.
constexpr std::size_t kPoseBytes = 160;
constexpr std::size_t kVertexBytes = 400;
constexpr std::size_t kEdgeBytes = 160;
}  // namespace

std::size_t VamrmGraph::memory_bytes() const {
    return poses_.size() * kPoseBytes + boost::num_vertices(graph_) * kVertexBytes +
           boost::num_edges(graph_) * kEdgeBytes;
}

std::vector<Vertex> VamrmGraph::prune(std::vector<bool> keep) {
    keep.resize(poses_.size(), false);
    for (std::size_t id : start_poses_) keep[id] = true;
    for (std::size_t id : goal_poses_) keep[id] = true;

    // New descriptors: the virtual source and sink first (as in the constructor), then
    // the kept poses' vertices in order. States of kept vertices move; the others' are freed.
    std::vector<Vertex> renumber(boost::num_vertices(graph_), kNoVertex);
    std::vector<VamrmVertex> vertices;
    for (Vertex v : {source_, sink_}) {
        renumber[v] = vertices.size();
        vertices.push_back(graph_[v]);
    }
    std::vector<PoseNode> poses;
    std::vector<std::size_t> new_id(poses_.size(), poses_.size());
    for (std::size_t id = 0; id < poses_.size(); ++id) {
        PoseNode node = poses_[id];
        for (Vertex& v : node.vertex) {
            if (v == kNoVertex) continue;
            if (!keep[id]) {
                si_->freeState(graph_[v].state);
                continue;
            }
            VamrmVertex data = graph_[v];
            data.pose = poses.size();
            renumber[v] = vertices.size();
            v = vertices.size();
            vertices.push_back(data);
        }
        if (!keep[id]) {
            ++pruned_poses_;
            continue;
        }
        new_id[id] = poses.size();
        poses.push_back(node);
    }
    // The kept edges as a flat list (a fifth of the graph's bytes per edge), so that the
    // old graph is released before the new one is built: the peak stays near the old size.
    struct FlatEdge {
        Vertex a, b;
        VamrmEdge data;
    };
    std::vector<FlatEdge> edges;
    for (auto e : boost::make_iterator_range(boost::edges(graph_))) {
        const Vertex a = renumber[boost::source(e, graph_)], b = renumber[boost::target(e, graph_)];
        if (a != kNoVertex && b != kNoVertex) edges.push_back({a, b, graph_[e]});
    }
    graph_ = VamrmAdjacency(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) graph_[v] = vertices[v];
    vertices = {};
    // Edges keep their insertion order, so searches stay deterministic.
    for (const FlatEdge& e : edges) boost::add_edge(e.a, e.b, e.data, graph_);
    edges = {};
    poses_ = std::move(poses);
    for (std::size_t& id : start_poses_) id = new_id[id];
    for (std::size_t& id : goal_poses_) id = new_id[id];

    parent_.assign(boost::num_vertices(graph_), 0);
    rank_.assign(boost::num_vertices(graph_), 0);
    rebuild_components();
    nn_.clear();
    std::vector<std::size_t> ids(poses_.size());
    for (std::size_t id = 0; id < ids.size(); ++id) ids[id] = id;
    nn_.add(ids);
    return renumber;
}

void VamrmGraph::set_edge_probes(std::function<ModeSet(const Pose&)> valid_modes, int probes) {
    if (probes < 0) throw_invalid("roadmap.edge_probes", "must be >= 0");
    if (probes > 0 && !valid_modes) throw_invalid("roadmap.edge_probes", "need a mode evaluation");
    probe_modes_ = std::move(valid_modes);
    probes_ = probes;
}

std::size_t VamrmGraph::add_pose(const Pose& pose, ModeSet modes, std::size_t k, double max_edge) {
    if (modes.empty()) throw_invalid("roadmap.modes", "a pose needs at least one valid mode");
    const std::size_t id = poses_.size();
    PoseNode node;
    node.pose = pose;
    node.modes = modes;
    node.vertex.fill(kNoVertex);
    node.heuristic = pose_heuristic(pose);
    poses_.push_back(node);

    std::array<Vertex, 8> here{};
    int count = 0;
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!modes.contains(m)) continue;
        const Vertex v = add_vertex(id, m);
        poses_[id].vertex[m.number() - 1] = v;
        here[count++] = v;
    }
    for (int i = 0; i < count; ++i) {
        for (int j = i + 1; j < count; ++j) {
            const double cost = objective_->motionCost(graph_[here[i]].state, graph_[here[j]].state).value();
            add_edge(here[i], here[j], cost, EdgeStatus::Valid);
        }
    }

    if (k > 0 && nn_.size() > 0) {
        std::vector<std::size_t> near;
        nn_.nearestK(id, k, near);
        for (std::size_t q : near) {
            if (max_edge > 0.0 && pose_distance(pose, poses_[q].pose, rho_) > max_edge) continue;
            ModeSet shared = modes & poses_[q].modes;
            // Bisection order: 1/2, then 1/4 and 3/4, then the eighths.
            for (int i = 0, level = 2, j = 1; i < probes_ && !shared.empty(); ++i) {
                shared = shared & probe_modes_(interpolate(pose, poses_[q].pose, double(j) / level));
                j += 2;
                if (j > level) {
                    level *= 2;
                    j = 1;
                }
            }
            for (const ActuatingMode& m : all_actuating_modes()) {
                if (!shared.contains(m)) continue;
                const Vertex a = poses_[id].vertex[m.number() - 1];
                const Vertex b = poses_[q].vertex[m.number() - 1];
                const double bound = objective_->motionCostHeuristic(graph_[a].state, graph_[b].state).value();
                add_edge(a, b, std::max(bound, 0.0), EdgeStatus::Unchecked);
            }
        }
    }
    nn_.add(id);
    return id;
}

std::size_t VamrmGraph::find_pose(const Pose& pose) const {
    // Once per start or goal: a scan is cheap next to a query's sampling.
    for (std::size_t id = 0; id < poses_.size(); ++id) {
        const Pose& p = poses_[id].pose;
        if (p.x == pose.x && p.y == pose.y && p.phi == pose.phi) return id;
    }
    return poses_.size();
}

void VamrmGraph::connect_source(std::size_t pose_id, ActuatingMode mode) {
    const Vertex v = poses_.at(pose_id).vertex[mode.number() - 1];
    if (v == kNoVertex) throw_invalid("roadmap.start", "the start is not valid in mode " + std::to_string(mode.number()));
    if (!boost::edge(source_, v, graph_).second) add_edge(source_, v, 0.0, EdgeStatus::Valid);
    start_modes_.insert(mode);
    if (std::find(start_poses_.begin(), start_poses_.end(), pose_id) == start_poses_.end()) {
        start_poses_.push_back(pose_id);
    }
}

void VamrmGraph::connect_sink(std::size_t pose_id, ActuatingMode mode) {
    const Vertex v = poses_.at(pose_id).vertex[mode.number() - 1];
    if (v == kNoVertex) throw_invalid("roadmap.goal", "the goal is not valid in mode " + std::to_string(mode.number()));
    if (!boost::edge(sink_, v, graph_).second) add_edge(sink_, v, 0.0, EdgeStatus::Valid);
    goal_modes_.insert(mode);
    if (std::find(goal_poses_.begin(), goal_poses_.end(), pose_id) == goal_poses_.end()) {
        goal_poses_.push_back(pose_id);
    }
    update_heuristics();
}

void VamrmGraph::disconnect_terminals() {
    boost::clear_vertex(source_, graph_);
    boost::clear_vertex(sink_, graph_);
    start_poses_.clear();
    goal_poses_.clear();
    start_modes_ = ModeSet{};
    goal_modes_ = ModeSet{};
    update_heuristics();
    rebuild_components();
}

std::vector<Vertex> VamrmGraph::shortest_path(double& cost) {
    ++searches_;
    const std::size_t n = boost::num_vertices(graph_);
    std::vector<Vertex> predecessor(n);
    std::vector<double> distance(n, std::numeric_limits<double>::infinity());
    const auto index = boost::get(boost::vertex_index, graph_);
    try {
        boost::astar_search(graph_, source_, GoalHeuristic(graph_, poses_, goal_modes_, switch_bound_),
                            boost::predecessor_map(boost::make_iterator_property_map(predecessor.begin(), index))
                                .distance_map(boost::make_iterator_property_map(distance.begin(), index))
                                .weight_map(boost::get(&VamrmEdge::weight, graph_))
                                .visitor(SinkVisitor(sink_)));
    } catch (const SinkReached&) {
        std::vector<Vertex> path;
        for (Vertex v = predecessor[sink_]; v != source_; v = predecessor[v]) path.push_back(v);
        std::reverse(path.begin(), path.end());
        cost = distance[sink_];
        return path;
    }
    return {};
}

bool VamrmGraph::check_edge(Vertex a, Vertex b) {
    ++checked_edges_;
    if (!si_->checkMotion(graph_[a].state, graph_[b].state)) {
        boost::remove_edge(a, b, graph_);
        return true;
    }
    VamrmEdge& edge = graph_[boost::edge(a, b, graph_).first];
    const double exact = objective_->motionCost(graph_[a].state, graph_[b].state).value();
    const bool raised = exact > edge.weight;
    edge.weight = exact;
    edge.status = EdgeStatus::Valid;
    return raised;
}

VamrmPath VamrmGraph::search() {
    // Every round either returns or checks at least one unchecked edge, so it ends.
    for (;;) {
        VamrmPath path;
        path.vertices = shortest_path(path.cost);
        if (path.empty()) {
            // The union-find only ever merges; resynchronise it with the removals so
            // that maybe_connected() does not trigger searches that must fail.
            rebuild_components();
            return path;
        }
        bool changed = false;
        for (std::size_t i = 0; i + 1 < path.vertices.size(); ++i) {
            const Vertex a = path.vertices[i], b = path.vertices[i + 1];
            if (graph_[boost::edge(a, b, graph_).first].status == EdgeStatus::Unchecked) {
                changed = check_edge(a, b) || changed;
            }
        }
        if (!changed) return path;
    }
}

}  // namespace vam::planner::detail
