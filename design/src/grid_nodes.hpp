#pragma once
// The size of the final grid: one rule for the check before a search (problem.cpp) and
// the grid itself (rdw.cpp).

#include <cmath>

#include "vam/kinematics/geometry.hpp"

namespace vam::design::detail {

/// Nodes per axis of a grid of `step` over the longer side of `box`, both ends included.
inline double grid_nodes_per_axis(const Box2& box, double step) {
    return std::ceil((box.hi - box.lo).maxCoeff() / step) + 1.0;
}

}  // namespace vam::design::detail
