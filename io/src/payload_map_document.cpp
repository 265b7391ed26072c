#include "vam/io/payload_map_document.hpp"

#include <cmath>
#include <limits>

#include "vam/validity/payload_map.hpp"

namespace vam::io {

void add_payload_layer(nlohmann::json& doc, const ModeEvaluator& evaluator, std::shared_ptr<const Scene> scene,
                       double phi, int grid) {
    // Up to kPayloadLayerGrid nodes a side: the layer doubles the map's time and
    // quintuples its size (measured at the 1001-node cap: 8.4 s and 10 MB against 3.6 s and 2 MB).
    if (grid > kPayloadLayerGrid) return;
    const auto capacity = PayloadCapacity::of(evaluator.mechanism());
    if (!capacity) return;
    const ModeEvaluator kinematic(without_torque_limit(evaluator.mechanism()), evaluator.options(),
                                  evaluator.thresholds(), std::move(scene));
    const PayloadMap map = payload_map(*capacity, kinematic.restricted_to(evaluator.allowed_modes()), phi, grid);
    nlohmann::json kg = nlohmann::json::array(), mode = nlohmann::json::array();
    for (int iy = 0; iy < map.grid.ny; ++iy) {
        nlohmann::json row = nlohmann::json::array();
        std::vector<int> best(static_cast<std::size_t>(map.grid.nx));
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            const std::size_t i = map.grid.index(ix, iy);
            const double v = map.kg[8][i];
            if (std::isfinite(v) && v < std::numeric_limits<double>::max()) row.push_back(std::round(v * 1e4) / 1e4);
            else row.push_back(nullptr);
            best[static_cast<std::size_t>(ix)] = map.best[i];
        }
        kg.push_back(std::move(row));
        mode.push_back(std::move(best));
    }
    doc["payload_kg"] = std::move(kg);
    doc["payload_mode"] = std::move(mode);
}

}  // namespace vam::io
