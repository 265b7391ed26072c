#pragma once
// A jerk-limited profile optimised along the path (docs/planner.md, "Jerk"): the path speed
// itself, x = sdot^2 at knots s_k, maximised under the joint velocity, acceleration and
// jerk limits of the motion that those speeds define.
//
// The knots: n + 1 points taken at equal times of a start profile (dense in s where the
// motion is slow, at rest and in tight bends), the curve's junctions, enough points
// inside every piece between two junctions that none of its gaps exceeds 1 / per_piece
// of the piece (a corner blend a few millimetres long, where q''' is large, gets
// per_piece intervals of its own), and up to n / 2 more where the path's q'' or q'''
// between two knots departs from their linear interpolation by more than 5 % of a limit
// at the start's speed; x = 0 at both ends.
//
// The motion: on the first and the last interval a constant path jerk from (to) rest,
// dt = 3 (s_1 - s_0) / sdot_1; between inner knots x(s) is the cubic Hermite through x_k
// and x_(k+1) with slopes x'(s_k) by the three-point difference on the uneven knots (at
// knots 1 and n - 1 the slope of the constant-jerk motion, 4 x_1 / (3 (s_1 - s_0))), so
// that sdot = sqrt(x), sddot = x' / 2 and sdddot = x'' sdot / 2 everywhere, and the time
// of an interval is the integral of ds / sqrt(x) (three-point Gauss on each quarter).
// The constraints, at five states of every interval (its ends and quarters), for every
// joint i with the path's q', q'', q''' there (at a junction, q''' from the interval's
// own side):
//     |q'_i| sdot <= vmax_i                                       (at the knots: a bound on x_k)
//     |q'_i sddot + q''_i sdot^2| <= amax_i
//     |q'''_i sdot^3 + 3 q''_i sdot sddot + q'_i sdddot| <= jmax_i
//     x >= x_min / 10 between two knots                           (no deeper dip than they resolve)
// (per interval, the jerk ratio at each state, the largest acceleration ratio and the
// largest speed ratio are its constraints), and the objective is the total time. NLopt's
// SLSQP solves it from the start profile's speeds, for a bounded number of evaluations
// (no clock: the result is a function of the input alone), on all the variables or, for
// more than 96, on windows of 48 with the others fixed and then on windows shifted by
// 24; of every point it evaluates, the one with the smallest time times the dilation its
// window's constraint excess would call for is kept.
//
// The profile is that motion itself: a piecewise-cubic TimeScaling through every knot at
// its time, each quarter of an inner interval three constant-jerk segments that reach the
// Hermite's state (s, sdot, sddot) at the quarter's end. The limits hold where they are
// read, up to the variation between those states; the caller checks its samples (and
// dilates) as for every candidate.

#include <Eigen/Core>
#include <vector>

#include "vam/trajectory/time_optimal.hpp"

namespace vam {

/// The optimiser's work: the knots at equal times of the start profile, the fewest
/// intervals of each piece between two junctions, and the most objective evaluations of
/// SLSQP.
struct JerkOptimisation {
    int intervals = 60;
    int per_piece = 8;
    int max_evaluations = 30;
};

/// The optimised jerk-limited profile of the path sampled by `grid` (q', q'', q''' at
/// increasing s from 0 to the path's extent, interpolated linearly between its points),
/// started from `start` (a rest-to-rest profile of the same extent, e.g. the best
/// candidate so far), under the joint limits v, a, j (rad/s^k, per joint, positive).
/// `junctions` are the s of the path's pieces' ends (SmoothCurve::junctions(); those
/// outside the grid's extent are ignored). Throws vam::Error(InvalidInput) naming the
/// argument for a limit that is not positive and finite, a grid that has fewer than two
/// points, does not increase or is not finite, a junction that is not finite, a `start`
/// of another extent, or `options` out of range (intervals 4 .. 10 000, per_piece
/// 1 .. 1000, max_evaluations 0 .. 100 000); vam::Error(Internal) when no profile results
/// (the path speed does not stay positive between rest and rest).
TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const std::vector<double>& junctions,
                                   const TimeScaling& start, const Eigen::Vector3d& max_velocity,
                                   const Eigen::Vector3d& max_acceleration, const Eigen::Vector3d& max_jerk,
                                   const JerkOptimisation& options = {});
/// The same for a path of one piece (junctions at its ends only).
TimeScaling jerk_optimised_scaling(const std::vector<PathGridPoint>& grid, const TimeScaling& start,
                                   const Eigen::Vector3d& max_velocity, const Eigen::Vector3d& max_acceleration,
                                   const Eigen::Vector3d& max_jerk, const JerkOptimisation& options = {});

}  // namespace vam
