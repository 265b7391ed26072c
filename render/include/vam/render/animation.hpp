#pragma once
// A self-contained page that plays a timed trajectory (`vam plan --animate`).

#include <string>

#include "vam/kinematics/geometry.hpp"
#include "vam/collision/scene.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam {

/// An HTML page (inline SVG and a short script, no network) that plays the mechanism
/// along the trajectory: base, legs, platform, the driven joints highlighted, mode shown, the
/// path of P drawn with its switches and other stops marked. With a scene, the page draws
/// its obstacles, numbered and coloured as in the SVGs, with the SVGs' legend entries
/// (what each group blocks) under the picture, and the links at their width.
std::string animation_html(const Mechanism& mechanism, const Trajectory& trajectory, const Scene* scene = nullptr);

}  // namespace vam
