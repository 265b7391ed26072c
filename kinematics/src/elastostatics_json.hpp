#pragma once
// The geometry file's "elastostatics" object (docs/elastostatics.md): read with every
// key checked and named, written back so that reading it again gives the same
// parameters.

#include <string>

#include <nlohmann/json.hpp>

#include "vam/kinematics/elastostatics_parameters.hpp"

namespace vam::detail {

/// `field` names the object in messages (e.g. "geometry.json.elastostatics").
ElastostaticsParameters read_elastostatics(const nlohmann::json& j, const std::string& field);
nlohmann::json elastostatics_json(const ElastostaticsParameters& parameters);

}  // namespace vam::detail
