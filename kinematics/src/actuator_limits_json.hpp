#pragma once
// The geometry file's "actuator_limits" object (actuator_limits.hpp) from and to JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "vam/kinematics/actuator_limits.hpp"

namespace vam::detail {

/// Reads the object; unknown keys and values that are not numbers are errors naming the
/// key (the values themselves are judged by ActuatorLimits::validate()).
ActuatorLimits read_actuator_limits(const nlohmann::json& j, const std::string& field);
nlohmann::json actuator_limits_json(const ActuatorLimits& limits);

}  // namespace vam::detail
