// Banded maps of a scalar quantity (the deflection maps, docs/elastostatics.md).

#include "vam/render/banded_map_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "vam/base/error.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam {
namespace {

constexpr const char* kUnboundedGrey = "#3c3c3c";  // MapPalette's dark: unreachable

std::string band_number(double v) {  // 0.2, 5, 1e-05 rather than 0.20000000000000001
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return buffer;
}

}  // namespace

std::vector<double> one_two_five_edges(double smallest, int count) {
    if (!(smallest > 0.0) || !std::isfinite(smallest)) {
        throw_invalid("band edges", "need a positive finite smallest value, got " + band_number(smallest));
    }
    if (count < 1) throw_invalid("band edges", "need at least one edge");
    const double decade = std::pow(10.0, std::floor(std::log10(smallest)));
    static const double steps[3] = {1.0, 2.0, 5.0};
    int k = 0;  // the largest 1-2-5 step of this decade at or below `smallest`
    for (int s = 2; s >= 0; --s) {
        if (steps[s] * decade <= smallest * (1.0 + 1e-12)) {
            k = s;
            break;
        }
    }
    std::vector<double> edges;
    double base = decade;
    for (int i = 0; i < count; ++i) {
        edges.push_back(steps[k] * base);
        if (++k == 3) {
            k = 0;
            base *= 10.0;
        }
    }
    return edges;
}

std::string banded_map_svg(const PositionGrid& grid, const std::vector<double>& values,
                           const std::vector<double>& edges, const std::string& title, const std::string& unit,
                           const std::string& unbounded_label, bool larger_is_better, const AxisUnit& axes) {
    const std::vector<std::string>& colours = band_colours();
    if (values.size() != grid.size()) throw_invalid("banded map", "value count does not match the grid");
    if (edges.empty() || edges.size() + 1 > colours.size())
        throw_invalid("banded map", "needs 1 to " + std::to_string(colours.size() - 1) + " band edges");
    for (std::size_t k = 1; k < edges.size(); ++k)
        if (!(edges[k] > edges[k - 1])) throw_invalid("banded map", "band edges must increase");
    const auto unbounded = static_cast<std::uint8_t>(edges.size() + 1);
    std::vector<std::uint8_t> shade(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) {
            shade[i] = unbounded;
            continue;
        }
        std::uint8_t band = 0;
        while (band < edges.size() && values[i] >= edges[band]) ++band;
        shade[i] = band;
    }
    std::vector<std::string> palette(colours.begin(), colours.begin() + static_cast<std::ptrdiff_t>(edges.size() + 1));
    if (larger_is_better) std::reverse(palette.begin(), palette.end());
    palette.push_back(kUnboundedGrey);
    SvgMap svg(grid.bounds(), title);
    svg.set_axis_unit(axes);
    svg.add_cells(grid, shade, palette);
    const std::string u = unit.empty() ? "" : " " + unit;
    svg.add_legend(palette[0], "below " + band_number(edges[0]) + u);
    for (std::size_t k = 1; k < edges.size(); ++k)
        svg.add_legend(palette[k], band_number(edges[k - 1]) + " to " + band_number(edges[k]) + u);
    svg.add_legend(palette[edges.size()], band_number(edges.back()) + u + " and more");
    svg.add_legend(kUnboundedGrey, unbounded_label);
    return svg.str();
}

}  // namespace vam
