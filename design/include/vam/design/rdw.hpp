#pragma once
// The regular dextrous workspace of one design (docs/conventions.md sections 4 and 10), on the batch
// evaluator: per grid node, whether phi can sweep the range and whether at every
// sampled phi the criterion holds in at least one mode (the VAM) or in a given mode.

#include <array>
#include <cstdint>
#include <vector>

#include "vam/design/problem.hpp"

namespace vam::design {

struct RdwSettings {
    Criterion criterion = Criterion::Both;
    Thresholds thresholds;
    OrientationSweep sweep;
    /// Nodes along the longer side of the box of the sampled orientations' reachable
    /// boxes, or, when `step` > 0, as many as make the step at most `step`.
    int grid = 201;
    double step = 0.0;
    bool per_mode = false;  ///< also the discs of the eight single modes (Table 3's row)
    bool shades = false;    ///< also `sweepable` at every node (for the map)
    int threads = 2;
};

struct RdwResult {
    PositionGrid grid;
    std::vector<std::uint8_t> good;       ///< per node: good for the VAM
    std::vector<ModeSet> good_modes;      ///< per node, with per_mode
    std::vector<std::uint8_t> sweepable;  ///< per node, with shades
    Disc vam;                             ///< the VAM's RDW
    std::array<Disc, 8> modes{};          ///< mode n at [n - 1], with per_mode
};

/// Evaluates the mechanism's RDW under `settings` (validated; throws vam::Error).
RdwResult regular_dextrous_workspace(const Mechanism& mechanism, const RdwSettings& settings);

}  // namespace vam::design
