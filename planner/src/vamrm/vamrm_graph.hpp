#pragma once
// The layered graph behind ModeSwitchingRoadmap: poses, their per-mode vertices,
// switch and lazy motion edges, and the lazy shortest-path search. Internal.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <boost/graph/adjacency_list.hpp>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam::planner::detail {

struct VamrmVertex {
    std::size_t pose = 0;
    int mode = 0;  ///< 1..8; 0 for the virtual source and sink
    ompl::base::State* state = nullptr;
};

/// Motion edges start Unchecked with a lower bound of their cost and become Valid with
/// their exact cost once the motion validator accepted them (invalid ones are removed).
/// Switch edges are Valid from the start: both ends are valid poses of their modes.
enum class EdgeStatus : std::uint8_t { Unchecked, Valid };

struct VamrmEdge {
    double weight = 0.0;
    EdgeStatus status = EdgeStatus::Unchecked;
};

using VamrmAdjacency =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, VamrmVertex, VamrmEdge>;
using Vertex = boost::graph_traits<VamrmAdjacency>::vertex_descriptor;
constexpr Vertex kNoVertex = std::numeric_limits<Vertex>::max();

struct PoseNode {
    Pose pose;
    ModeSet modes;
    std::array<Vertex, 8> vertex{};  ///< by mode number - 1; kNoVertex where invalid
    double heuristic = 0.0;          ///< lower bound of the cost to the goal poses
};

/// A best path found by search(): the vertices between source and sink, in order.
struct VamrmPath {
    std::vector<Vertex> vertices;
    double cost = std::numeric_limits<double>::infinity();
    bool empty() const { return vertices.empty(); }
};

class VamrmGraph {
public:
    VamrmGraph(ompl::base::SpaceInformationPtr si, ompl::base::OptimizationObjectivePtr objective, double rho);
    ~VamrmGraph();
    VamrmGraph(const VamrmGraph&) = delete;
    VamrmGraph& operator=(const VamrmGraph&) = delete;

    /// Before a motion edge is added, its mode must be valid at `probes` interior points
    /// (1/2, 1/4, 3/4, ...), all modes of a neighbour at once through `valid_modes`.
    /// A few all-mode evaluations per neighbour are far cheaper than the extra searches
    /// of a lazy graph full of edges through invalid regions; edges that pass are still
    /// checked in full before a path uses them. 0 probes (the default) adds every edge.
    void set_edge_probes(std::function<ModeSet(const Pose&)> valid_modes, int probes);

    /// Adds a pose valid in `modes` (not empty): a vertex per mode, switch edges among
    /// them, and unchecked motion edges to the k nearest poses in every shared mode
    /// (no longer than max_edge when it is positive). Returns the pose id.
    std::size_t add_pose(const Pose& pose, ModeSet modes, std::size_t k, double max_edge);
    /// The id of a pose equal to `pose` bit for bit; pose_count() when there is none.
    std::size_t find_pose(const Pose& pose) const;
    /// Joins the virtual source (start) or sink (goal) to the pose's vertex of `mode`.
    void connect_source(std::size_t pose_id, ActuatingMode mode);
    void connect_sink(std::size_t pose_id, ActuatingMode mode);
    /// Forgets the query (source and sink edges, goal poses); the poses stay.
    void disconnect_terminals();

    /// Lower bound of the cost of any source-sink path through `pose`: the objective's
    /// heuristic from the nearest start pose and to the nearest goal pose, plus one
    /// switch when no start mode is a goal mode. Samples at or above the best cost
    /// found cannot improve it (informed sampling by rejection).
    double cost_bound_through(const Pose& pose) const;

    /// Estimated bytes the roadmap holds: poses, vertices with their states, edges and the
    /// nearest-neighbour structure, from counts and per-item sizes measured on this
    /// implementation (docs/planner.md). A count, not an allocator query, so that a
    /// memory budget keeps a run a function of its seed.
    std::size_t memory_bytes() const;
    /// Keeps the poses with keep[id] true and the start and goal poses, forgets the
    /// others with their vertices and edges, and compacts the graph (ids and vertex
    /// descriptors change). Returns the new descriptor of each old vertex (kNoVertex for
    /// a removed one) so that a caller can renumber the paths it holds.
    std::vector<Vertex> prune(std::vector<bool> keep);

    /// True when the lazy graph (unchecked edges included) joins source and sink.
    bool maybe_connected();
    /// LazyPRM search: the cheapest source-sink path whose edges are all checked valid,
    /// checking and removing edges until one is found; empty when none exists.
    VamrmPath search();

    const PoseNode& pose(std::size_t id) const { return poses_[id]; }
    std::size_t pose_count() const { return poses_.size(); }
    const VamrmAdjacency& graph() const { return graph_; }
    Vertex source() const { return source_; }
    Vertex sink() const { return sink_; }
    bool has_source_edges() const { return boost::degree(source_, graph_) > 0; }
    bool has_sink_edges() const { return boost::degree(sink_, graph_) > 0; }
    std::size_t checked_edges() const { return checked_edges_; }
    std::size_t pruned_poses() const { return pruned_poses_; }
    std::size_t searches() const { return searches_; }

private:
    Vertex add_vertex(std::size_t pose_id, ActuatingMode mode);
    void add_edge(Vertex a, Vertex b, double weight, EdgeStatus status);
    void update_heuristics();
    double pose_heuristic(const Pose& pose) const;
    double heuristic_between(const Pose& a, const Pose& b) const;
    /// Checks an unchecked edge; returns true when its exact cost changed or it was
    /// removed (the path it was on may no longer be the best).
    bool check_edge(Vertex a, Vertex b);
    std::vector<Vertex> shortest_path(double& cost);
    void unite(Vertex a, Vertex b);
    void rebuild_components();

    ompl::base::SpaceInformationPtr si_;
    ompl::base::OptimizationObjectivePtr objective_;
    double rho_;
    VamrmAdjacency graph_;
    Vertex source_, sink_;
    std::vector<PoseNode> poses_;
    std::vector<std::size_t> start_poses_, goal_poses_;
    ModeSet start_modes_, goal_modes_;
    double switch_bound_ = 0.0;  ///< lower bound of one switch's cost
    ompl::NearestNeighborsGNATNoThreadSafety<std::size_t> nn_;
    std::vector<std::size_t> parent_, rank_;  ///< disjoint sets over vertices
    ompl::base::State* scratch_a_;
    ompl::base::State* scratch_b_;
    std::function<ModeSet(const Pose&)> probe_modes_;
    int probes_ = 0;
    std::size_t checked_edges_ = 0;
    std::size_t searches_ = 0;
    std::size_t pruned_poses_ = 0;
};

}  // namespace vam::planner::detail
