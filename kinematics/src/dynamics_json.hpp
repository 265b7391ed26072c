#pragma once
// The geometry file's "dynamics" object (docs/conventions.md section 11): read with
// every key checked and named, written back so that reading it again gives the same
// parameters.

#include <string>

#include <nlohmann/json.hpp>

#include "vam/kinematics/dynamics_parameters.hpp"

namespace vam::detail {

/// `field` names the object in messages (e.g. "geometry.json.dynamics").
DynamicsParameters read_dynamics(const nlohmann::json& j, const std::string& field);
nlohmann::json dynamics_json(const DynamicsParameters& parameters);

}  // namespace vam::detail
