#pragma once
// What stands around the mechanism (docs/conventions.md section 7): obstacles, the widths of its
// links and platform, a clearance, layers and self-interference. The scene is plain
// data; feasibility.hpp checks poses and motions against it.

#include <optional>
#include <string>
#include <vector>

#include "vam/kinematics/geometry.hpp"

namespace vam {

/// A filled obstacle: a simple polygon (any orientation in the file; stored counter-
/// clockwise) or a disc.
struct Obstacle {
    enum class Shape { Polygon, Circle };
    Shape shape = Shape::Polygon;
    std::vector<Vec2> polygon;  ///< vertices, not closed (the last differs from the first)
    Vec2 center = Vec2::Zero();
    double radius = 0.0;
    /// The layers it occupies; std::nullopt = every layer.
    std::optional<std::vector<int>> layers;

    bool on_layer(int layer) const;
};

/// The layer of each body kind: bodies collide only with obstacles and bodies on their layer.
struct BodyLayers {
    int proximal = 0;
    int distal = 1;
    int platform = 2;
};

struct Scene {
    std::vector<Obstacle> obstacles;
    double link_radius = 0.1;      ///< links are capsules of this radius about their segment
    double platform_radius = 0.0;  ///< the platform triangle grown by this much
    double clearance = 0.0;        ///< collision-free: every distance > clearance
    BodyLayers layers;
    bool self_interference = true;  ///< non-adjacent bodies on one layer must keep apart

    /// Bounds (docs/conventions.md section 7): polygon vertices over the whole scene (a
    /// circle counts as one), so that one pose check costs a bounded time; layer numbers
    /// in [-kMaxLayer, kMaxLayer].
    static constexpr std::size_t kMaxVertices = 256;
    static constexpr int kMaxLayer = 1000000;

    /// Throws vam::Error naming the item ("scene obstacle 3", "scene.link_radius"),
    /// obstacles numbered from 1: a polygon with fewer than 3 vertices, self-
    /// intersecting or of zero area, a circle radius <= 0, non-finite values, negative
    /// radii or clearance.
    void validate(const std::string& source = "scene") const;

    /// Parses the scene JSON of docs/conventions.md section 7 (every key optional; unknown keys are errors),
    /// orients the polygons counter-clockwise and validates.
    static Scene from_json(const std::string& text, const std::string& source = "scene");
    /// Reads and parses a file; Error::Kind::Io if it cannot be read.
    static Scene load(const std::string& path);
    std::string to_json() const;
};

}  // namespace vam
