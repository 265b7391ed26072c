#pragma once
// The colours every picture shares: one per actuating mode (plan.svg, the scene maps,
// the animation, the Python example through vam.mode_colours) and the obstacles'.

#include <array>
#include <cstddef>

#include "vam/kinematics/actuating_mode.hpp"

namespace vam {

/// Index: mode number - 1 (Table 1). Matplotlib's tab10 without its brown and grey, so
/// that no mode looks like an obstacle (kObstacleColour) or the greys of the maps.
inline constexpr std::array<const char*, 8> kModeColours{
    {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#e377c2", "#17becf", "#bcbd22"}};

inline const char* mode_colour(ActuatingMode mode) {
    return kModeColours[static_cast<std::size_t>(mode.number() - 1)];
}

/// Obstacles that block the platform (and whatever else they block) ...
inline constexpr const char* kObstacleColour = "#a0522d";
/// ... and obstacles on the link layers only, which the platform passes over.
inline constexpr const char* kLinkObstacleColour = "#d2a679";

}  // namespace vam
