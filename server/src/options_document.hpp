#pragma once
// GET /api/options (docs/serve.md): the options POST /api/plan takes, from the request
// layer's table, and the model the server serves (what the page cannot set).

#include <nlohmann/json.hpp>

#include "vam/kinematics/indices.hpp"

namespace vam::server {

/// {"command": "plan", "options": [{"key", "flag", "type", "unit", "min", "max",
/// "min_exclusive", "zero_ok", "default", "help", "bounds", "choices"}, ...] (the plan
/// options the server takes, in table order; min, max and default null when none),
/// "served": {"min_inv_kappa", "max_psi_deg", "torque_limit", "roadmap"}}.
nlohmann::json options_document(const Thresholds& thresholds, bool torque_limit, bool roadmap);

}  // namespace vam::server
