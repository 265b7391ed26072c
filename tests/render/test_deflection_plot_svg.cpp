// The deflection panel of the torque plot (vam/render/deflection_plot.hpp) read back:
// it exists only when asked for; its axis, recovered from its ticks, covers the curve,
// the peak and the bound within a factor of two and carries units; the curve mapped back
// through the axes is the given points; the bound line sits at the bound's height and the
// printed peak is the given one; the time axis is the torques'. Random curves.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "deflection_panel_read.hpp"
#include "svg_parse.hpp"
#include "vam/base/error.hpp"
#include "vam/render/deflection_plot.hpp"
#include "vam/render/torque_plot.hpp"

namespace test_deflection_plot_svg {

using namespace vam;
using vam::test::nodes_with_class;
using vam::test::PanelAxis;
using vam::test::read_panel_axis;
using vam::test::SvgNode;

namespace {

// n samples over `duration` s, with smooth random torques when `dynamics`.
Trajectory random_trajectory(std::mt19937& rng, int n, double duration, bool dynamics) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Trajectory tr;
    tr.dynamic_torques = dynamics;
    tr.duration = duration;
    const double a = u(rng), w = 1.0 + 3.0 * std::abs(u(rng));
    for (int k = 0; k < n; ++k) {
        TrajectorySample s;
        s.t = duration * k / (n - 1);
        for (int i = 0; i < 3; ++i) s.torque[i] = a * std::sin(w * s.t + i);
        tr.samples.push_back(s);
    }
    return tr;
}

// A positive random curve of size `scale` over the trajectory's samples; its largest value as peak.
DeflectionCurve random_curve(std::mt19937& rng, const Trajectory& tr, double scale) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double a = u(rng), b = 0.2 + u(rng), w = 0.5 + 4.0 * u(rng);
    DeflectionCurve c;
    c.unit = "mm";
    for (const TrajectorySample& s : tr.samples) {
        const double v = scale * (b + a * (1.0 + std::sin(w * s.t)));
        c.points.emplace_back(s.t, v);
        c.peak = std::max(c.peak, v);
    }
    return c;
}

const SvgNode& the_panel(const SvgNode& svg) {
    const auto panels = nodes_with_class(svg, "g", "deflection-panel");
    REQUIRE(panels.size() == 1);
    return *panels[0];
}

}  // namespace

TEST_CASE("the deflection panel covers its curve and bound and draws them where they are", "[render][deflection]") {
    std::mt19937 rng(20261224);
    std::uniform_real_distribution<double> log_scale(-4.0, 2.0), u(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const bool dynamics = trial % 2 == 0;
        Trajectory tr = random_trajectory(rng, 15 + 5 * trial, std::pow(10.0, 2.0 * u(rng) - 0.5), dynamics);
        const double scale = std::pow(10.0, log_scale(rng));
        DeflectionCurve c = random_curve(rng, tr, scale);
        if (trial % 4 == 1) c.bound = c.peak * (1.0 + u(rng));  // the plan is within it
        if (trial % 8 == 3) c.unit = "geometry units";
        INFO("trial " << trial << ": scale " << scale);
        const auto svg = vam::test::parse_svg(torque_plot_svg(tr, c));
        const SvgNode& panel = the_panel(*svg);
        // Torques above it with dynamics, none without.
        CHECK(nodes_with_class(*svg, "polyline", "torque").size() == (dynamics ? 3u : 0u));

        double hi = c.peak;
        if (c.bound) hi = std::max(hi, *c.bound);
        const PanelAxis y = read_panel_axis(panel, "deflection-ytick", true);
        const PanelAxis x = read_panel_axis(panel, "deflection-xtick", false);
        CHECK(y.slope < 0.0);
        CHECK(y.lo == 0.0);
        CHECK(y.hi >= hi);
        CHECK(y.hi <= 2.0 * hi);
        CHECK(x.lo == 0.0);
        CHECK(x.hi >= tr.duration);
        CHECK(x.hi <= 2.0 * tr.duration);
        if (dynamics) {  // the same time axis as the torques
            const PanelAxis xt = read_panel_axis(*svg, "xtick", false);
            CHECK(xt.lo == x.lo);
            CHECK(xt.hi == x.hi);
            CHECK(xt.slope == Approx(x.slope).epsilon(1e-6));
            CHECK(xt.intercept == Approx(x.intercept).margin(0.05));
        }
        const auto ylabel = nodes_with_class(panel, "text", "ylabel");
        REQUIRE(ylabel.size() == 1);
        CHECK_THAT(ylabel[0]->all_text(),
                   Catch::Contains("deflection") && Catch::Contains(c.unit == "mm" ? "(mm)" : "(geometry units)"));
        const auto xlabel = nodes_with_class(panel, "text", "xlabel");
        REQUIRE(xlabel.size() == 1);
        CHECK_THAT(xlabel[0]->all_text(), Catch::Contains("time") && Catch::Contains("(s)"));

        // The curve is the points.
        const auto curves = nodes_with_class(panel, "polyline", "deflection");
        REQUIRE(curves.size() == 1);
        const auto points = vam::test::svg_points(curves[0]->attr("points"));
        REQUIRE(points.size() == c.points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            CHECK(x.value_at(points[k].first) == Approx(c.points[k].first).margin(0.03 / x.slope));
            CHECK(y.value_at(points[k].second) == Approx(c.points[k].second).margin(0.03 / -y.slope));
        }
        // The bound at its height; the peak printed to three digits and kept whole.
        const auto bounds = nodes_with_class(panel, "line", "deflection-bound");
        REQUIRE(bounds.size() == (c.bound ? 1u : 0u));
        if (c.bound) {
            CHECK(bounds[0]->number("y1") == bounds[0]->number("y2"));
            CHECK(y.value_at(bounds[0]->number("y1")) == Approx(*c.bound).margin(0.03 / -y.slope));
        }
        CHECK(vam::test::panel_peak_text(panel) == Approx(c.peak).epsilon(5e-3));
        CHECK(panel.number("data-peak") == Approx(c.peak).epsilon(1e-15));
    }
}

