#pragma once
// Elastostatics of the VAM (docs/elastostatics.md): how far the platform gives under a
// static wrench in each actuating mode. An immutable ElastostaticModel, an
// ElastostaticData scratch, and free functions, as the dynamics (vam/dynamics/dynamics.hpp).
//
// Units: the pose is a vam::Pose as everywhere in the library (geometry units, radians);
// everything else is SI. The wrench w = (f_x, f_y, m_z) acts on the platform at P (N, N m,
// base frame); the deflection d = (dx, dy, dphi) is the small displacement of P and the
// platform's small rotation it causes (m, rad): d = C w, with C the 3x3 compliance matrix
// (m/N, m/(N m) = 1/N, rad/(N m)). C is symmetric positive semidefinite.
//
// Model: the actuator of each leg is a torsional spring on the joint it drives in the
// mode, each link an Euler-Bernoulli beam (or rigid), the passive joints free hinges,
// the platform rigid, the base fixed. Each leg has two free hinges, so it can only
// transmit a force along one line (through C_i, along the line of Eq. (5)); the leg is a
// spring along that line whose compliance is the virtual work of a unit force on the
// actuator and the beams, and the legs act in parallel on the platform.

#include <array>
#include <string>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/elastostatics_parameters.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"

namespace vam {

/// Whether a mode's compliance is bounded at a pose.
enum class ComplianceStatus {
    Ok,
    Unreachable,          ///< the pose is not reachable
    /// The mode's three force lines are concurrent or parallel (det A = 0, Eq. (5)), or
    /// within kParallelTolerance of it: the platform can move without deforming anything,
    /// C is unbounded.
    ParallelSingularity,
};

/// "ok", "unreachable", "parallel_singularity".
std::string to_string(ComplianceStatus status);

/// The scale-free distance to a parallel singularity below which C is reported
/// unbounded: |det N| / prod_i |n_i| of the force-line rows n_i = (u_i, m_i / rho), u_i the
/// unit direction and m_i the moment about P of a unit force along line i (the measure
/// of SingularityReport::parallel). C grows as 1 / r^2 at a distance r; the rounding of
/// its entries grows as 1e-16 / r relative to the largest, and that of w^T C w along its
/// stiff directions as 1e-16 / r^2: 1e-4 at this bound, where C is already some 10^10
/// times its value away from singularities (about 0.1 micrometre from one on a table-top arm).
constexpr double kParallelTolerance = 1e-6;

/// C of one mode. `matrix` holds +infinity in every entry unless status is Ok (never a
/// finite number where the compliance is unbounded, never NaN).
struct ModeCompliance {
    Eigen::Matrix3d matrix;
    ComplianceStatus status = ComplianceStatus::Unreachable;
    bool bounded() const noexcept { return status == ComplianceStatus::Ok; }
};

/// d = C w of one mode: `displacement` = (dx m, dy m, dphi rad), +infinity in every
/// entry unless status is Ok.
struct ModeDeflection {
    Eigen::Vector3d displacement;
    ComplianceStatus status = ComplianceStatus::Unreachable;
    bool bounded() const noexcept { return status == ComplianceStatus::Ok; }
    /// |(dx, dy)|, metres; +infinity unless status is Ok.
    double translation() const noexcept;
};

/// One leg's spring for one actuation: the unit wrench of its force line at P,
/// (u_x, u_y, (C_i - P) x u), and the compliance along that line (m/N): the displacement
/// of C_i along u under a unit force along u, passive joints free.
struct LegSpring {
    Eigen::Vector3d line;
    double compliance = 0.0;
};

/// A link's compliances in SI, from its length l and its EA, EI (0 when rigid).
struct LinkCompliance {
    double axial = 0.0;    ///< l / EA, m/N
    double bending = 0.0;  ///< l / (3 EI), 1/(N m): times M^2 (a moment per unit force, m), the share of a link bent by M at one end and 0 at the other
};

/// The mechanism with its stiffnesses resolved (defaults applied) in SI units.
/// Immutable and cheap to copy; built once, used by every call.
class ElastostaticModel {
public:
    /// The geometry's elastostatics object, or, when it has none, a rigid mechanism (every
    /// C = 0). A front end that needs a real model checks geometry().elastostatics first.
    explicit ElastostaticModel(const Mechanism& mechanism);
    /// Validates `parameters`; throws vam::Error naming the key.
    ElastostaticModel(const Mechanism& mechanism, const ElastostaticsParameters& parameters);

    const Mechanism& mechanism() const noexcept { return mechanism_; }
    const ElastostaticsParameters& parameters() const noexcept { return parameters_; }
    /// Metres per geometry unit: the object's length_unit_m, else the dynamics object's, else 1.
    double length_unit() const noexcept { return length_unit_; }
    /// 1 / k_i, rad/(N m); 0 for a rigid actuator.
    double actuator_compliance(int leg) const noexcept { return actuator_[leg]; }
    const LinkCompliance& proximal(int leg) const noexcept { return proximal_[leg]; }
    const LinkCompliance& distal(int leg) const noexcept { return distal_[leg]; }
    /// The model's value of rho (Mechanism::characteristic_length) in metres.
    double characteristic_length_m() const noexcept { return rho_m_; }

private:
    Mechanism mechanism_;
    ElastostaticsParameters parameters_;
    double length_unit_ = 1.0, rho_m_ = 1.0;
    std::array<double, 3> actuator_{};
    std::array<LinkCompliance, 3> proximal_{}, distal_{};
};

/// Per-pose workspace, filled by the functions below. Reuse one per thread: no call allocates.
struct ElastostaticData {
    Posture posture;
    bool reachable = false;
    /// springs[leg][actuation]: index 0 = alpha driven, 1 = delta driven.
    std::array<std::array<LegSpring, 2>, 3> springs;
    std::array<ModeCompliance, 8> compliance;  ///< compliances() results, index = mode number - 1
    std::array<ModeDeflection, 8> deflection;  ///< deflections() results, index = mode number - 1
};

/// Fills data.posture and data.springs for `pose`; false (and data.reachable false) when
/// the pose is unreachable. The functions below call it; it is public for callers that
/// combine the legs' springs themselves.
bool compute_leg_springs(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose);

/// C of one mode at `pose`.
ModeCompliance compliance(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose,
                          ActuatingMode mode);
/// C of all eight modes at `pose` (index = mode number - 1), the legs' springs computed
/// once; the result lives in data.compliance.
const std::array<ModeCompliance, 8>& compliances(const ElastostaticModel& model, ElastostaticData& data,
                                                 const Pose& pose);
/// d = C w of one mode at `pose`; throws vam::Error for a non-finite wrench.
ModeDeflection deflection(const ElastostaticModel& model, ElastostaticData& data, const Pose& pose,
                          ActuatingMode mode, const Eigen::Vector3d& wrench);
/// d = C w of all eight modes (index = mode number - 1); the result lives in
/// data.deflection. Throws vam::Error for a non-finite wrench.
const std::array<ModeDeflection, 8>& deflections(const ElastostaticModel& model, ElastostaticData& data,
                                                 const Pose& pose, const Eigen::Vector3d& wrench);

}  // namespace vam
