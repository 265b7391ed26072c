#pragma once
// An independent reference for the jerk-limited timing of a given curve (docs/planner.md,
// "Jerk"): a direct transcription of the time-optimal problem in time, solved by NLopt's
// SLSQP. It shares no code with the library's timing: the joint path comes from the
// inverse kinematics alone, tabulated by central differences.
//
// The problem: along a curve of extent L, find s(t), rest to rest (s, sdot, sddot zero at
// both ends), minimising the duration T with, for each actuated joint i,
//     |q'_i sdot| <= v_i,   |q'_i sddot + q''_i sdot^2| <= a_i,
//     |q'_i sdddot + 3 q''_i sdot sddot + q'''_i sdot^3| <= j_i.
// The transcription: N segments of equal duration T / N, each of constant path jerk
// sdddot (the variables: T and the N jerks; s(t) is then piecewise cubic, exactly
// integrated), the limits imposed at both ends and the middle of every segment, sdot >= 0
// there, and s, sdot, sddot at T equal to L, 0, 0 (linear in the jerks once they are
// scaled by T^3 / L: the last three jerks are solved for). It is solved from two start
// motions, the better answer winning: a speed profile along s (forward and backward
// passes under 0.8 of each point's own speed bound and of the path acceleration the
// velocity limit allows), and s = L sigma(t / T) with the septic sigma that has zero
// speed, acceleration and jerk at both ends (T the shortest that keeps the limits); each
// for N = 40 and then for each finer level, started from the last one's answer with
// every segment halved.
// A local method on a non-convex problem: its answer is a feasible motion (between the
// points where the limits are imposed the excess is measured and reported, `worst_ratio`),
// so it bounds the optimum from above up to that excess, and the finer levels show how
// far the transcription has converged.

#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/geometry.hpp"
#include "vam/trajectory/smooth_path.hpp"

namespace bench {

/// q', q'', q''' of the actuated joints of the curve's mode along the curve, on a uniform
/// grid of s (`intervals` steps) by central differences of the inverse kinematics (the
/// joints unwrapped along the curve), linearly interpolated in between.
class JointDerivatives {
public:
    JointDerivatives(const vam::Mechanism& mechanism, const vam::SmoothCurve& curve, int intervals);
    double length() const noexcept { return length_; }
    void at(double s, Eigen::Vector3d& d1, Eigen::Vector3d& d2, Eigen::Vector3d& d3) const;
    /// The largest |q'_i|, |q''_i|, |q'''_i| over the grid.
    Eigen::Vector3d max_d1() const, max_d2() const, max_d3() const;

private:
    double length_ = 0.0, step_ = 0.0;
    std::vector<Eigen::Vector3d> d1_, d2_, d3_;
};

/// The joint limits, rad/s, rad/s^2, rad/s^3 (each positive).
struct JerkReferenceLimits {
    Eigen::Vector3d velocity, acceleration, jerk;
};

struct JerkReferenceLevel {
    int segments = 0;
    double duration = 0.0;     ///< s
    double worst_ratio = 0.0;  ///< largest max(|qdot|/v, sqrt(|qddot|/a), cbrt(|qdddot|/j)) on 16 samples a segment
    int evaluations = 0;
    int result = 0;            ///< NLopt's result code (positive: converged)
};

struct JerkReference {
    double start_duration = 0.0;  ///< the start motion's duration
    bool septic_start = false;    ///< which start won (false: the speed profile)
    std::vector<JerkReferenceLevel> levels;
    /// The finest level's duration dilated by its worst ratio: a motion within every limit
    /// at every sample (velocity / lambda, acceleration / lambda^2, jerk / lambda^3).
    double feasible_duration() const;
};

/// The reference for the curve whose joint path is `path`, under `limits`, on levels of
/// `segments` (each a multiple of the one before).
JerkReference jerk_reference(const JointDerivatives& path, const JerkReferenceLimits& limits,
                             const std::vector<int>& segments = {40, 80, 160});

}  // namespace bench
