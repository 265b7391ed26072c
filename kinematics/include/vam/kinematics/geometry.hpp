#pragma once
// The mechanism's dimensions (docs/conventions.md section 1) and its immutable model.

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/actuator_limits.hpp"
#include "vam/kinematics/dynamics_parameters.hpp"
#include "vam/kinematics/elastostatics_parameters.hpp"
#include "vam/kinematics/joint_limits.hpp"

namespace vam {

using Vec2 = Eigen::Vector2d;

namespace detail {
/// The z component of u x v for plane vectors.
inline double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }
}  // namespace detail

/// How delta_i is measured. Relative: angle of B_iC_i relative to A_iB_i, as in the
/// paper's Eqs. (1)-(3) (the default; the paper's tables use it). Parallelogram: the
/// absolute direction of B_iC_i, as the hardware's base-mounted parallelogram drives it.
enum class DriveModel { Relative, Parallelogram };

std::string to_string(DriveModel drive);
/// Parses "relative" or "parallelogram"; throws vam::Error otherwise.
DriveModel parse_drive_model(const std::string& text);

/// Every dimension of the 3-RRR VAM; defaults are the paper's mechanism.
struct Geometry {
    std::array<Vec2, 3> base_points;      ///< A_i in the base frame
    std::array<Vec2, 3> platform_points;  ///< c_i in the platform frame (about P)
    std::array<double, 3> proximal_lengths{{3.0, 3.0, 3.0}};  ///< |A_iB_i|
    std::array<double, 3> distal_lengths{{3.0, 3.0, 3.0}};    ///< |B_iC_i|
    WorkingMode working_mode;
    DriveModel drive = DriveModel::Relative;
    JointLimits joint_limits;  ///< docs/conventions.md section 7; empty (the default) = unlimited joints
    /// Masses and inertias (docs/dynamics.md); none (the default) = a kinematic model only.
    std::optional<DynamicsParameters> dynamics;
    /// Velocity, acceleration and jerk limits per actuator (docs/dynamics.md, "Actuator
    /// limits"): the timing's defaults; empty (the default) = the timing options' own.
    ActuatorLimits actuator_limits;
    /// Stiffnesses (docs/elastostatics.md), used by vam::elastostatics; none (the default) =
    /// no elastostatic model.
    std::optional<ElastostaticsParameters> elastostatics;

    Geometry();  ///< the paper's mechanism

    /// Throws vam::Error naming the field: non-finite values, non-positive lengths,
    /// degenerate (collinear) base or platform triangles, a platform point at P, bad
    /// joint limits, bad dynamics, actuator limits or elastostatics parameters.
    void validate() const;

    /// Parses the JSON geometry format of docs/conventions.md section 1; every key is optional,
    /// unknown keys and impossible values are errors. `source` names the input in
    /// messages.
    static Geometry from_json(const std::string& text, const std::string& source = "geometry");
    /// Reads and parses a JSON file; Error::Kind::Io if it cannot be read.
    static Geometry load(const std::string& path);
    std::string to_json() const;
};

/// Axis-aligned box in the position plane.
struct Box2 {
    Vec2 lo, hi;
};

/// Validated, immutable model with the quantities derived from a Geometry.
/// Cheap to copy; every evaluation function takes it by const reference.
class Mechanism {
public:
    Mechanism();  ///< the paper's mechanism
    explicit Mechanism(const Geometry& geometry);  ///< validates; throws vam::Error

    const Geometry& geometry() const noexcept { return geometry_; }
    /// rho: mean distance from P to the C_i (5/sqrt(3) for the paper's platform).
    /// The default normalising length of the J index and the metric's angle scale.
    double characteristic_length() const noexcept { return rho_; }
    /// Reach of leg i: |A_iC_i| must lie in (min_reach, max_reach] and be non-zero.
    double min_reach(int leg) const noexcept { return reach_min_[leg]; }
    double max_reach(int leg) const noexcept { return reach_max_[leg]; }
    /// A box containing every reachable position P at orientation phi (radians).
    Box2 reachable_box(double phi) const;
    /// A box containing every reachable position P at any orientation.
    Box2 reachable_box() const;

private:
    Geometry geometry_;
    double rho_ = 0.0;
    std::array<double, 3> reach_min_{}, reach_max_{};
};

}  // namespace vam
