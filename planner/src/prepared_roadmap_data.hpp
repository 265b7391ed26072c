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

/// The cost of a search-graph arc: a motion's length, or kSwitchArc for a switch (whose
/// cost is the query's).
constexpr double kSwitchArc = -1.0;

/// Number of modes in a ModeSet's bits.
inline int mode_count(std::uint8_t bits) {
    static constexpr std::uint8_t kCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return kCount[bits & 15u] + kCount[bits >> 4];
}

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

/// 32-bit vertex and arc indices; the arcs' costs are in Data::arc_length, by arc index
/// (boost::edge_index). The build stops before 2^32 arcs.
using PreparedGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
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
    std::vector<std::uint8_t> vertex_bit;    ///< the mode of each vertex: number - 1
    PreparedGraph graph;
    std::vector<float> arc_length;  ///< per arc: the motion's length, or kSwitchArc
    std::unique_ptr<PoseIndex> nearest;

    std::uint32_t vertex(std::uint32_t pose, ActuatingMode mode) const;
    /// Fills offsets, graph and nearest from poses, modes and edges; the stats' counts.
    /// Linear in the arcs, and each array is allocated once (a load is dominated by it).
    void derive();
};

/// Memory estimate of a roadmap of these sizes at its peak (while the graph is built), bytes.
std::size_t roadmap_bytes(std::size_t poses, std::size_t nodes, std::size_t edges, std::size_t motion_arcs,
                          std::size_t switch_arcs);

}  // namespace vam::planner