TEST_CASE("the torque plot has no deflection panel unless given a curve", "[render][deflection]") {
    std::mt19937 rng(3);
    Trajectory tr = random_trajectory(rng, 30, 2.0, true);
    CHECK(nodes_with_class(*vam::test::parse_svg(torque_plot_svg(tr)), "g", "deflection-panel").empty());
    // Without dynamics the plain plot is refused, the one with the panel is drawn.
    Trajectory kinematic = random_trajectory(rng, 30, 2.0, false);
    CHECK_THROWS_AS(torque_plot_svg(kinematic), vam::Error);
    const DeflectionCurve c = random_curve(rng, kinematic, 0.3);
    CHECK(nodes_with_class(*vam::test::parse_svg(torque_plot_svg(kinematic, c)), "g", "deflection-panel").size() == 1);
    CHECK_THROWS_AS(torque_plot_svg(Trajectory{}, c), vam::Error);
}

TEST_CASE("the deflection panel breaks its curve where the compliance is unbounded and shades the switch holds",
          "[render][deflection]") {
    std::mt19937 rng(5);
    Trajectory tr = random_trajectory(rng, 60, 3.0, true);
    SwitchEvent e;
    e.t_start = 1.0;
    e.t_end = 1.5;
    e.from = ActuatingMode::from_number(8);
    e.to = ActuatingMode::from_number(7);
    tr.switches.push_back(e);
    DeflectionCurve c = random_curve(rng, tr, 0.5);
    for (int k = 20; k < 25; ++k) c.points[k].second = std::numeric_limits<double>::infinity();
    const auto svg = vam::test::parse_svg(torque_plot_svg(tr, c));
    const SvgNode& panel = the_panel(*svg);
    const auto curves = nodes_with_class(panel, "polyline", "deflection");
    REQUIRE(curves.size() == 2);
    CHECK(vam::test::svg_points(curves[0]->attr("points")).size() == 20u);
    CHECK(vam::test::svg_points(curves[1]->attr("points")).size() == 35u);
    CHECK(nodes_with_class(panel, "g", "unbounded").size() == 1);
    const PanelAxis x = read_panel_axis(panel, "deflection-xtick", false);
    const auto holds = nodes_with_class(panel, "g", "switch-hold");
    REQUIRE(holds.size() == 1);
    const auto rects = holds[0]->find_all("rect");
    REQUIRE(rects.size() == 1);
    CHECK(x.value_at(rects[0]->number("x")) == Approx(1.0).margin(0.03 / x.slope));
    CHECK(x.value_at(rects[0]->number("x") + rects[0]->number("width")) == Approx(1.5).margin(0.03 / x.slope));
}

TEST_CASE("the page's torque plot with a deflection panel has one time cursor over both panels", "[render][deflection]") {
    std::mt19937 rng(9);
    for (const bool dynamics : {true, false}) {
        Trajectory tr = random_trajectory(rng, 40, 2.5, dynamics);
        const DeflectionCurve c = random_curve(rng, tr, 0.2);
        const auto svg = vam::test::parse_svg(torque_plot_element(tr, c));
        std::vector<const SvgNode*> cursors;
        for (const SvgNode* l : svg->find_all("line"))
            if (l->has("id") && l->attr("id") == "torque-cursor") cursors.push_back(l);
        REQUIRE(cursors.size() == 1);
        // From the top of the first panel to the bottom of the deflection panel's frame.
        const auto frames = the_panel(*svg).find_all("rect");
        double bottom = 0.0;
        for (const SvgNode* r : frames)
            if (r->parent && r->parent->has_class("axes")) bottom = r->number("y") + r->number("height");
        CHECK(cursors[0]->number("y2") == Approx(bottom).margin(0.01));
        const PanelAxis x = read_panel_axis(the_panel(*svg), "deflection-xtick", false);
        CHECK(x.value_at(cursors[0]->number("x1")) == Approx(0.0).margin(0.03 / x.slope));
        CHECK(svg->number("data-x0") == Approx(x.intercept).margin(0.01));
    }
}

}  // namespace test_deflection_plot_svg
