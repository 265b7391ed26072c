#pragma once
// Kinetostatic performance indices (docs/conventions.md section 3): the inverse condition number
// kappa_F^-1 (Eq. 9) and the transmission angle psi (Eqs. 10-14), and validity.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/feasibility.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/mode_criterion.hpp"
#include "vam/kinematics/static_torque_limit.hpp"

namespace vam {

/// Which matrix kappa_F^-1 is taken of.
/// J: the kinematic Jacobian of Eq. (7) normalised as t_n = [xdot/L, ydot/L, phidot];
///    default L = rho. The paper's definition, and the default.
/// A: the direct Jacobian A diag(1, 1, 1/L) alone; default L = kDefaultDirectLength.
///    It follows the paper's Table 2 kappa column closely (see docs/paper-mapping.md).
enum class ConditionIndex { J, A };

std::string to_string(ConditionIndex index);
ConditionIndex parse_condition_index(const std::string& text);

/// Default normalising length of the A index.
constexpr double kDefaultDirectLength = 8.0;

struct IndexOptions {
    ConditionIndex index = ConditionIndex::J;
    /// Normalising length; 0 selects the index's default (rho for J,
    /// kDefaultDirectLength for A).
    double normalizing_length = 0.0;

    void validate() const;  ///< throws vam::Error for a negative or non-finite length
    double length(const Mechanism& mechanism) const;  ///< the length actually used
};

/// A pose is valid in a mode when reachable, kappa_F^-1 > min_inv_kappa and
/// psi < max_psi_deg (strictly).
struct Thresholds {
    double min_inv_kappa = 0.15;
    double max_psi_deg = 75.0;

    void validate() const;  ///< min_inv_kappa in [0, 1), max_psi_deg in (0, 90]
    /// Tightened by margins (planning keeps motions inside both thresholds).
    Thresholds tightened(double inv_kappa_margin, double psi_margin_deg) const;
};

/// kappa_F(M)^-1 = m / sqrt(tr(M^T M) tr((M^T M)^-1)) for a square M, by the plain
/// formula (Eq. 9); 0 when M is singular. For tests and general use.
double inverse_condition_number(const Eigen::Matrix3d& m);

/// kappa_F^-1 of the index chosen by `options`, computed without dividing by B_ii or
/// det A (docs/conventions.md section 3), so it is exactly 0 at both kinds of singularity.
double inverse_condition_number(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode,
                                const IndexOptions& options);

/// Transmission angle of every leg, by the vector construction of docs/conventions.md section 3.
struct TransmissionAngles {
    std::array<double, 3> cos_psi{};  ///< cos psi_i in [0, 1]
    double max_psi_deg = 90.0;        ///< psi = max psi_i (Eq. 14), degrees
    int worst_leg = 0;                ///< the leg attaining the maximum
};
TransmissionAngles transmission_angles(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode);
/// psi in degrees (Eq. 14).
double transmission_angle(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode);

/// Indices of one mode at a pose.
struct ModeIndices {
    double inv_kappa = 0.0;  ///< kappa_F^-1
    double cos_psi = 0.0;    ///< min_i cos psi_i = cos psi
    bool valid = false;
    /// max_i |tau_i| / limit_i of the static torques (docs/conventions.md section 11) when
    /// the geometry has a torque limit, +infinity where they do not exist; 0 otherwise.
    double static_torque_ratio = 0.0;
    double psi_deg() const;  ///< acos(cos_psi) in degrees
};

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
