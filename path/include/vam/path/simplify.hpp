#pragma once
// Post-processing of a planned path for the cost of docs/conventions.md section 5:
// shortcuts and switch moves.

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"

namespace vam {

struct SimplifyOptions {
    int random_shortcuts = 100;  ///< OMPL-style shortcut attempts between random points
    int switch_samples = 16;     ///< candidate positions per adjoining motion when moving a switch
    int rounds = 3;              ///< passes of the whole pipeline (stops early without gain)
    /// Passes of corner cutting per round (0: none; each pass stops the round's cutting
    /// when it saves under 1e-4).
    int corner_passes = 0;
    unsigned seed = 1;           ///< for the random shortcuts; the result is deterministic
    /// Motions shorter than this (path metric) are folded into a neighbouring motion or
    /// switch where that is valid; each would be a stop in a timed trajectory. 0: keep.
    double min_motion_length = 1e-3;

    void validate() const;  ///< throws vam::Error naming the field
};

/// Lowers the cost (length + switch_cost x switches) of a path, keeping its first and
/// last waypoint (pose and mode):
///  - drops zero-length motions and collapses consecutive switches at one pose;
///  - greedy shortcuts: from each waypoint, the farthest later waypoint reachable by
///    one motion in the current mode (then a switch there if the modes differ) that
///    lowers the cost; within a same-mode run this is the classic shortcut, across a
///    switch it removes the switch when one mode serves both sides;
///  - corner cutting (corner_passes): the corner at a waypoint between two motions, or
///    at a switch between them, is replaced by a point on each motion a distance
///    d = t x the shorter motion from it (t = 1/2, 1/4, 1/8, the largest that passes)
///    and one checked motion between them, the switch moving to either end of it;
///    the parts kept of the two motions are parts of motions already checked;
///  - random shortcuts between points inside two motions, as OMPL's PathSimplifier;
///  - moves each switch along its two adjoining motions (both modes valid at the new
///    switch pose, both new motions valid) where that shortens the path;
///  - folds motions shorter than min_motion_length (unless the path is that one motion)
///    into the motion before or after them, or moves the adjoining switch over them.
/// Every motion it creates is checked as ModeMotionValidator checks (planning
/// thresholds, settings.check_step, singularity signs); motions it keeps are the
/// input's. Never returns a path of higher cost than its input (it returns the input
/// when nothing improves). Throws vam::Error for an empty path or invalid settings.
ModePath simplify_path(const PlanningSettings& settings, const ModePath& path, const SimplifyOptions& options = {});

}  // namespace vam
