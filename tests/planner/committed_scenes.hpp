#pragma once
// The committed example scenes (examples/scenes/), read for tests, and a scene with one
// more disc.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vam/collision/scene.hpp"

namespace vam::test {

inline std::shared_ptr<const Scene> committed_scene(const std::string& name) {
    return std::make_shared<const Scene>(Scene::load(std::string(VAM_SOURCE_DIR) + "/examples/scenes/" + name));
}

/// `scene` with one more disc obstacle on `layers` (std::nullopt: every layer).
inline std::shared_ptr<const Scene> with_disc(const Scene& scene, double x, double y, double r,
                                              std::optional<std::vector<int>> layers) {
    Scene s = scene;
    Obstacle o;
    o.shape = Obstacle::Shape::Circle;
    o.center = Vec2(x, y);
    o.radius = r;
    o.layers = std::move(layers);
    s.obstacles.push_back(o);
    s.validate();
    return std::make_shared<const Scene>(s);
}

}  // namespace vam::test
