#pragma once
// The actuator torques of a timed trajectory over time (`vam plan --svg`'s companion
// <stem>-torques.svg and the animation page; docs/dynamics.md, "Torque plots").

#include <string>

#include "vam/trajectory/trajectory.hpp"

namespace vam {

/// Whether torque_plot_svg() applies: the samples carry the full inverse dynamics (a
/// dynamics object in the geometry) and there is at least one.
bool has_torque_plot(const Trajectory& trajectory);

/// A standalone SVG document: tau_1..tau_3 (N m) against t (s), one colour per leg,
/// drawn from Trajectory::plot_points() (a finer evaluation than the output rate); the
/// torque axis scaled to the data and zero; each side of the torque limit dashed when it
/// lies within three times the data's extent on that side of zero (one set when the
/// three limits are equal, one per leg otherwise), else named "off the scale" in the
/// legend with the peak's share of it; each motor's peak and margin to its limit in the
/// legend; the switch holds shaded and labelled with their modes; round ticks and axis
/// labels with units. Throws vam::Error(InvalidInput) when has_torque_plot() is false.
std::string torque_plot_svg(const Trajectory& trajectory);

/// Where `vam plan` writes the plot beside a plan picture: "dir/plan.svg" gives
/// "dir/plan-torques.svg". Empty when `svg_path` does not end in ".svg" (e.g. /dev/stdout):
/// then no companion is written.
std::string torque_plot_path(const std::string& svg_path);

/// The same picture as an <svg> element to inline in an HTML page, with a vertical time
/// cursor (id "torque-cursor") and, on the root, data-x0 (the x of t = 0) and
/// data-px-per-s, so that a script can move the cursor.
std::string torque_plot_element(const Trajectory& trajectory);

}  // namespace vam
