#pragma once
// The deflection panel of the torque plot (vam/render/deflection_plot.hpp) read back
// through the ticks of its axes, for the render and CLI tests.

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "svg_parse.hpp"

namespace vam::test {

/// An axis read back from its tick groups: the value printed in each tick against the
/// tick's pixel position, and the straight line through them.
struct PanelAxis {
    std::vector<std::pair<double, double>> ticks;  // (value, pixel)
    double lo = 0, hi = 0;
    double slope = 0, intercept = 0;  // pixel = intercept + slope * value
    double value_at(double pixel) const { return (pixel - intercept) / slope; }
};

inline std::vector<const SvgNode*> nodes_with_class(const SvgNode& root, const std::string& tag, const std::string& c) {
    std::vector<const SvgNode*> out;
    for (const SvgNode* n : root.find_all(tag))
        if (n->has_class(c)) out.push_back(n);
    return out;
}

/// The ticks of class `tick_class` under `root`: at least two, on one straight line.
inline PanelAxis read_panel_axis(const SvgNode& root, const std::string& tick_class, bool vertical) {
    PanelAxis a;
    for (const SvgNode* g : nodes_with_class(root, "g", tick_class)) {
        const auto at = svg_translate(g->attr("transform"));
        const auto texts = g->find_all("text");
        REQUIRE(texts.size() == 1);
        a.ticks.emplace_back(std::stod(texts[0]->all_text()), vertical ? at.second : at.first);
    }
    REQUIRE(a.ticks.size() >= 2);
    std::sort(a.ticks.begin(), a.ticks.end());
    a.lo = a.ticks.front().first;
    a.hi = a.ticks.back().first;
    a.slope = (a.ticks.back().second - a.ticks.front().second) / (a.hi - a.lo);
    a.intercept = a.ticks.front().second - a.slope * a.lo;
    for (const auto& t : a.ticks) CHECK(t.second == Approx(a.intercept + a.slope * t.first).margin(0.02));
    return a;
}

/// The number after "peak " in the panel's legend text.
inline double panel_peak_text(const SvgNode& panel) {
    const auto peaks = nodes_with_class(panel, "text", "peak");
    REQUIRE(peaks.size() == 1);
    const std::string t = peaks[0]->all_text();
    REQUIRE(t.rfind("peak ", 0) == 0);
    return std::stod(t.substr(5));
}

}  // namespace vam::test
