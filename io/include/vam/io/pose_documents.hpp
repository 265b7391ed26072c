#pragma once
// JSON documents of poses evaluated in the actuating modes: the columns of `vam indices`
// as arrays (docs/conventions.md sections 6 and 9) and the valid-mode map of one
// orientation (section 12).

#include <vector>

#include <nlohmann/json.hpp>

#include "vam/validity/mode_evaluator.hpp"

namespace vam::io {

/// The keys of `vam indices` as arrays, one entry per pose: reachable, inv_kappa,
/// psi_deg, valid (booleans as true/false), within_limits and collision_free when the
/// evaluator has a feasibility model. For mode 0 the per-mode keys hold eight values per
/// pose (modes 1..8); for mode 1-8 one. Also, per pose, the posture (b, c: the elbows
/// and platform points, null when unreachable) and the joint angles alpha_deg,
/// delta_deg (docs/conventions.md section 7). `phi` of each pose in radians.
nlohmann::json indices_document(const ModeEvaluator& evaluator, const std::vector<Pose>& poses, int mode);

/// The number of valid modes on a grid of `grid` nodes along the longer side of the
/// reachable box at `phi` (radians): {"phi_deg", "x": [...], "y": [...],
/// "valid_modes": [[...] per y]}. Throws vam::Error for a grid outside
/// PositionGrid's bounds.
nlohmann::json valid_mode_map_document(const ModeEvaluator& evaluator, double phi, int grid);

}  // namespace vam::io
