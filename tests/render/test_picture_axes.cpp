// Every position-plane picture read back as XML: both axes named with a unit (the
// geometry's units, or metres when the geometry gives length_unit_m, the ticks then in
// metres at the right places), the title's symbols typeset, the obstacles' numbers dark
// on a light halo, point labels off the path, and the drawn links outlined.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "svg_parse.hpp"
#include "vam/validity/payload_map.hpp"
#include "vam/render/banded_map_svg.hpp"
#include "vam/render/plan_svg.hpp"
#include "vam/render/scene_svg.hpp"
#include "vam/render/workspace_svg.hpp"

namespace test_picture_axes {

using namespace vam;
using vam::test::SvgNode;

namespace {

Geometry metres_geometry(double unit) {
    Geometry g;
    DynamicsParameters d;
    d.length_unit_m = unit;
    d.platform.mass = 0.5;
    d.gravity = Eigen::Vector2d(0.0, -9.81);
    d.max_torque = LegValues{{3.0, 3.0, 3.0}};
    g.dynamics = d;
    return g;
}

std::vector<const SvgNode*> with_class(const SvgNode& svg, const std::string& tag, const std::string& c) {
    std::vector<const SvgNode*> out;
    for (const SvgNode* n : svg.find_all(tag))
        if (n->has_class(c)) out.push_back(n);
    return out;
}

// Whether the element is drawn in the plot (inside the group clipped to it), not the legend or axes.
bool in_plot(const SvgNode* n) {
    for (const SvgNode* p = n->parent; p; p = p->parent)
        if (p->has("clip-path")) return true;
    return false;
}

struct Tick {
    double value, pixel;
};

// The ticks of one axis: the value printed and the tick line's position.
std::vector<Tick> ticks(const SvgNode& svg, const std::string& cls, bool vertical) {
    std::vector<Tick> out;
    for (const SvgNode* g : with_class(svg, "g", cls)) {
        const auto lines = g->find_all("line");
        const auto texts = g->find_all("text");
        REQUIRE(lines.size() == 1);
        REQUIRE(texts.size() == 1);
        out.push_back({std::stod(texts[0]->all_text()), lines[0]->number(vertical ? "y1" : "x1")});
    }
    REQUIRE(out.size() >= 3);
    return out;
}

// Both axes named "x (unit)" and "y (unit)", their ticks evenly spaced on one line; with
// a frame, each tick where the frame puts that value (divided by the unit's scale).
void check_axes(const SvgNode& svg, const std::string& unit, const SvgFrame* frame = nullptr, double scale = 1.0) {
    const auto x = with_class(svg, "text", "xlabel"), y = with_class(svg, "text", "ylabel");
    REQUIRE(x.size() == 1);
    REQUIRE(y.size() == 1);
    CHECK(x[0]->all_text() == "x (" + unit + ")");
    CHECK(y[0]->all_text() == "y (" + unit + ")");
    for (const bool vertical : {false, true}) {
        const std::vector<Tick> t = ticks(svg, vertical ? "ytick" : "xtick", vertical);
        const double step = t[1].value - t[0].value, px = t[1].pixel - t[0].pixel;
        for (std::size_t k = 1; k < t.size(); ++k) {
            CHECK(t[k].value - t[k - 1].value == Approx(step).margin(1e-9));
            CHECK(t[k].pixel - t[k - 1].pixel == Approx(px).margin(0.03));
        }
        if (!frame) continue;
        for (const Tick& k : t) {
            const double w = k.value / scale;
            const Vec2 p = frame->to_pixel(vertical ? Vec2(frame->world.lo.x(), w) : Vec2(w, frame->world.lo.y()));
            // The picture is written to 0.01 px.
            INFO((vertical ? "y" : "x") << " tick " << k.value);
            CHECK(k.pixel == Approx(vertical ? p.y() : p.x()).margin(0.02));
        }
    }
}

}  // namespace

TEST_CASE("map pictures name both axes with the geometry's unit or metres", "[render][axes]") {
    SECTION("the geometry's units") {
        const ModeEvaluator e{Mechanism()};
        const SvgMap map = workspace_map_at(e, 0.2, ModeSet::all(), 60, "t");
        CHECK(map.axis_unit().name == "geometry units");
        check_axes(*vam::test::parse_svg(map.str()), "geometry units", &map.frame(), 1.0);
    }
    SECTION("metres with length_unit_m, the ticks in metres") {
        for (const double unit : {0.05, 0.3, 2.0}) {
            INFO("length_unit_m " << unit);
            const ModeEvaluator e{Mechanism(metres_geometry(unit))};
            const SvgMap map = workspace_map_at(e, 0.2, ModeSet::all(), 60, "t");
            check_axes(*vam::test::parse_svg(map.str()), "m", &map.frame(), unit);
        }
    }
    SECTION("the plan picture, the banded maps and the scene map") {
        PlanningSettings settings;
        settings.mechanism = Mechanism(metres_geometry(0.05));
        const Pose a{4.6, 2.6, 0.2}, b{5.5, 2.7, 0.3};
        check_axes(*vam::test::parse_svg(plan_svg(PlanResult{}, settings, a, b)), "m");
        const PositionGrid grid = PositionGrid::covering(Mechanism().reachable_box(0.2), 30);
        const std::vector<double> values(grid.size(), 1.0);
        check_axes(*vam::test::parse_svg(banded_map_svg(grid, values, {0.5, 2.0}, "t", "kg", "none", true,
                                                         axis_unit(metres_geometry(0.05)))),
                   "m");
        auto scene = std::make_shared<Scene>();
        Obstacle o;
        o.shape = Obstacle::Shape::Circle;
        o.center = Vec2(5.0, 2.9);
        o.radius = 0.4;
        scene->obstacles.push_back(o);
        const ModeEvaluator with_scene(Mechanism(), {}, {}, scene);
        const FeasibilityMap f = feasibility_map_at(with_scene, 0.2, 40, "t");
        check_axes(*vam::test::parse_svg(f.svg.str()), "geometry units", &f.svg.frame());
    }
}

TEST_CASE("a payload map in metres reads back its bands", "[render][axes][payload]") {
    const Mechanism m(metres_geometry(0.05));
    const auto capacity = PayloadCapacity::of(m);
    REQUIRE(capacity);
    const PayloadMap map = payload_map(*capacity, ModeEvaluator(without_torque_limit(m)), 0.2, 40);
    const auto svg = vam::test::parse_svg(
        banded_map_svg(map.grid, map.kg[8], one_two_five_edges(0.1, 7), "Payload", "kg", "valid in no mode", true,
                       axis_unit(m.geometry())));
    check_axes(*svg, "m");
    // Larger is better: the top band is the lightest colour, the lowest the darkest.
    const auto& colours = band_colours();
    std::vector<std::string> swatches;
    for (const SvgNode* r : svg->find_all("rect"))
        if (r->has("width") && r->attr("width") == "18") swatches.push_back(r->attr("fill"));
    REQUIRE(swatches.size() == 9);
    CHECK(swatches.front() == colours[7]);
    CHECK(swatches[7] == colours[0]);
}

TEST_CASE("titles typeset the subscript of the condition number", "[render][axes]") {
    SvgMap map(Box2{Vec2(0, 0), Vec2(1, 1)}, "\u03ba_F\u207b\u00b9(J) > 0.15, \u03c6 = 10\u00b0");
    const auto svg = vam::test::parse_svg(map.str());
    const auto title = with_class(*svg, "text", "title");
    REQUIRE(title.size() == 1);
    const auto spans = title[0]->find_all("tspan");
    REQUIRE(spans.size() == 1);
    CHECK(spans[0]->all_text() == "F");
    CHECK(spans[0]->attr("baseline-shift") == "sub");
    CHECK_THAT(title[0]->all_text(), Catch::Contains("\u03c6 = 10\u00b0") && !Catch::Contains("_"));
}

TEST_CASE("obstacle numbers are dark on a light halo", "[render][axes][scene]") {
    Scene scene;
    Obstacle wall;
    wall.polygon = {Vec2(3.0, 1.0), Vec2(3.1, 1.0), Vec2(3.1, 4.0), Vec2(3.0, 4.0)};  // a thin wall
    scene.obstacles.push_back(wall);
    Obstacle disc;
    disc.shape = Obstacle::Shape::Circle;
    disc.center = Vec2(6.0, 3.0);
    disc.radius = 0.5;
    disc.layers = std::vector<int>{0};
    scene.obstacles.push_back(disc);
    SvgMap map(Box2{Vec2(0, 0), Vec2(10, 8)}, "t");
    add_obstacles(map, scene);
    const auto svg = vam::test::parse_svg(map.str());
    const auto luminance = [](const std::string& hex) {
        REQUIRE(hex.size() == 7);
        const auto c = [&](int k) { return std::stoi(hex.substr(1 + 2 * k, 2), nullptr, 16) / 255.0; };
        return 0.2126 * c(0) + 0.7152 * c(1) + 0.0722 * c(2);
    };
    int numbers = 0;
    for (const SvgNode* t : svg->find_all("text")) {
        const std::string s = t->all_text();
        if (!in_plot(t) || (s != "1" && s != "2")) continue;
        ++numbers;
        CHECK(luminance(t->attr("fill")) < 0.2);
        CHECK(luminance(t->attr("stroke")) > 0.9);
        CHECK(t->attr("paint-order") == "stroke");
    }
    CHECK(numbers == 2);
}

TEST_CASE("a point's label keeps off a polyline where it can", "[render][axes]") {
    SvgMap map(Box2{Vec2(0, 0), Vec2(10, 10)}, "t");
    // A path leaving the point up and to the right, through the label's first place.
    const Vec2 p(5.0, 5.0);
    map.add_polyline({p, Vec2(7.0, 6.0)}, "#ff7f0e", 3.0);
    map.add_point(p, "white", "start", 5.0);
    const auto svg = vam::test::parse_svg(map.str());
    const SvgNode* label = nullptr;
    for (const SvgNode* t : svg->find_all("text"))
        if (t->all_text() == "start") label = t;
    REQUIRE(label);
    // The label's box by the pictures' text metrics, against the path's pixels.
    const double x = label->number("x"), y = label->number("y"), font = 12.0;
    const double box[4] = {x, y - 0.8 * font, x + kSvgCharWidthEm * font * 5, y + 0.25 * font};
    const Vec2 a = map.frame().to_pixel(p), b = map.frame().to_pixel(Vec2(7.0, 6.0));
    for (int k = 0; k <= 200; ++k) {
        const Vec2 q = a + (b - a) * (k / 200.0);
        CHECK_FALSE((q.x() > box[0] && q.x() < box[2] && q.y() > box[1] && q.y() < box[3]));
    }
}

TEST_CASE("the plan picture outlines the drawn links in white", "[render][axes][plan]") {
    const PlanningSettings settings;
    const ActuatingMode m2 = ActuatingMode::from_number(2);
    PlanResult r;
    r.status = PlanStatus::Solved;
    r.path.waypoints = {{Pose{4.6, 2.6, 0.2}, m2}, {Pose{5.5, 2.7, 0.3}, m2}};
    const auto svg = vam::test::parse_svg(plan_svg(r, settings, r.path.waypoints.front().pose, r.path.waypoints.back().pose));
    std::vector<const SvgNode*> dark, light;
    for (const SvgNode* l : svg->find_all("line")) {
        if (!l->has("stroke") || !in_plot(l)) continue;
        if (l->attr("stroke") == "#222222") dark.push_back(l);
        if (l->attr("stroke") == "#ffffff") light.push_back(l);
    }
    REQUIRE(dark.size() == 12);  // three legs' two links, at the start and the goal
    for (const SvgNode* d : dark) {
        const bool outlined = std::any_of(light.begin(), light.end(), [&](const SvgNode* l) {
            return l->attr("x1") == d->attr("x1") && l->attr("y1") == d->attr("y1") && l->attr("x2") == d->attr("x2") &&
                   l->attr("y2") == d->attr("y2") && l->number("stroke-width") > d->number("stroke-width") + 1.5;
        });
        CHECK(outlined);
    }
}

}  // namespace test_picture_axes
