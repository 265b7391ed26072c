#include "vam/kinematics/elastostatics_parameters.hpp"

#include <string>
#include <utility>

#include "dynamics_checks.hpp"

namespace vam {

void ElastostaticsParameters::validate() const {
    using detail::Bound;
    using detail::check_legs;
    const std::string e = "elastostatics.";
    if (length_unit_m) detail::check_value(e + "length_unit_m", *length_unit_m, Bound::Positive);
    if (actuator_stiffness) check_legs(e + "actuator_stiffness", *actuator_stiffness, Bound::Positive);
    for (const auto& [name, link] : {std::pair<const char*, const LinkStiffness*>{"proximal", &proximal},
                                     {"distal", &distal}}) {
        if (link->axial) check_legs(e + name + ".EA", *link->axial, Bound::Positive);
        if (link->bending) check_legs(e + name + ".EI", *link->bending, Bound::Positive);
    }
}

}  // namespace vam
