#pragma once
// The motion check of a plan with a cheap screen in front of it (the simplifier and the
// prepared roadmap's queries use it).

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/motion_check.hpp"

namespace vam::motion {

/// motion::motion_valid_modes, same answer, faster where it fails: with a scene or joint
/// limits it runs the feasibility walk (docs/conventions.md section 7) before its
/// samples, and a long motion the walk rejects late costs ~100 times its samples. So 15
/// of the motion's own samples (the sixteenths, those it would test) are first checked
/// pose by pose, collision and indices (valid_modes); a mode invalid at one of them is
/// one the full check would drop too, and a certified motion has every pose feasible.
inline ModeSet screened_motion_valid_modes(const ModeEvaluator& evaluator, const Pose& a, const Pose& b,
                                           ModeSet modes, double rho, double step) {
    if (evaluator.feasibility() != nullptr) {
        const int n = motion::segment_count(pose_distance(a, b, rho), step);
        for (int k = 1; k < 16 && !modes.empty(); ++k) {
            const int i = k * n / 16;
            if (i > 0 && i < n && i != (k - 1) * n / 16) modes = modes & evaluator.valid_modes(motion::motion_sample(a, b, i, n));
        }
        if (modes.empty()) return modes;
    }
    return motion::motion_valid_modes(evaluator, a, b, modes, rho, step);
}

}  // namespace vam::motion
