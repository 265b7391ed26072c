#pragma once
// Motion sampling shared by the OMPL motion validator, the lattice planner, the mode
// scheduler and the simplifier (verify_path deliberately has its own).

#include <array>
#include <cstdint>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam::motion {

/// Bit-identical poses (a switch, docs/conventions.md section 5): -0.0 and 0.0 differ, NaN never matches.
bool same_pose(const Pose& a, const Pose& b);

/// Number of equal segments so that each is at most `step` long (at least 1).
int segment_count(double distance, double step);

/// Sample i of n on the motion a -> b (ends returned bit for bit).
Pose motion_sample(const Pose& a, const Pose& b, int i, int n);

/// Sign pattern of det A (bit 0) and of B_11, B_22, B_33 (bits 1-3) in each mode of
/// `modes` (index number - 1). None of them vanishes on a valid pose (kappa_F^-1 = 0
/// at both kinds of singularity, docs/conventions.md section 3), so along a valid motion the pattern
/// is constant: a change between two samples means the motion crossed a singularity
/// between them, however thin the invalid band around it. Sampling alone misses such
/// crossings: where the singular surface is steep, the band with kappa_F^-1 < 0.15 is
/// ~1e-3 wide in the metric, narrower than any practical step. Returns false when
/// the pose is unreachable.
bool singularity_signs(const Mechanism& mechanism, const Pose& pose, ModeSet modes,
                       std::array<std::uint8_t, 8>& signs);

/// The modes among `candidates` valid at every sample (both ends included) of the
/// motion a -> b sampled at `step` in the path metric, with the singularity sign
/// pattern of every sample equal to the start's, and the motion feasible
/// (motion_feasible: no tunnelling through obstacles or joint limits). Coarse-to-fine order, so an invalid
/// motion is usually rejected after few evaluations.
ModeSet motion_valid_modes(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ModeSet candidates,
                           double rho, double step);
bool motion_valid(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ActuatingMode mode, double rho,
                  double step);

/// The conservative feasibility certificate of the motion (docs/conventions.md section 7), when the
/// evaluator has joint limits or a scene; true otherwise.
bool motion_feasible(const ModeEvaluator& evaluator, const Pose& a, const Pose& b);

/// Walks the motion from a in order (same checks as motion_valid_modes); returns the fraction of the last valid sample
/// before the first invalid one (1 when all are valid, -1 when a itself is invalid).
double last_valid_fraction(const ModeEvaluator& evaluator, const Pose& a, const Pose& b, ActuatingMode mode,
                           double rho, double step);

}  // namespace vam::motion
