#pragma once
// An independent time-optimal reference for the duration objective (docs/planner.md,
// "Plans chosen by duration"; BENCHMARKS.md, vam-duration-bench): an exhaustive
// branch-and-bound search over the paths of a lattice of poses with at most `max_via`
// intermediate nodes, straight motions between them, a mode per motion and switches at
// the nodes, each candidate timed exactly by time_parameterize (the timing every plan
// gets); the fastest valid one is kept. It shares no search code with the planner: the
// lattice, the mode choice and the pruning bound are its own. It is optimal over that
// family of paths only; a planner's path outside it may be faster.

#include <cstddef>
#include <limits>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::bench {

struct DurationReferenceOptions {
    int grid_xy = 8;           ///< nodes per side of the x-y grid over the reachable box
    int grid_phi = 3;          ///< orientations: from the start's to the goal's, evenly
    int max_via = 2;           ///< intermediate nodes of a path
    double time_limit_s = 120; ///< the search stops here (the result is then not proven best)
};

struct DurationReference {
    double duration = std::numeric_limits<double>::infinity();  ///< of time_parameterize(path); inf: none found
    ModePath path;
    std::size_t nodes = 0;       ///< lattice nodes valid in some mode, start and goal included
    std::size_t sequences = 0;   ///< node sequences considered
    std::size_t pruned = 0;      ///< of those, discarded by the lower bound before any timing
    std::size_t runs_timed = 0;  ///< single-mode runs timed exactly
    bool complete = true;        ///< false when the time limit stopped the search
    double seconds = 0.0;
};

/// The fastest path of the family above from start to goal (free start and goal modes)
/// under the planning thresholds, whose whole timed duration is its runs' plus one hold
/// per switch, and which passes the exact re-check (verify_path).
DurationReference duration_reference(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                                     const TrajectoryOptions& timing, const DurationReferenceOptions& options = {});

}  // namespace vam::bench
