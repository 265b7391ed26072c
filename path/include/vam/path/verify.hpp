#pragma once
// The final, independent re-check of a path (docs/conventions.md section 5), run before any path is
// emitted. It shares no code with the motion validator: it samples with
// vam::interpolate / vam::pose_distance directly and evaluates with the caller's
// evaluator, which should carry the exact (untightened) thresholds.

#include <limits>
#include <optional>
#include <string>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/path.hpp"

namespace vam {

/// Where an extreme index value or a failure occurs.
struct PathLocation {
    int waypoint = -1;  ///< index of the motion's (or switch's) first waypoint
    int sample = -1;    ///< sample on that motion, 0..samples; -1 at a switch or lone waypoint
    Pose pose;
    ActuatingMode mode;
};

struct PathCheck {
    bool ok = false;
    /// Empty when ok, else why the first failure fails, e.g. "motion 3 -> 4 in mode 2,
    /// sample 17 of 40 at (x, y, phi_deg): kappa_F^-1 = 0.1497 <= 0.15".
    std::string reason;
    PathLocation failure;  ///< meaningful when !ok and the failure is at a pose
    int samples = 0;       ///< poses evaluated (each in its segment's mode)

    double min_inv_kappa = std::numeric_limits<double>::infinity();
    PathLocation min_inv_kappa_at;
    double max_psi_deg = -std::numeric_limits<double>::infinity();
    PathLocation max_psi_at;
};

/// Every motion sampled uniformly at step <= `step` with both ends, each sample valid
/// in the motion's mode and with the signs of det A and the B_ii of the motion's first
/// sample (a change means a singularity was crossed between two samples, inside an
/// invalid band too thin for the step to see); every switch at bit-identical poses valid in both modes; the
/// extreme kappa_F^-1 and psi over all samples and switch poses. With joint limits or a
/// scene in the evaluator, every sample must be feasible and every motion pass the
/// conservative no-tunnelling check (Feasibility::check_motion, docs/conventions.md
/// section 7). `step` = 0 selects verification_step(rho), the re-check step of
/// docs/conventions.md section 5; a larger step than that, a non-finite pose or an
/// empty path throws vam::Error. When start / goal are given they must be the
/// first / last waypoint's pose (to within 1e-9 in the metric: a planner may store
/// phi wrapped into [-pi, pi)).
PathCheck verify_path(const ModeEvaluator& exact_evaluator, const ModePath& path, double step = 0.0,
                      const std::optional<Pose>& start = std::nullopt,
                      const std::optional<Pose>& goal = std::nullopt);

}  // namespace vam
