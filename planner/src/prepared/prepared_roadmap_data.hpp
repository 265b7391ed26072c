#pragma once
// What a PreparedRoadmap holds: the stored arrays (poses, their modes, the motions as a
// pose-level adjacency) and what is derived from them on build or load (the vertex
// numbering, the nearest-pose index). The search graph over (pose, mode) vertices is
// not stored: its arcs are read off the adjacency as a search reaches them
// (prepared_roadmap_graph.hpp). Internal.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/datastructures/NearestNeighborsGNAT.h>

#include "prepared_roadmap_nearest.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {

/// A motion between two stored poses, valid in each mode of `modes` (both directions).
/// In a roadmap's edge list (the file's order) a < b and the edges come in order of b:
/// each pose's motions to the poses before it, in the order the build joined them.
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

/// The build's incremental nearest-pose index (OMPL's GNAT: poses are added one by one).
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

/// The search's vertex and edge-end indices are 32 bits; a build stops before this many
/// (pose, mode) arcs, and a file announcing more is refused.
constexpr std::size_t kMaxArcs = 0xFFFFFFF0u;

struct PreparedRoadmap::Data {
    PlanningSettings settings;
    std::uint32_t seed = 1;
    int neighbours = 15;
    RoadmapStats stats;

    std::vector<Pose> poses;
    std::vector<std::uint8_t> modes;  ///< ModeSet bits of each pose

    /// The stored motions of pose p: entries adjacency[p] .. adjacency[p + 1] of
    /// neighbour (the other pose) and neighbour_modes (the modes the motion is valid in),
    /// in the order of the edge list: first the edges to earlier poses (b = p), then those
    /// to later ones (a = p). Each edge appears at both its poses.
    std::vector<std::uint32_t> adjacency;
    std::vector<std::uint32_t> neighbour;
    std::vector<std::uint8_t> neighbour_modes;

    /// Vertex of (pose p, mode m): offsets[p] + the number of modes of p below m.
    std::vector<std::uint32_t> offsets;
    PoseTree nearest;

    struct VertexAt {
        std::uint32_t pose;
        std::uint8_t bit;  ///< the mode's number - 1
    };
    std::uint32_t vertex(std::uint32_t pose, ActuatingMode mode) const;
    VertexAt at(std::uint32_t vertex) const;  ///< by binary search over offsets
    std::uint32_t vertex_count() const { return offsets.empty() ? 0 : offsets.back(); }
    /// The length of a motion, as the search costs it (float, from the lower index).
    float motion_length(std::uint32_t p, std::uint32_t q) const;

    std::size_t edge_count() const { return neighbour.size() / 2; }
    /// Calls f(StoredEdge) for each stored edge, in the edge list's order.
    template <class F>
    void for_each_edge(F&& f) const {
        for (std::uint32_t p = 0; p + 1 < adjacency.size(); ++p)
            for (std::uint32_t i = adjacency[p]; i < adjacency[p + 1]; ++i)
                if (neighbour[i] < p) f(StoredEdge{neighbour[i], p, neighbour_modes[i]});
    }
    /// The adjacency from an edge list in the order StoredEdge describes.
    void set_edges(const std::vector<StoredEdge>& edges);
    /// Fills offsets and nearest from poses, modes and the adjacency; the stats' counts.
    /// Linear in the poses and edges (the nearest-pose index: O(n log n)).
    void derive();
};

/// Memory estimate of a roadmap of these sizes at its peak (while a build's edge list
/// becomes the adjacency), bytes.
std::size_t roadmap_bytes(std::size_t poses, std::size_t edges);

}  // namespace vam::planner
