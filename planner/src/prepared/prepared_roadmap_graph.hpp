#pragma once
// The search graph of a prepared roadmap as a Boost.Graph incidence graph whose arcs are
// read off the pose-level adjacency as a search reaches them (nothing per arc is stored:
// docs/planner.md, "Loading"). Internal.
//
// The arcs of vertex (p, m), in this order: the motions of p's stored edges valid in m,
// in the adjacency's order, to the same mode at the other pose; then the switches to
// the other modes of p, in mode order. A roadmap and its loaded copy search alike.

#include <cstdint>
#include <utility>

#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/iterator_facade.hpp>

#include "prepared_roadmap_data.hpp"

namespace vam::planner {

/// An arc: its ends as vertices, poses and mode bits, and its length (kSwitchArc for a switch).
struct PreparedArc {
    std::uint32_t source = 0, target = 0;
    std::uint32_t source_pose = 0, target_pose = 0;
    std::uint8_t source_bit = 0, target_bit = 0;
    float length = 0.0f;
    friend bool operator==(const PreparedArc& a, const PreparedArc& b) {
        return a.source == b.source && a.target == b.target && a.length == b.length;
    }
    friend bool operator!=(const PreparedArc& a, const PreparedArc& b) { return !(a == b); }
};

struct PreparedGraph {
    const PreparedRoadmap::Data* d;
};

class PreparedArcIterator
    : public boost::iterator_facade<PreparedArcIterator, PreparedArc, boost::forward_traversal_tag, PreparedArc> {
public:
    PreparedArcIterator() = default;
    /// The first arc of `u` (end: false) or the end of its arcs (end: true).
    PreparedArcIterator(const PreparedRoadmap::Data* d, std::uint32_t u, bool end) : d_(d) {
        const PreparedRoadmap::Data::VertexAt at = d->at(u);
        arc_.source = u;
        arc_.source_pose = at.pose;
        arc_.source_bit = at.bit;
        bit_ = static_cast<std::uint8_t>(1u << at.bit);
        entry_ = d->adjacency[at.pose];
        entries_end_ = d->adjacency[at.pose + 1];
        other_ = d->offsets[at.pose];
        others_end_ = d->offsets[at.pose + 1];
        if (end) {
            entry_ = entries_end_;
            other_ = others_end_;
        } else {
            settle();
        }
    }

private:
    friend class boost::iterator_core_access;
    PreparedArc dereference() const {
        PreparedArc a = arc_;
        if (entry_ < entries_end_) {
            const std::uint32_t q = d_->neighbour[entry_];
            a.target_pose = q;
            a.target_bit = arc_.source_bit;
            a.target = d_->offsets[q] +
                       static_cast<std::uint32_t>(mode_count(static_cast<std::uint8_t>(d_->modes[q] & (bit_ - 1u))));
            a.length = d_->motion_length(arc_.source_pose, q);
        } else {
            a.target = other_;
            a.target_pose = arc_.source_pose;
            a.target_bit = switch_bit();
            a.length = static_cast<float>(kSwitchArc);
        }
        return a;
    }
    bool equal(const PreparedArcIterator& o) const { return entry_ == o.entry_ && other_ == o.other_; }
    void increment() {
        if (entry_ < entries_end_)
            ++entry_;
        else
            ++other_;
        settle();
    }
    /// Skips the motions not valid in the mode and the switch to the vertex itself.
    void settle() {
        while (entry_ < entries_end_ && (d_->neighbour_modes[entry_] & bit_) == 0) ++entry_;
        if (entry_ < entries_end_) return;
        if (other_ == arc_.source) ++other_;
    }
    /// The mode bit of switch target other_: its rank among the pose's modes.
    std::uint8_t switch_bit() const {
        unsigned bits = d_->modes[arc_.source_pose];
        for (std::uint32_t r = other_ - d_->offsets[arc_.source_pose]; r > 0; --r) bits &= bits - 1;
        return static_cast<std::uint8_t>(__builtin_ctz(bits));
    }

    const PreparedRoadmap::Data* d_ = nullptr;
    PreparedArc arc_;
    std::uint8_t bit_ = 0;
    std::uint32_t entry_ = 0, entries_end_ = 0, other_ = 0, others_end_ = 0;
};

struct PreparedGraphTraversal : boost::incidence_graph_tag, boost::vertex_list_graph_tag {};

}  // namespace vam::planner

namespace boost {
template <>
struct graph_traits<vam::planner::PreparedGraph> {
    using vertex_descriptor = std::uint32_t;
    using edge_descriptor = vam::planner::PreparedArc;
    using out_edge_iterator = vam::planner::PreparedArcIterator;
    using directed_category = directed_tag;
    using edge_parallel_category = allow_parallel_edge_tag;
    using traversal_category = vam::planner::PreparedGraphTraversal;
    using vertices_size_type = std::uint32_t;
    using edges_size_type = std::size_t;
    using degree_size_type = std::uint32_t;
    using vertex_iterator = void;
    using edge_iterator = void;
    using in_edge_iterator = void;
    using adjacency_iterator = void;
    static vertex_descriptor null_vertex() { return 0xFFFFFFFFu; }
};
}  // namespace boost

namespace vam::planner {

inline std::pair<PreparedArcIterator, PreparedArcIterator> out_edges(std::uint32_t u, const PreparedGraph& g) {
    return {PreparedArcIterator(g.d, u, false), PreparedArcIterator(g.d, u, true)};
}
inline std::uint32_t out_degree(std::uint32_t u, const PreparedGraph& g) {
    std::uint32_t n = 0;
    for (auto [i, end] = out_edges(u, g); i != end; ++i) ++n;
    return n;
}
inline std::uint32_t source(const PreparedArc& a, const PreparedGraph&) { return a.source; }
inline std::uint32_t target(const PreparedArc& a, const PreparedGraph&) { return a.target; }
inline std::uint32_t num_vertices(const PreparedGraph& g) { return g.d->vertex_count(); }

}  // namespace vam::planner
