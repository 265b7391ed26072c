#include <cmath>

#include "vam/elastostatics/compliance.hpp"

namespace vam {

ElastostaticModel::ElastostaticModel(const Mechanism& mechanism)
    : ElastostaticModel(mechanism, mechanism.geometry().elastostatics.value_or(ElastostaticsParameters{})) {}

ElastostaticModel::ElastostaticModel(const Mechanism& mechanism, const ElastostaticsParameters& parameters)
    : mechanism_(mechanism), parameters_(parameters) {
    parameters_.validate();
    const Geometry& g = mechanism.geometry();
    if (parameters_.length_unit_m) length_unit_ = *parameters_.length_unit_m;
    else if (g.dynamics) length_unit_ = g.dynamics->length_unit_m;
    rho_m_ = length_unit_ * mechanism.characteristic_length();
    // An absent stiffness is an infinite one: its compliance is 0.
    auto link = [](const LinkStiffness& s, int leg, double length) {
        LinkCompliance c;
        if (s.axial) c.axial = length / (*s.axial)[leg];
        if (s.bending) c.bending = length / (3.0 * (*s.bending)[leg]);
        return c;
    };
    for (int i = 0; i < 3; ++i) {
        if (parameters_.actuator_stiffness) actuator_[i] = 1.0 / (*parameters_.actuator_stiffness)[i];
        proximal_[i] = link(parameters_.proximal, i, length_unit_ * g.proximal_lengths[i]);
        distal_[i] = link(parameters_.distal, i, length_unit_ * g.distal_lengths[i]);
    }
}

}  // namespace vam
