#pragma once
// Pictures of a scene (docs/conventions.md section 7): obstacles over an SvgMap, and the map of where
// feasibility (joint limits, scene) removes poses that the indices alone would allow.

#include <string>
#include <vector>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/scene.hpp"
#include "vam/render/palette.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam {

/// What a group of the scene's obstacles blocks, as the pictures say it.
struct ObstacleLegendEntry {
    bool blocks_platform = false;  ///< drawn in the dark colour
    std::string text;              ///< "obstacles 1, 2: block the links, not the platform"
};

/// One entry per kind of obstacle (what it blocks, from its layers and the scene's body
/// layers, docs/conventions.md section 7), in the order the kinds first occur; obstacles
/// numbered from 1 as in messages.
std::vector<ObstacleLegendEntry> obstacle_legend(const Scene& scene);

/// Draws every obstacle, filled, numbered from 1 as in messages: in `fill` when it
/// blocks the platform, lighter (kLinkObstacleColour) when it is on link layers only and
/// the platform passes over it; one legend entry per kind says what they block.
void add_obstacles(SvgMap& map, const Scene& scene, const std::string& fill = kObstacleColour);

/// Link bodies at their true width (capsules of the scene's link_radius) and the grown
/// platform, as SVG in map pixels.
std::string bodies_svg(const SvgFrame& frame, const Posture& posture, const Scene& scene,
                       const std::string& colour, double opacity = 0.35);

struct FeasibilityMap {
    SvgMap svg;
    long valid = 0;    ///< grid nodes valid in some mode with feasibility
    long removed = 0;  ///< nodes valid in some mode by the indices alone, infeasible
};

/// The workspace at orientation `phi` (radians): as workspace_map_at, plus a shade for
/// poses valid by the indices but removed by the evaluator's feasibility (joint limits,
/// scene), and the obstacles on top.
FeasibilityMap feasibility_map_at(const ModeEvaluator& evaluator, double phi, int grid = 201,
                                  const std::string& title = "");

}  // namespace vam
