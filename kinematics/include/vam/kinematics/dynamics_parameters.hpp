#pragma once
// The inertial parameters of a VAM: the optional "dynamics" object of the geometry
// file (docs/conventions.md section 11; docs/dynamics.md). Plain data: DynamicsModel
// (dynamics.hpp) resolves the defaults and converts to SI units.

#include <array>
#include <optional>

#include <Eigen/Core>

namespace vam {

enum class DriveModel;

/// One value per leg (index 0-2 = legs 1-3). The file accepts a number for all legs.
using LegValues = std::array<double, 3>;

/// A rod of the leg: A_iB_i (proximal) or B_iC_i (distal).
struct LinkInertia {
    LegValues mass{};                    ///< kg
    LegValues com{{0.5, 0.5, 0.5}};      ///< fraction of the way from the link's first joint
    std::optional<LegValues> inertia;    ///< kg m^2 about the centre of mass; default m l^2 / 12
};

/// The platform: centre of mass at P.
struct PlatformInertia {
    double mass = 0.0;                   ///< kg
    std::optional<double> inertia;       ///< kg m^2; default m rho^2 / 4 (uniform equilateral plate)
};

/// A load rigidly fixed on the platform.
struct PayloadInertia {
    double mass = 0.0;                   ///< kg
    double inertia = 0.0;                ///< kg m^2 about its centre of mass (default: a point mass)
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< centre of mass in the platform frame, geometry units
};

/// The parallelogram of the `parallelogram` drive: the crank A_iE_i along theta_i + 180 degrees
/// and the coupler E_iD_i parallel to A_iB_i, both uniform rods.
struct ParallelogramInertia {
    std::optional<LegValues> crank_length;  ///< geometry units; default half the proximal length
    LegValues crank_mass{};                 ///< kg
    LegValues coupler_mass{};               ///< kg
};

struct DynamicsParameters {
    double length_unit_m = 1.0;          ///< metres per geometry length unit
    LinkInertia proximal, distal;
    PlatformInertia platform;
    PayloadInertia payload;
    LegValues rotor_inertia{};           ///< kg m^2, reflected onto the leg's actuated coordinate
    std::optional<ParallelogramInertia> parallelogram;
    Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  ///< m/s^2 in the base frame
    std::optional<LegValues> max_torque;  ///< N m per actuator; none = unlimited

    /// Throws vam::Error (invalid input) naming the key, e.g. "dynamics.proximal.mass[2]":
    /// non-finite values, negative masses or inertias, a non-positive length unit, crank
    /// length or torque limit, a parallelogram without the parallelogram drive.
    void validate(DriveModel drive) const;
};

}  // namespace vam
