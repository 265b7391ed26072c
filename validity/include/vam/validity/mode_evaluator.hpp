#pragma once
// The validity rule (docs/conventions.md section 3): a pose is valid in a mode when it is
// reachable and feasible (joint limits, the scene: vam/collision/feasibility.hpp), its
// indices pass the thresholds (vam/kinematics/indices.hpp) and every per-mode criterion
// passes (the static torque limit, vam/dynamics/static_torque_limit.hpp, and those of
// with_criterion(): vam/kinematics/mode_criterion.hpp).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/collision/feasibility.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/mode_criterion.hpp"
#include "vam/kinematics/pose.hpp"
#include "vam/dynamics/static_torque_limit.hpp"

namespace vam {

/// All eight modes at one pose; `modes[n - 1]` is mode n. Feasibility (within_limits,
/// collision_free) as docs/conventions.md section 7 defines it.
struct PoseEvaluation {
    bool reachable = false;
    bool within_limits = false;   ///< reachable and inside the geometry's joint limits
    bool collision_free = false;  ///< reachable and collision-free in the evaluator's scene
    std::array<ModeIndices, 8> modes{};
    ModeSet valid;  ///< the modes in which the pose is valid
};

/// Evaluates all eight actuating modes at a pose, sharing the inverse kinematics and
/// what the modes share (each leg has only two A rows and two force lines).
/// Allocates nothing; thread-safe (const). An unreachable pose gives the worst values:
/// inv_kappa 0, cos_psi 0 (psi 90 degrees), invalid in every mode. A pose outside the
/// geometry's joint limits or colliding in the scene is infeasible, hence invalid in
/// every mode (docs/conventions.md section 7); its indices are still computed. Feasibility is tested
/// once per pose, before the modes; without limits and scene it costs one branch.
/// With a torque limit in the geometry and a static load (gravity or `static_wrench`, the
/// wrench the platform delivers), a mode is valid only where its static torques lie
/// strictly within the limit (docs/conventions.md section 11; with `torque_bound` < 1,
/// within that fraction of it, the planner's margin); the index-only checks apply it too,
/// since no motion check certifies it. Further per-mode criteria (ModeCriterion, e.g. the
/// deflection bound of vam/elastostatics/deflection_limit.hpp) are added by
/// with_criterion() and apply in every method as the torque limit does; without any, no
/// check pays for them beyond one branch.
class ModeEvaluator {
public:
    explicit ModeEvaluator(const Mechanism& mechanism, const IndexOptions& options = {},
                           const Thresholds& thresholds = {}, std::shared_ptr<const Scene> scene = nullptr,
                           const Eigen::Vector3d& static_wrench = Eigen::Vector3d::Zero(),
                           double torque_bound = 1.0);

    void evaluate(const Pose& pose, PoseEvaluation& out) const;
    /// Only the set of valid modes, with no square root or division (fastest path).
    ModeSet valid_modes(const Pose& pose) const;
    /// Indices of one mode.
    ModeIndices evaluate(const Pose& pose, ActuatingMode mode) const;
    bool is_valid(const Pose& pose, ActuatingMode mode) const;
    /// valid_modes / is_valid by the indices alone, without joint limits and scene: for
    /// motion checks that certify feasibility along the whole motion themselves
    /// (Feasibility::check_motion), so that each sample does not pay for it again.
    ModeSet index_valid_modes(const Pose& pose) const;
    bool index_valid(const Pose& pose, ActuatingMode mode) const;

    const Mechanism& mechanism() const noexcept { return mechanism_; }
    const Thresholds& thresholds() const noexcept { return thresholds_; }
    const IndexOptions& options() const noexcept { return options_; }
    double normalizing_length() const noexcept { return length_; }
    /// The feasibility model every check applies; null without joint limits and scene.
    const Feasibility* feasibility() const noexcept { return feasibility_.get(); }
    const std::shared_ptr<const Feasibility>& feasibility_ptr() const noexcept { return feasibility_; }
    /// The static torque criterion; null without a torque limit in the geometry.
    const StaticTorqueLimit* torque_limit() const noexcept { return torque_limit_.get(); }
    /// Every per-mode criterion the evaluator applies: the static torque limit when the
    /// mechanism is loaded, then those of with_criterion() in the order added.
    const std::vector<std::shared_ptr<const ModeCriterion>>& criteria() const noexcept { return criteria_; }
    /// A copy that also applies `criterion` (not null: throws vam::Error) in every method.
    ModeEvaluator with_criterion(std::shared_ptr<const ModeCriterion> criterion) const;

    /// A copy for which only the modes in `modes` can be valid (valid_modes, is_valid
    /// and their index_ variants); evaluate() still reports every mode. Used to plan
    /// with a subset of the actuating modes, e.g. one mode as a fixed-actuation robot.
    ModeEvaluator restricted_to(ModeSet modes) const;
    ModeSet allowed_modes() const noexcept { return allowed_; }

private:
    ModeSet valid_modes(const Pose& pose, bool feasibility) const;
    bool is_valid(const Pose& pose, ActuatingMode mode, bool feasibility) const;
    /// The modes of `bits` (ModeSet bits) that pass every criterion.
    std::uint8_t criteria_filter(const Pose& pose, std::uint8_t bits) const;
    void apply_criteria(const Pose& pose, PoseEvaluation& out) const;

    Mechanism mechanism_;
    IndexOptions options_;
    Thresholds thresholds_;
    double length_;
    double min_inv_kappa_sq_;
    double min_cos_psi_;
    double min_cos_psi_sq_;
    std::shared_ptr<const Feasibility> feasibility_;
    ModeSet allowed_ = ModeSet::all();
    std::shared_ptr<const StaticTorqueLimit> torque_limit_;
    std::vector<std::shared_ptr<const ModeCriterion>> criteria_;
};

}  // namespace vam
