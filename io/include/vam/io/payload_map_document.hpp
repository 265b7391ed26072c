#pragma once
// The payload layer of the valid-mode map (docs/dynamics.md, "Payload capacity";
// the server's /api/map).

#include <memory>

#include <nlohmann/json.hpp>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/scene.hpp"

namespace vam::io {

/// The largest grid (nodes along the longer side) that gets the payload layer.
constexpr int kPayloadLayerGrid = 201;

/// When the evaluator's mechanism has a torque limit and gravity and `grid` is at most
/// kPayloadLayerGrid, adds to `doc` (a
/// valid_mode_map_document of the same phi and grid) "payload_kg": per node of the grid,
/// the VAM's payload capacity in kg (the best mode valid there by the indices, joint
/// limits and `scene`), null where no mode is valid or the weight loads no actuator; and
/// "payload_mode": that mode, 0 where none. Adds nothing otherwise.
void add_payload_layer(nlohmann::json& doc, const ModeEvaluator& evaluator, std::shared_ptr<const Scene> scene,
                       double phi, int grid);

}  // namespace vam::io
