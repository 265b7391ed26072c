// The plan picture (vam/render/plan_svg.hpp) read back: one polyline per motion of the
// path, in its mode's palette colour, through the waypoints (one affine map from the
// world to the page, found from the start and goal dots); a legend entry per mode
// used; a switch dot per switch; both axes labelled; nothing but the palette's
// colours for the modes.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "svg_parse.hpp"
#include "vam/render/palette.hpp"
#include "vam/render/plan_svg.hpp"

namespace test_plan_svg {

using namespace vam;
using vam::test::SvgNode;

namespace {

Pose deg(double x, double y, double phi_deg) { return Pose{x, y, deg_to_rad(phi_deg)}; }

// A solved result along `w` (the picture does not re-check it).
PlanResult result_along(const std::vector<Waypoint>& w) {
    PlanResult r;
    r.status = PlanStatus::Solved;
    r.planner = "vamrm";
    r.path.waypoints = w;
    return r;
}

bool is_palette(const std::string& colour) {
    return std::find(kModeColours.begin(), kModeColours.end(), colour) != kModeColours.end();
}

// The polylines that draw the path's motions: the 3 px strokes.
std::vector<const SvgNode*> path_lines(const SvgNode& svg) {
    std::vector<const SvgNode*> out;
    for (const SvgNode* p : svg.find_all("polyline"))
        if (p->has("stroke-width") && p->number("stroke-width") == 3.0) out.push_back(p);
    return out;
}

// Every element in document order.
void flatten(const SvgNode& n, std::vector<const SvgNode*>& out) {
    out.push_back(&n);
    for (const auto& c : n.children) flatten(*c, out);
}

// The dot drawn for a labelled point (start, goal, "switch k: ..."): the last circle
// before its label in the document (each point is its circle, then its label).
const SvgNode* labelled_dot(const SvgNode& svg, const std::string& label) {
    std::vector<const SvgNode*> all;
    flatten(svg, all);
    const SvgNode* last_circle = nullptr;
    for (const SvgNode* n : all) {
        if (n->name == "circle") last_circle = n;
        if (n->name == "text" && n->all_text() == label) return last_circle;
    }
    return nullptr;
}

}  // namespace

TEST_CASE("plan_svg draws one polyline per motion in its mode's colour through the waypoints", "[render][plan]") {
    const PlanningSettings settings;
    const ActuatingMode m1 = ActuatingMode::from_number(1), m3 = ActuatingMode::from_number(3),
                        m6 = ActuatingMode::from_number(6);
    // Three motions and two switches (the mode changes at rest at the same pose).
    const std::vector<Waypoint> w = {{deg(4.6, 2.6, 12), m1}, {deg(5.0, 2.9, 14), m1}, {deg(5.0, 2.9, 14), m3},
                                     {deg(5.3, 2.5, 18), m3}, {deg(5.3, 2.5, 18), m6}, {deg(5.5, 2.7, 22), m6},
                                     {deg(5.9, 3.1, 22), m6}};
    const auto svg = vam::test::parse_svg(plan_svg(result_along(w), settings, w.front().pose, w.back().pose));
    REQUIRE(svg->name == "svg");

    // The motions, in order: each same-mode pair of consecutive waypoints.
    std::vector<std::pair<std::size_t, std::size_t>> motions;
    for (std::size_t i = 0; i + 1 < w.size(); ++i)
        if (w[i].mode == w[i + 1].mode) motions.emplace_back(i, i + 1);
    const auto lines = path_lines(*svg);
    REQUIRE(lines.size() == motions.size());

    // World to page: the start and goal dots fix x' = ax + bx x, y' = ay - by y.
    const SvgNode* start = labelled_dot(*svg, "start");
    const SvgNode* goal = labelled_dot(*svg, "goal");
    REQUIRE(start);
    REQUIRE(goal);
    const Pose &s = w.front().pose, &g = w.back().pose;
    const double bx = (goal->number("cx") - start->number("cx")) / (g.x - s.x);
    const double by = -(goal->number("cy") - start->number("cy")) / (g.y - s.y);
    CHECK(bx > 0.0);
    CHECK(by == Approx(bx).epsilon(1e-3));  // one scale: the picture is not stretched
    const auto px = [&](const Pose& p) {
        return std::make_pair(start->number("cx") + bx * (p.x - s.x), start->number("cy") - by * (p.y - s.y));
    };
    std::set<std::string> used;
    for (std::size_t k = 0; k < lines.size(); ++k) {
        const auto [i, j] = motions[k];
        INFO("motion " << k << " in mode " << w[i].mode.number());
        CHECK(lines[k]->attr("stroke") == mode_colour(w[i].mode));
        used.insert(lines[k]->attr("stroke"));
        const auto points = vam::test::svg_points(lines[k]->attr("points"));
        REQUIRE(points.size() == 2);
        const auto a = px(w[i].pose), b = px(w[j].pose);
        CHECK(points[0].first == Approx(a.first).margin(0.05));
        CHECK(points[0].second == Approx(a.second).margin(0.05));
        CHECK(points[1].first == Approx(b.first).margin(0.05));
        CHECK(points[1].second == Approx(b.second).margin(0.05));
    }
    CHECK(used.size() == 3);

    // A dot per switch, where it happens, and the modes it joins in its label.
    for (int k = 1; k <= 2; ++k) {
        const std::size_t i = k == 1 ? 1 : 3;
        const std::string label =
            "switch " + std::to_string(k) + ": " + std::to_string(w[i].mode.number()) + " to " + std::to_string(w[i + 1].mode.number());
        const SvgNode* dot = labelled_dot(*svg, label);
        INFO(label);
        REQUIRE(dot);
        CHECK(dot->number("cx") == Approx(px(w[i].pose).first).margin(0.05));
        CHECK(dot->number("cy") == Approx(px(w[i].pose).second).margin(0.05));
    }

    // Every colour a mode is drawn in (path lines, the mechanism's platforms and driven
    // joints) is the palette's, and every mode used has its legend entry.
    for (const SvgNode* p : svg->find_all("polygon"))
        if (p->has("fill-opacity")) CHECK(is_palette(p->attr("fill")));
    const std::string text = svg->all_text();
    for (const ActuatingMode m : {m1, m3, m6}) {
        INFO("mode " << m.number());
        CHECK_THAT(text, Catch::Contains("mode " + std::to_string(m.number()) + " ("));
    }
    CHECK_THAT(text, !Catch::Contains("mode 2 (") && !Catch::Contains("mode 8 ("));
}

TEST_CASE("plan_svg's axes are labelled and its ticks are on one scale", "[render][plan]") {
    const PlanningSettings settings;
    const ActuatingMode m2 = ActuatingMode::from_number(2);
    const std::vector<Waypoint> w = {{deg(4.6, 2.6, 12), m2}, {deg(5.5, 2.7, 22), m2}};
    const auto svg = vam::test::parse_svg(plan_svg(result_along(w), settings, w.front().pose, w.back().pose));
    // The axis names with their unit: "x" under the plot, "y" beside it, in the
    // geometry's units (the default geometry gives no length_unit_m).
    std::vector<std::string> names;
    for (const SvgNode* t : svg->find_all("text"))
        if (t->has_class("xlabel") || t->has_class("ylabel")) names.push_back(t->all_text());
    std::sort(names.begin(), names.end());
    CHECK(names == std::vector<std::string>{"x (geometry units)", "y (geometry units)"});
    // The title says what is shown and at which orientation, typeset.
    const auto texts = svg->find_all("text");
    REQUIRE_FALSE(texts.empty());
    CHECK_THAT(texts.front()->all_text(), Catch::Contains("vamrm") && Catch::Contains("\u03c6 = 12\u00b0"));
    CHECK(path_lines(*svg).size() == 1);
    CHECK(path_lines(*svg).front()->attr("stroke") == mode_colour(m2));
}

TEST_CASE("plan_svg of an unsolved result draws the query's ends and no path", "[render][plan]") {
    const PlanningSettings settings;
    PlanResult none;
    none.planner = "RRTConnect";
    const Pose a = deg(4.6, 2.6, 12), b = deg(5.5, 2.7, 22);
    const auto svg = vam::test::parse_svg(plan_svg(none, settings, a, b));
    CHECK(path_lines(*svg).empty());
    CHECK(labelled_dot(*svg, "start"));
    CHECK(labelled_dot(*svg, "goal"));
    CHECK_THAT(svg->find_all("text").front()->all_text(), Catch::Contains("no_path"));
}

}  // namespace test_plan_svg
