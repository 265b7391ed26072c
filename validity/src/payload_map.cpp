// The payload map of docs/dynamics.md, "Payload capacity".

#include "vam/validity/payload_map.hpp"

#include <cmath>
#include <limits>

#include "vam/base/error.hpp"

namespace vam {

PayloadMap payload_map(const PayloadCapacity& capacity, const ModeEvaluator& kinematic, double phi, int grid) {
    require_finite("phi", phi);
    PayloadMap map;
    map.phi = phi;
    map.grid = PositionGrid::covering(kinematic.mechanism().reachable_box(phi), grid);
    const double none = std::numeric_limits<double>::infinity(), unbounded = std::numeric_limits<double>::max();
    for (auto& v : map.kg) v.assign(map.grid.size(), none);
    map.best.assign(map.grid.size(), 0);
    for (int iy = 0; iy < map.grid.ny; ++iy) {
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            const Vec2 p = map.grid.node(ix, iy);
            const Pose pose{p.x(), p.y(), phi};
            const ModeSet valid = kinematic.valid_modes(pose);
            if (valid.empty()) continue;
            const std::size_t i = map.grid.index(ix, iy);
            const auto kg = capacity.kg(pose);
            for (int m = 0; m < 8; ++m) {
                if (!kg[m] || !valid.contains(ActuatingMode::from_number(m + 1))) continue;
                const double v = std::isfinite(*kg[m]) ? *kg[m] : unbounded;
                map.kg[m][i] = v;
                if (map.best[i] == 0 || v > map.kg[8][i]) {
                    map.kg[8][i] = v;
                    map.best[i] = m + 1;
                }
            }
        }
    }
    return map;
}

}  // namespace vam
