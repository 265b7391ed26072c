#pragma once
// What a planning query is checked against: the mechanism, the index, the exact
// thresholds (docs/conventions.md section 3), the planning margins (section 5), the
// switch cost and the motion-check resolution.

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "vam/kinematics/geometry.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/scene.hpp"

namespace vam {

class DeflectionLimit;  // vam/elastostatics/deflection_limit.hpp

/// Default and smallest memory budget of a planner's own data (vamrm's roadmap, the
/// lattice's search), in megabytes (10^6 bytes). The default keeps the peak resident
/// memory of `vam plan` under 256 MB however long it runs (BENCHMARKS.md).
constexpr double kDefaultMemoryBudgetMb = 160.0;
constexpr double kMinMemoryBudgetMb = 16.0;

/// Final re-check step of docs/conventions.md section 5: 0.005 rho / 2.887 in the path
/// metric, which is 0.005 (to 1e-4 relative) for the paper's platform.
double verification_step(double rho);

/// Planning margins and resolution (docs/conventions.md section 5: while planning,
/// motions stay a margin inside both thresholds). Why these defaults, measured on the
/// paper's mechanism (J index, 20k seeded motions grazing the planning boundary):
/// - The indices are steep near the thresholds: |d kappa_F^-1 / ds| has a median of
///   0.35 but a 99th percentile of 5 and a maximum of ~100 per unit of the metric;
///   |d psi / ds| 19 deg, 136 deg and ~8000 deg. The steep cases are thin invalid bands
///   around singular surfaces (kappa_F^-1 -> 0, psi -> 90 deg): sampling alone, at
///   any practical step, jumps them (0.1-0.5 % of grazing motions accepted at steps
///   0.0025-0.01 failed a dense exact check, with or without margins).
/// - The motion checks therefore also require the signs of det A and the B_ii to stay
///   those of the motion's start (they vanish only at singularities). With that check,
///   margins 0.005 and 0.5 deg and check_step 0.01, no grazing motion failed the exact
///   re-check, on the re-check grid shifted at random or at step 2e-4; the worst values
///   seen were kappa_F^-1 = 0.15499 and psi = 74.5001 deg, i.e. sampling at 0.01 used
///   ~1e-5 of the 0.005 margin. Without margins, 0.3 % failed.
/// check_step 0.01 costs ~0.5 us of evaluation per sample.
struct PlanningSettings {
    Mechanism mechanism;
    IndexOptions index;
    Thresholds thresholds;          ///< the exact thresholds (docs/conventions.md section 3)
    double inv_kappa_margin = 0.005;  ///< planning keeps kappa_F^-1 > min + this
    double psi_margin_deg = 0.5;      ///< planning keeps psi < max - this
    /// With a torque limit and a static load, planning keeps every static torque below
    /// (1 - this) of the limit, so that a motion sampled at check_step cannot reach the
    /// limit between its samples (the static torques vary smoothly away from
    /// singularities, which the other criteria keep away); the exact check uses the limit.
    double torque_margin = 0.01;
    double switch_cost = 1.0;         ///< cost of one switch (docs/conventions.md section 5)
    double check_step = 0.01;         ///< motion-check step in the path metric
    /// Obstacles, body widths, clearance (docs/conventions.md section 7); null = no scene. Joint limits
    /// come from mechanism.geometry().joint_limits.
    std::shared_ptr<const Scene> scene;
    /// The actuating modes a path may use (default all eight): with one mode, the path
    /// is that of a fixed-actuation mechanism (no switches).
    ModeSet modes = ModeSet::all();
    /// The payload wrench (Fx, Fy, Mz at P, in N and N m, or the geometry's units without
    /// a dynamics object) the platform delivers while it moves (`vam plan --payload`);
    /// empty: none. The one copy every check and the timing read: with a torque limit in
    /// the geometry its static torques count in validity (docs/conventions.md section
    /// 11), the trajectory's torques include it, and the trajectory CSV carries torques
    /// whenever it is given. Not to be confused with the payload *body* of a dynamics
    /// object (DynamicsParameters::payload: a mass carried by the platform).
    std::optional<Eigen::Vector3d> payload_wrench;
    /// payload_wrench, or zero without one.
    Eigen::Vector3d wrench() const { return payload_wrench.value_or(Eigen::Vector3d::Zero()); }
    /// The process wrench (Fx, Fy, Mz at P, N and N m, `vam plan --process-wrench`): the
    /// load of a tool under which P's deflection is bounded, scheduled for and reported
    /// (docs/elastostatics.md); empty: none. Needs an elastostatics object in the geometry.
    /// Independent of payload_wrench, which loads the motors.
    std::optional<Eigen::Vector3d> process_wrench;
    /// Bound on P's deflection |(dx, dy)| under process_wrench, in the geometry's length
    /// units (as `vam indices --process-wrench` reports dx and dy); empty: none. With it a
    /// pose is valid in a mode only where the deflection is at most the bound, in every
    /// check (the criterion of vam/elastostatics/deflection_limit.hpp on the evaluators).
    std::optional<double> max_deflection;
    /// Planning keeps the deflection within (1 - this) of max_deflection, so that a motion
    /// sampled at check_step does not exceed the bound between its samples (away from the
    /// singularities, which the indices keep away, the deflection varies smoothly); the
    /// exact check uses the bound itself.
    double deflection_margin = 0.01;

    /// The deflection criterion at `fraction` of max_deflection (1: the bound; planning
    /// uses 1 - deflection_margin); null without a bound. Validates the two fields.
    std::shared_ptr<const DeflectionLimit> deflection_limit(double fraction = 1.0) const;
    /// `evaluator` with the settings' criteria beyond the indices, feasibility and static
    /// torques (the deflection bound): exact, or tightened by the margin for planning. Every
    /// evaluator a check uses goes through here (exact_evaluator, planning_evaluator, the
    /// curve validator's).
    ModeEvaluator with_criteria(ModeEvaluator evaluator, bool planning) const;

    /// Throws vam::Error naming the field ("settings.check_step", ...).
    void validate() const;
    /// thresholds tightened by the margins: what every planning check uses.
    Thresholds planning_thresholds() const;
    /// The evaluators every checker is built from: index, thresholds (exact or
    /// tightened by the margins), feasibility (joint limits and scene) and the allowed
    /// modes, in one place.
    ModeEvaluator exact_evaluator() const;
    ModeEvaluator planning_evaluator() const;
};

}  // namespace vam
