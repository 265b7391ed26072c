#pragma once
// A jerk-limited profile optimised along the path (docs/planner.md, "Jerk"): the path speed
// itself, x = sdot^2 at grid points of s, maximised under the joint velocity, acceleration
// and jerk limits written at those points, where the path's q', q'' and q''' vary.
//
// The grid: n + 1 points s_k taken at equal times of a start profile (so that they are
// dense in s where the motion is slow, at rest and in tight bends), and up to n more
// where the path's q'' or q''' between two points departs from their linear
// interpolation by more than 5 % of a limit at the start's speed (a short, tight blend
// that equal times step over); x = 0 at both ends. With
// v_k = sqrt(x_k), the motion between grid points is
//     dt_k = 2 (s_(k+1) - s_k) / (v_k + v_(k+1))     (constant sddot on the interval),
// except on the first and the last interval, where it starts (ends) at rest with zero
// sddot and a constant path jerk: dt_0 = 3 s_1 / v_1, sddot_1 = 2 v_1 / dt_0 (and the
// mirror image at the end). At an inner point sddot_k = x'(s_k) / 2 by the three-point
// difference of x on the uneven grid; the path jerk on interval k is
// (sddot_(k+1) - sddot_k) / dt_k. The constraints, for every joint i:
//     |q'_i| v_k <= vmax_i                                      (a bound on x_k)
//     |q'_i sddot_k + q''_i x_k| <= amax_i                      at every inner point
//     |q'''_i v^3 + 3 q''_i v sddot + q'_i sdddot_k| <= jmax_i    at both ends of every interval
// and the objective is the total time sum dt_k. NLopt's SLSQP solves it from the start
// profile's speeds, for a bounded number of evaluations (no clock: the result is a
// function of the input alone); of every point it evaluates, the one with the smallest
// time times the dilation its constraint excess would call for is kept.
//
// The profile: sddot piecewise linear in time through the points (a constant path jerk on
// each interval), corrected by the least squares change of the inner sddot_k that brings
// the speed to rest at the end, then scaled to end exactly at the path's extent. It is a
// piecewise-cubic TimeScaling; the limits hold at the grid points up to the
// discretisation, and the caller checks its samples (and dilates) as for every candidate.

#include <Eigen/Core>
#include <vector>

#include "vam/trajectory/time_optimal.hpp"

namespace vam {

/// The optimiser's work: the grid's intervals (before the points added where the path
/// varies) and the most objective evaluations of SLSQP.
struct JerkOptimisation {
    int intervals = 60;
    int max_evaluations = 30;
};

/// The optimised jerk-limited profile of the path sampled by `grid` (q', q'', q''' at
/// increasing s from 0 to the path's extent, interpolated linearly between its points),
/// started from `start` (a rest-to-rest profile of the same extent, e.g. the best
/// candidate so far), under the joint limits v, a, j (rad/s^k, per joint, positive).
/// Throws vam::Error(InvalidInput) naming the argument for a limit that is not positive
/// and finite, a grid that has fewer than two points, does not increase or is not finite,
/// a `start` of another extent, or `options` out of range (intervals 4 .. 10 000,
/// max_evaluations 0 .. 100 000); vam::Error(Internal) when no profile results (the path
/// speed does not stay positive between rest and rest).
TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const TimeScaling& start,
                                   const Eigen::Vector3d& max_velocity, const Eigen::Vector3d& max_acceleration,
                                   const Eigen::Vector3d& max_jerk, const JerkOptimisation& options = {});

}  // namespace vam
