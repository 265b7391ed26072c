#pragma once
// Kinetostatic performance indices (docs/conventions.md section 3): the inverse condition number
// kappa_F^-1 (Eq. 9) and the transmission angle psi (Eqs. 10-14). The validity rule that
// combines them with feasibility and the per-mode criteria is vam/validity/mode_evaluator.hpp.

#include <array>
#include <string>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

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

}  // namespace vam
