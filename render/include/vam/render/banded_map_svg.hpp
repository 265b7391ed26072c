#pragma once
// An SVG map of a scalar quantity over the position plane at one orientation, each cell
// shaded by the band its value falls in: the deflection maps of `vam workspace
// --process-wrench` (docs/elastostatics.md).

#include <string>
#include <vector>

#include "vam/validity/workspace.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam {

/// Light (small values: good) to dark, one colour per band.
inline const std::vector<std::string>& band_colours() {
    static const std::vector<std::string> colours{"#ffffcc", "#ffeda0", "#fed976", "#feb24c",
                                                  "#fd8d3c", "#fc4e2a", "#e31a1c", "#b10026"};
    return colours;
}

/// `count` increasing band edges in 1-2-5 steps (0.1, 0.2, 0.5, 1, ...), the first the
/// largest such value at or below `smallest` (> 0, finite); throws vam::Error otherwise.
std::vector<double> one_two_five_edges(double smallest, int count);

/// The map: the cell of node i is shaded by the band of values[i] (band 0 below
/// edges[0], band k in [edges[k-1], edges[k]), the last at or above edges.back(), at
/// most band_colours().size() bands), and dark grey where values[i] is not finite
/// (`unbounded_label` in the legend). `unit` follows each band's numbers in the legend.
/// Throws vam::Error when the sizes do not match or the edges do not increase.
/// `larger_is_better` reverses the colours (large values light); `axes` is the x and y
/// axes' unit.
std::string banded_map_svg(const PositionGrid& grid, const std::vector<double>& values,
                           const std::vector<double>& edges, const std::string& title, const std::string& unit,
                           const std::string& unbounded_label, bool larger_is_better = false,
                           const AxisUnit& axes = {});

}  // namespace vam
