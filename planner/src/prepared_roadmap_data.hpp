#pragma once
// What a PreparedRoadmap holds: the stored arrays (poses, their modes, motion edges)
// and what is derived from them on build or load (the search graph, the nearest-pose
// index). Internal.

#include <cstdint>
#include <memory>
#include <vector>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <ompl/datastructures/NearestNeighborsGNAT.h>

#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {

/// A motion between two stored poses, valid in each mode of `modes` (both directions).
struct StoredEdge {
    std::uint32_t a = 0, b = 0;
    std::uint8_t modes = 0;
};

/// A search-graph arc: a motion of `length`, or a switch (kSwitchArc; cost: the query's).
struct GraphEdge {
    double length = 0.0;
};
constexpr double kSwitchArc = -1.0;

/// An entry of the nearest-pose index: a stored pose and its index (an end pose of a
/// query is looked up with index kNoPose).
struct PoseEntry {
    Pose pose;
    std::uint32_t index = 0;
    friend bool operator==(const PoseEntry& a, const PoseEntry& b) { return a.index == b.index; }
    friend bool operator!=(const PoseEntry& a, const PoseEntry& b) { return a.index != b.index; }
};
constexpr std::uint32_t kNoPose = 0xFFFFFFFFu;
using PoseIndex = ompl::NearestNeighborsGNAT<PoseEntry>;
/// An empty index with the path metric of docs/conventions.md section 5.
std::unique_ptr<PoseIndex> make_pose_index(double rho);

/// 32-bit vertex and arc indices: 12 bytes an arc. The build stops before 2^32 arcs.
using PreparedGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, GraphEdge,
                                                         boost::no_property, std::uint32_t, std::uint32_t>;
constexpr std::size_t kMaxArcs = 0xFFFFFFF0u;

struct PreparedRoadmap::Data {
    PlanningSettings settings;
    std::uint32_t seed = 1;
    int neighbours = 15;
    RoadmapStats stats;

    std::vector<Pose> poses;
    std::vector<std::uint8_t> modes;  ///< ModeSet bits of each pose
    std::vector<StoredEdge> edges;

    /// Vertex of (pose p, mode m): offsets[p] + the number of modes of p below m.
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> vertex_pose;  ///< the pose of each vertex
    PreparedGraph graph;
    std::unique_ptr<PoseIndex> nearest;

    std::uint32_t vertex(std::uint32_t pose, ActuatingMode mode) const;
    /// Fills offsets, graph and nearest from poses, modes and edges; the stats' counts.
    void derive();
};

/// Memory estimate of a roadmap of these sizes at its peak (while the graph is built), bytes.
std::size_t roadmap_bytes(std::size_t poses, std::size_t nodes, std::size_t motion_arcs, std::size_t switch_arcs);

}  // namespace vam::planner
