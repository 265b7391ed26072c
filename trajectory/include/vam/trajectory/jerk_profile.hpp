#pragma once
// Jerk-limited (third-order) timing of a rest-to-rest curve (docs/planner.md, "Jerk").
//
// The curve's extent s in [0, L] is cut at its junctions into pieces (straight pieces and
// corner blends). On each piece k, over its grid points, the largest |q'_i|, |q''_i| and
// |q'''_i| of every actuated joint (P1, P2, P3) bound the joint motion of any s(t) whose
// speed, acceleration and jerk stay within (V_k, A_k, J_k):
//     |qdot_i|   = |q'_i sdot|                                  <= P1_i V
//     |qddot_i|  = |q'_i sddot + q''_i sdot^2|                  <= P1_i A + P2_i V^2
//     |qdddot_i| = |q'_i sdddot + 3 q''_i sdot sddot + q'''_i sdot^3| <= P1_i J + 3 P2_i V A + P3_i V^3
// so (V, A, J) with those right-hand sides within the joint limits (v, a, j) is safe on
// the whole piece (a conservative bound: the maxima are taken over the piece). Along the
// curve s(t) is a chain of jerk-limited velocity changes with zero sddot at every
// junction: on each piece a change from the junction speed w_k up to a peak, a cruise and
// a change down to w_(k+1) (the 7-segment S-curve when both ends are at rest). The
// junction speeds come from a forward and a backward pass (each w at most what the piece
// before and after can reach), each piece's peak is the largest that fits its length, and
// each piece's (V, A, J) is chosen among a small set by coordinate descent on the total
// time. On one piece with constant q' (a linear joint path) the result is the
// time-optimal rest-to-rest S-curve.

#include <vector>

#include "vam/trajectory/time_optimal.hpp"

namespace vam {

/// Time and distance of a jerk-limited change of speed from v0 to v1 >= 0 with zero
/// acceleration at both ends, |sddot| <= A, |sdddot| <= J (the distance is the mean speed
/// times the time: the speed is point-symmetric about the change's midpoint). The caller
/// passes A, J > 0 (unchecked: the inner loop of the timing).
struct SpeedChange {
    double time = 0.0, distance = 0.0;
};
SpeedChange jerk_limited_change(double v0, double v1, double max_acceleration, double max_jerk);

/// The jerk-limited timing of the curve sampled by `grid` (q', q'', q''' at increasing s,
/// from 0 to the curve's extent), cut at `junctions` (increasing, from 0 to the extent;
/// each grid point belongs to the pieces whose closed interval holds it), under the joint
/// limits v, a, j (rad/s^k, positive). With `variation` r > 1, each piece is further cut
/// wherever the joints' local speed bound min_i(v / |q'_i|, sqrt(a / |q''_i|),
/// cbrt(j / |q'''_i|)) has changed by more than the factor r since the last cut (r grows
/// by half until the chain has at most 40 pieces), each part with its own bounds. Throws
/// vam::Error(InvalidInput) naming the argument for a limit that is not positive and
/// finite, a grid or junctions that do not increase or are not finite, or junctions that
/// do not span the grid; vam::Error(Internal) when no motion fits (a piece on which every
/// joint limit is met only at rest).
TimeScaling jerk_limited_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                 double max_velocity, double max_acceleration, double max_jerk, double variation = 0.0);
/// The same with a limit per joint (index 0-2): joint i within max_velocity[i],
/// max_acceleration[i], max_jerk[i]; a bad limit is named with its joint ("max_velocity[1]").
TimeScaling jerk_limited_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                 const Eigen::Vector3d& max_velocity, const Eigen::Vector3d& max_acceleration,
                                 const Eigen::Vector3d& max_jerk, double variation = 0.0);

}  // namespace vam
