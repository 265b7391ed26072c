#pragma once
// The stiffness parameters of a VAM: the optional "elastostatics" object of the
// geometry file (docs/elastostatics.md). Plain data, read and checked with the rest of
// the geometry file so that a bad key is reported whatever command reads the file;
// the elastostatic model itself (vam::elastostatics, vam/elastostatics/compliance.hpp)
// resolves the defaults and computes the compliance.

#include <optional>

#include "vam/kinematics/dynamics_parameters.hpp"  // LegValues

namespace vam {

/// A link A_iB_i (proximal) or B_iC_i (distal) as a planar Euler-Bernoulli beam between
/// its two joints. An absent value is an infinite one: without `axial` the link does not
/// stretch, without `bending` it does not bend, without either it is rigid.
struct LinkStiffness {
    std::optional<LegValues> axial;    ///< EA, N (the file's "EA")
    std::optional<LegValues> bending;  ///< EI, N m^2 (the file's "EI")
    bool rigid() const noexcept { return !axial && !bending; }
};

struct ElastostaticsParameters {
    /// Metres per geometry length unit; default the dynamics object's, else 1.
    std::optional<double> length_unit_m;
    /// k_i, N m/rad, on the joint leg i drives in the active mode (alpha_i, or the
    /// elbow delta_i under the relative drive, or theta_i through the parallelogram under
    /// the parallelogram drive); absent = a rigid actuator.
    std::optional<LegValues> actuator_stiffness;
    LinkStiffness proximal, distal;

    /// Throws vam::Error (invalid input) naming the key, e.g.
    /// "elastostatics.distal.EI[1]": a non-finite value, a value that is not > 0 (a zero
    /// stiffness would leave the platform free: leave the key out for a rigid part).
    void validate() const;
};

}  // namespace vam
