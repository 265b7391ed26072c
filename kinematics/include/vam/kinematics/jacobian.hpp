#pragma once
// Velocity model of the VAM: the direct Jacobian A (Eq. 5), the diagonal inverse
// Jacobian B (Eq. 6), J = A^-1 B (Eq. 7) and K = J^-1 = B^-1 A (Eq. 8), with A t = B qdot
// and t = [xdot, ydot, phidot].

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam {

/// Line of action of leg i's actuation force on the platform: through C_i along
/// `direction` (B_iC_i when alpha_i is driven; A_iC_i when delta_i is driven under the
/// relative drive; A_iB_i when delta_i is driven through the parallelogram).
/// `direction` is c_i - h_i of Eq. (5), unnormalised.
struct ForceLine {
    Vec2 point;
    Vec2 direction;
};
ForceLine force_line(const Mechanism& mechanism, const Posture& posture, int leg, Actuation actuation);

/// Row i of A: [d_i^T, -d_i^T E (p - c_i)] with d_i the force-line direction (Eq. 5).
Eigen::RowVector3d direct_jacobian_row(const Mechanism& mechanism, const Posture& posture, int leg,
                                       Actuation actuation);
/// B_ii: (c_i - b_i)^T E (b_i - a_i) when alpha_i is driven, its opposite when
/// delta_i is driven (Eq. 6 with the idle rate eliminated; docs/conventions.md section 2).
double inverse_jacobian_entry(const Mechanism& mechanism, const Posture& posture, int leg,
                              Actuation actuation);

Eigen::Matrix3d direct_jacobian(const Mechanism& mechanism, const Posture& posture, ActuatingMode mode);
Eigen::Vector3d inverse_jacobian_diagonal(const Mechanism& mechanism, const Posture& posture,
                                          ActuatingMode mode);

/// K = B^-1 A, maps the twist to the actuated rates; empty at a serial singularity.
std::optional<Eigen::Matrix3d> actuated_rates_jacobian(const Mechanism& mechanism, const Posture& posture,
                                                       ActuatingMode mode);
/// J = A^-1 B, maps the actuated rates to the twist; empty at a parallel singularity.
std::optional<Eigen::Matrix3d> kinematic_jacobian(const Mechanism& mechanism, const Posture& posture,
                                                  ActuatingMode mode);

/// Distances to the two kinds of singularity, each scale-free in [0, 1].
struct SingularityReport {
    /// min_i |B_ii| / (l1_i l2_i) = |sin| of the angle at B_i; 0 when A_i, B_i, C_i align.
    double serial = 1.0;
    int serial_leg = 0;
    /// |det A| / prod_i |A_i| (Hadamard ratio of the normalised A); 0 when the force
    /// lines H_iC_i are concurrent or parallel.
    double parallel = 1.0;
    /// "serial", "parallel" or "none": which one is nearer, when below `threshold`.
    std::string nearest(double threshold = 1e-2) const;
};
SingularityReport singularity_report(const Mechanism& mechanism, const Posture& posture,
                                     ActuatingMode mode, double normalizing_length);

}  // namespace vam
