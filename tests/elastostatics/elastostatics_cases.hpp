#pragma once
// The mechanisms the elastostatics tests share: the paper's geometry at a table-top scale
// under both drives, with per-leg stiffnesses that differ (so that a leg index mixed up
// shows), and the links rigid, flexible, or flexible in one way only.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vam/elastostatics/compliance.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/jacobian.hpp"

namespace vam::test {

/// Which links deform, and how.
enum class Links { Rigid, Flexible, ProximalOnly, DistalOnly, AxialOnly, BendingOnly };

inline const std::vector<Links>& all_link_cases() {
    static const std::vector<Links> cases{Links::Rigid,      Links::Flexible,  Links::ProximalOnly,
                                          Links::DistalOnly, Links::AxialOnly, Links::BendingOnly};
    return cases;
}

inline const char* links_name(Links links) {
    switch (links) {
        case Links::Rigid: return "rigid links";
        case Links::Flexible: return "flexible links";
        case Links::ProximalOnly: return "flexible proximal links";
        case Links::DistalOnly: return "flexible distal links";
        case Links::AxialOnly: return "links flexible axially";
        case Links::BendingOnly: return "links flexible in bending";
    }
    return "?";
}

/// The "elastostatics" object: actuators 1500, 2000, 2600 N m/rad, and aluminium-like
/// links whose axial compliance is made large enough (EA about 3e5 N) to weigh in the
/// results beside bending and the actuators. `scale` multiplies every stiffness.
inline std::string elastostatics_json(Links links, double scale = 1.0, bool same_legs = false) {
    auto legs = [&](double a, double b, double c) {
        if (same_legs) b = c = a;
        return "[" + std::to_string(scale * a) + ", " + std::to_string(scale * b) + ", " + std::to_string(scale * c) + "]";
    };
    const bool prox = links == Links::Flexible || links == Links::ProximalOnly || links == Links::AxialOnly ||
                      links == Links::BendingOnly;
    const bool dist = links == Links::Flexible || links == Links::DistalOnly || links == Links::AxialOnly ||
                      links == Links::BendingOnly;
    const bool axial = links != Links::BendingOnly, bending = links != Links::AxialOnly;
    auto link = [&](double ea, double ei) {
        std::string s = "{";
        if (axial) s += "\"EA\": " + legs(ea, 1.2 * ea, 0.8 * ea);
        if (axial && bending) s += ", ";
        if (bending) s += "\"EI\": " + legs(ei, 0.9 * ei, 1.15 * ei);
        return s + "}";
    };
    std::string s = "{\"length_unit_m\": 0.05, \"actuator_stiffness\": " + legs(1500, 2000, 2600);
    if (prox) s += ", \"proximal\": " + link(3e5, 320);
    if (dist) s += ", \"distal\": " + link(2.5e5, 250);
    return s + "}";
}

inline Mechanism elastic_mechanism(DriveModel drive, Links links, double scale = 1.0, bool same_legs = false) {
    return Mechanism(Geometry::from_json("{\"drive\": \"" + to_string(drive) +
                                         "\", \"elastostatics\": " + elastostatics_json(links, scale, same_legs) + "}"));
}

/// D C D with D = diag(1, 1, rho): every entry in m/N, so that entries can be compared
/// on one scale.
inline Eigen::Matrix3d scaled(const Eigen::Matrix3d& c, double rho) {
    const Eigen::Vector3d d(1.0, 1.0, rho);
    return d.asDiagonal() * c * d.asDiagonal();
}

/// Largest |entry| of D (a - b) D relative to that of D b D.
inline double relative_difference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double rho) {
    return (scaled(a, rho) - scaled(b, rho)).cwiseAbs().maxCoeff() / scaled(b, rho).cwiseAbs().maxCoeff();
}

/// Poses at least `min_parallel` from a parallel singularity in `mode` (the scale-free
/// measure of singularity_report) and `min_serial` from a serial one.
inline bool well_conditioned(const Mechanism& m, const Pose& pose, ActuatingMode mode, double min_parallel = 0.05,
                             double min_serial = 0.05) {
    Posture q;
    if (!inverse_kinematics(m, pose, q)) return false;
    const SingularityReport r = singularity_report(m, q, mode, m.characteristic_length());
    return r.parallel >= min_parallel && r.serial >= min_serial;
}

}  // namespace vam::test
