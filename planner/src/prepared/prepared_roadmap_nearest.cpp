// PoseTree: the k-d tree of prepared_roadmap_nearest.hpp.
//
// Node i covers order_[lo, hi); an inner node splits it at mid = (lo + hi) / 2 so that
// the left child (2i + 1) holds coordinates <= split_ and the right (2i + 2) >= it.
// A query descends to the nearer side first and visits the other only when the lower
// bound of its distance (per axis, the largest offset seen on the way; on phi the
// shorter way round the circle) can still beat the k-th best.

#include "prepared_roadmap_nearest.hpp"

#include <algorithm>
#include <cmath>

namespace vam::planner {
namespace {

constexpr std::uint32_t kTreeLeaf = 16;  ///< poses at most in a leaf (unless all equal)
constexpr std::uint8_t kTreeLeafAxis = 3;

double tree_coordinate(const Pose& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.phi; }

}  // namespace

void PoseTree::build(const std::vector<Pose>& poses, double rho) {
    rho_ = rho;
    order_.resize(poses.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    // Ranges halve at each level, so the nodes fit in a complete binary tree whose
    // leaves hold at most kTreeLeaf poses: allocated once, at that size.
    std::size_t leaves = 1;
    while (leaves * kTreeLeaf < poses.size()) leaves *= 2;
    axis_.assign(2 * leaves, kTreeLeafAxis);
    split_.assign(2 * leaves, 0.0);
    if (!poses.empty()) split(poses, 0, 0, static_cast<std::uint32_t>(poses.size()));
}

void PoseTree::split(const std::vector<Pose>& poses, std::size_t node, std::uint32_t lo, std::uint32_t hi) {
    if (hi - lo <= kTreeLeaf) return;
    // The spread of at most 64 of the range's poses, evenly spaced: it only chooses the
    // axis (any choice keeps the search exact), and the whole range would double the cost.
    double low[3] = {INFINITY, INFINITY, INFINITY}, high[3] = {-INFINITY, -INFINITY, -INFINITY};
    const std::uint32_t stride = std::max<std::uint32_t>(1, (hi - lo) / 64);
    for (std::uint32_t i = lo; i < hi; i += stride) {
        for (int a = 0; a < 3; ++a) {
            const double c = tree_coordinate(poses[order_[i]], a);
            low[a] = std::min(low[a], c);
            high[a] = std::max(high[a], c);
        }
    }
    const double spread[3] = {high[0] - low[0], high[1] - low[1], rho_ * (high[2] - low[2])};
    const int axis = spread[0] >= spread[1] ? (spread[0] >= spread[2] ? 0 : 2) : (spread[1] >= spread[2] ? 1 : 2);
    if (!(spread[axis] > 0.0) && stride == 1) return;  // all equal: a leaf, however many
    if (!(spread[axis] > 0.0)) {  // the sample's poses are equal: measure them all
        for (std::uint32_t i = lo; i < hi; ++i)
            for (int a = 0; a < 3; ++a) {
                const double c = tree_coordinate(poses[order_[i]], a);
                low[a] = std::min(low[a], c);
                high[a] = std::max(high[a], c);
            }
        const double full[3] = {high[0] - low[0], high[1] - low[1], rho_ * (high[2] - low[2])};
        const int wide = full[0] >= full[1] ? (full[0] >= full[2] ? 0 : 2) : (full[1] >= full[2] ? 1 : 2);
        if (!(full[wide] > 0.0)) return;
        return split_on(poses, node, lo, hi, wide);
    }
    split_on(poses, node, lo, hi, axis);
}

void PoseTree::split_on(const std::vector<Pose>& poses, std::size_t node, std::uint32_t lo, std::uint32_t hi, int axis) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    std::nth_element(order_.begin() + lo, order_.begin() + mid, order_.begin() + hi,
                     [&](std::uint32_t a, std::uint32_t b) {
                         return tree_coordinate(poses[a], axis) < tree_coordinate(poses[b], axis);
                     });
    axis_[node] = static_cast<std::uint8_t>(axis);
    split_[node] = tree_coordinate(poses[order_[mid]], axis);
    split(poses, 2 * node + 1, lo, mid);
    split(poses, 2 * node + 2, mid, hi);
}

struct PoseTree::Search {
    const PoseTree& tree;
    const std::vector<Pose>& poses;
    const Pose& query;
    std::size_t k;
    std::vector<Near>& best;  ///< a max-heap by (distance, index) while searching

    double worst() const { return best.size() < k ? INFINITY : best.front().first; }

    void visit(std::size_t node, std::uint32_t lo, std::uint32_t hi, double offset[3], double reach2) {
        const std::uint8_t axis = tree.axis_[node];
        if (axis == kTreeLeafAxis) {
            for (std::uint32_t i = lo; i < hi; ++i) {
                const std::uint32_t p = tree.order_[i];
                const Near candidate{pose_distance(query, poses[p], tree.rho_), p};
                if (best.size() < k) {
                    best.push_back(candidate);
                    std::push_heap(best.begin(), best.end());
                } else if (candidate < best.front()) {
                    std::pop_heap(best.begin(), best.end());
                    best.back() = candidate;
                    std::push_heap(best.begin(), best.end());
                }
            }
            return;
        }
        const double s = tree.split_[node], q = tree_coordinate(query, axis);
        const std::uint32_t mid = lo + (hi - lo) / 2;
        const bool left_first = q < s;
        // The far side's lower bound on this axis: the distance to the split plane, on
        // phi the shorter way round ([s, pi] from q < s, [-pi, s] from q >= s).
        double gap = left_first ? s - q : q - s;
        if (axis == 2) gap = tree.rho_ * std::min(gap, left_first ? kPi + q : kPi - q);
        if (left_first)
            visit(2 * node + 1, lo, mid, offset, reach2);
        else
            visit(2 * node + 2, mid, hi, offset, reach2);
        const double old = offset[axis], now = std::max(old, gap);
        const double far2 = reach2 - old * old + now * now;
        const double w = worst();
        // The slack keeps a pose whose distance equals the k-th best (rounding apart).
        if (w < INFINITY && far2 > w * w * (1.0 + 1e-9)) return;
        offset[axis] = now;
        if (left_first)
            visit(2 * node + 2, mid, hi, offset, far2);
        else
            visit(2 * node + 1, lo, mid, offset, far2);
        offset[axis] = old;
    }
};

void PoseTree::nearest(const std::vector<Pose>& poses, const Pose& query, std::size_t k, std::vector<Near>& out) const {
    out.clear();
    if (k == 0 || order_.empty()) return;
    out.reserve(std::min<std::size_t>(k, order_.size()));
    double offset[3] = {0.0, 0.0, 0.0};
    Search{*this, poses, query, k, out}.visit(0, 0, static_cast<std::uint32_t>(order_.size()), offset, 0.0);
    std::sort_heap(out.begin(), out.end());
}

std::size_t PoseTree::memory_bytes() const {
    return order_.capacity() * sizeof(std::uint32_t) + split_.capacity() * sizeof(double) + axis_.capacity();
}

}  // namespace vam::planner
