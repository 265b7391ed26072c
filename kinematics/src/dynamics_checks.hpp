#pragma once
// The value checks shared by the parsers of the geometry file's optional objects and
// their validate() (DynamicsParameters, ElastostaticsParameters), so that a key is
// judged the same way however it was given.

#include <string>

#include "vam/kinematics/dynamics_parameters.hpp"

namespace vam::detail {

enum class Bound { Finite, NonNegative, Positive };

/// Throws invalid input naming `field` unless `value` is finite and within `bound`.
void check_value(const std::string& field, double value, Bound bound);
/// check_value on each leg, named field[0], field[1], field[2].
void check_legs(const std::string& field, const LegValues& values, Bound bound);

}  // namespace vam::detail
