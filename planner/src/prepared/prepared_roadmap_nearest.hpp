#pragma once
// The nearest-pose index of a prepared roadmap: a k-d tree over (x, y, rho phi), phi
// periodic, answering exact k-nearest queries in the path metric (pose_distance,
// docs/conventions.md section 5). Internal.
//
// Built by median splits (std::nth_element) on the axis of largest spread, so its time is
// O(n log n) and its memory one index per pose whatever the poses are: a file of many
// equal poses costs what any other of its size does (docs/planner.md, "Loading").

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "vam/kinematics/pose.hpp"

namespace vam::planner {

class PoseTree {
public:
    /// A neighbour: its distance from the query (pose_distance(query, pose)) and index.
    using Near = std::pair<double, std::uint32_t>;

    /// Indexes `poses` (phi in [-pi, pi]). The tree keeps no reference to them: each
    /// query is given the same vector.
    void build(const std::vector<Pose>& poses, double rho);

    /// The (up to) k poses nearest `query`, nearest first; equal distances in index order.
    void nearest(const std::vector<Pose>& poses, const Pose& query, std::size_t k, std::vector<Near>& out) const;

    std::size_t memory_bytes() const;

private:
    struct Search;
    void split(const std::vector<Pose>& poses, std::size_t node, std::uint32_t lo, std::uint32_t hi);
    void split_on(const std::vector<Pose>& poses, std::size_t node, std::uint32_t lo, std::uint32_t hi, int axis);

    double rho_ = 1.0;
    std::vector<std::uint32_t> order_;  ///< pose indices, each node's a contiguous range
    std::vector<double> split_;         ///< per inner node: the median's coordinate
    std::vector<std::uint8_t> axis_;    ///< per node: 0 x, 1 y, 2 phi; 3 a leaf
};

}  // namespace vam::planner
