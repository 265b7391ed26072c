#pragma once
// The payload capacity (vam/dynamics/payload_capacity.hpp) mapped over the position
// plane where an evaluator finds each mode valid (docs/dynamics.md, "Payload capacity").

#include <array>
#include <vector>

#include "vam/dynamics/payload_capacity.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/validity/workspace.hpp"

namespace vam {

/// The capacity over a grid at one orientation, where each mode is valid by the
/// evaluator (its indices, joint limits and scene; not the torque criterion, which the
/// capacity replaces: build the evaluator from a geometry without `max_torque`).
struct PayloadMap {
    PositionGrid grid;
    double phi = 0.0;
    /// kg per node: [0..7] the modes, [8] the VAM (best mode where any is valid);
    /// +infinity where the mode (any mode, for the VAM) is not valid or has no static
    /// torques; unbounded capacities are std::numeric_limits<double>::max().
    std::array<std::vector<double>, 9> kg;
    std::vector<int> best;  ///< the mode of the VAM's value, 0 where none
};

/// Throws vam::Error for a bad grid or phi.
PayloadMap payload_map(const PayloadCapacity& capacity, const ModeEvaluator& kinematic, double phi, int grid);

}  // namespace vam
