#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "vam/render/plan_svg.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/render/palette.hpp"
#include "vam/render/scene_svg.hpp"
#include "vam/render/workspace_svg.hpp"

#include "svg_number.hpp"

namespace vam {
namespace {

// The modes' colours are the palette every picture shares (vam/render/palette.hpp).

using render_detail::num;

std::string line(const SvgFrame& f, const Vec2& a, const Vec2& b, const std::string& stroke, double width) {
    const Vec2 p = f.to_pixel(a), q = f.to_pixel(b);
    return "<line x1=\"" + num(p.x()) + "\" y1=\"" + num(p.y()) + "\" x2=\"" + num(q.x()) + "\" y2=\"" + num(q.y()) +
           "\" stroke=\"" + stroke + "\" stroke-width=\"" + num(width) + "\" stroke-linecap=\"round\"/>";
}

std::string dot(const SvgFrame& f, const Vec2& c, double r, const std::string& fill, const std::string& stroke) {
    const Vec2 p = f.to_pixel(c);
    return "<circle cx=\"" + num(p.x()) + "\" cy=\"" + num(p.y()) + "\" r=\"" + num(r) + "\" fill=\"" + fill +
           "\" stroke=\"" + stroke + "\" stroke-width=\"1\"/>";
}

/// The legs and platform at a pose; the driven joint of each leg (A_i for alpha_i, B_i
/// for delta_i) is a filled dot, so the picture shows the actuating mode too.
std::string mechanism_at(const SvgFrame& f, const Mechanism& mechanism, const Pose& pose, ActuatingMode mode) {
    Posture q;
    if (!inverse_kinematics(mechanism, pose, q)) return {};
    const std::string colour = mode_colour(mode);
    std::string out = "<g opacity=\"0.9\">";
    std::string platform = "<polygon points=\"";
    for (int i = 0; i < 3; ++i) {
        const Vec2 c = f.to_pixel(q.c[static_cast<std::size_t>(i)]);
        platform += num(c.x()) + "," + num(c.y()) + " ";
    }
    out += platform + "\" fill=\"" + colour + "\" fill-opacity=\"0.25\" stroke=\"" + colour +
           "\" stroke-width=\"1.5\"/>";
    for (std::size_t i = 0; i < 3; ++i) {
        // A white outline under each link, so that it stands out on the dark "unreachable" shade.
        out += line(f, q.a[i], q.b[i], "#ffffff", 4.0);
        out += line(f, q.b[i], q.c[i], "#ffffff", 4.0);
        out += line(f, q.a[i], q.b[i], "#222222", 1.5);
        out += line(f, q.b[i], q.c[i], "#222222", 1.5);
        const bool delta = mode.drives_delta(static_cast<int>(i));
        out += dot(f, q.a[i], 3.0, delta ? "white" : colour, "#222222");
        out += dot(f, q.b[i], 3.0, delta ? colour : "white", "#222222");
    }
    return out + "</g>";
}

/// The reachable box at phi, grown to hold the base and every joint of the drawn postures.
/// "(alpha1, delta2, alpha3)" -> "(α1, δ2, α3)", to keep the legend short.
std::string greek(std::string text) {
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"alpha", "α"}, {"delta", "δ"}}) {
        for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at)) text.replace(at, from.size(), to);
    }
    return text;
}

Box2 picture_box(const Mechanism& mechanism, double phi, const std::vector<vam::Waypoint>& drawn) {
    Box2 box = mechanism.reachable_box(phi);
    auto include = [&box](const Vec2& p) {
        box.lo = box.lo.cwiseMin(p);
        box.hi = box.hi.cwiseMax(p);
    };
    for (const Vec2& a : mechanism.geometry().base_points) include(a);
    for (const vam::Waypoint& w : drawn) {
        Posture q;
        if (!inverse_kinematics(mechanism, w.pose, q)) continue;
        for (std::size_t i = 0; i < 3; ++i) {
            include(q.b[i]);
            include(q.c[i]);
        }
    }
    box.lo -= Vec2(0.5, 0.5);
    box.hi += Vec2(0.5, 0.5);
    return box;
}

}  // namespace

std::string plan_svg(const PlanResult& result, const PlanningSettings& s, const Pose& query_start, const Pose& query_goal) {
    const Mechanism& mechanism = s.mechanism;
    const ModeEvaluator exact = s.exact_evaluator();  // the background applies feasibility too
    const double phi = query_start.phi;
    char title[160];
    std::snprintf(title, sizeof title, "vam plan (%s): %s; map at \u03c6 = %.4g\u00b0", result.planner.c_str(),
                  vam::to_string(result.status).c_str(), rad_to_deg(phi));
    const auto& w = result.path.waypoints;
    std::vector<vam::Waypoint> drawn;  // start, goal and every switch
    for (std::size_t i = 0; i < w.size(); ++i) {
        if (i == 0 || i + 1 == w.size() || w[i].mode != w[i + 1].mode) drawn.push_back(w[i]);
    }
    const Box2 world = picture_box(mechanism, phi, drawn);
    SvgMap map(world, title, 560.0);
    map.set_axis_unit(axis_unit(mechanism.geometry()));

    // Background: 0 unreachable, 1 reachable but valid in no mode, 2 valid in some mode.
    const PositionGrid grid = PositionGrid::covering(world, 181);
    std::vector<std::uint8_t> shade(grid.size());
    for (int iy = 0; iy < grid.ny; ++iy) {
        for (int ix = 0; ix < grid.nx; ++ix) {
            const Vec2 p = grid.node(ix, iy);
            const Pose pose{p.x(), p.y(), phi};
            const Reachability r = reachability(mechanism, pose);
            shade[grid.index(ix, iy)] = !r.reachable ? 0 : exact.valid_modes(pose).empty() ? 1 : 2;
        }
    }
    const MapPalette palette;
    map.add_cells(grid, shade, {palette.dark, palette.mid, palette.light});
    map.add_legend(palette.light, "valid in some mode");
    map.add_legend(palette.mid, "reachable, valid in none");
    map.add_legend(palette.dark, "unreachable");

    const auto& base = mechanism.geometry().base_points;
    map.add_polyline({base[0], base[1], base[2], base[0]}, "#555555", 1.0);
    if (s.scene) {
        // The platform swept along the path (outlines every 0.5 in the metric, faint), so
        // that a reader sees it pass the obstacles without the outlines hiding them.
        const double rho = mechanism.characteristic_length();
        for (std::size_t i = 0; i + 1 < w.size(); ++i) {
            if (w[i].mode != w[i + 1].mode) continue;
            const int n = std::max(1, static_cast<int>(pose_distance(w[i].pose, w[i + 1].pose, rho) / 0.5));
            for (int k = 0; k <= n; ++k) {
                Posture q;
                if (!inverse_kinematics(mechanism, interpolate(w[i].pose, w[i + 1].pose, double(k) / n), q)) continue;
                // Raw elements: the outlines do not push the labels away.
                std::string tri;
                for (int c = 0; c < 3; ++c) {
                    const Vec2 px = map.frame().to_pixel(q.c[c]);
                    tri += num(px.x()) + "," + num(px.y()) + " ";
                }
                map.add_element("<polygon points=\"" + tri + "\" fill=\"none\" stroke=\"" + mode_colour(w[i].mode) +
                                "\" stroke-width=\"0.6\" stroke-opacity=\"0.3\"/>");
            }
        }
        map.add_legend("#888888", "platform, swept", true);
        add_obstacles(map, *s.scene);
    }

    ModeSet used;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        if (w[i].mode != w[i + 1].mode) continue;
        map.add_polyline({Vec2(w[i].pose.x, w[i].pose.y), Vec2(w[i + 1].pose.x, w[i + 1].pose.y)},
                         mode_colour(w[i].mode), 3.0);
        used.insert(w[i].mode);
    }
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (used.contains(m)) map.add_legend(mode_colour(m), "mode " + std::to_string(m.number()) + " " + greek(m.active_joints()), true);
    }

    const Pose& start = w.empty() ? query_start : w.front().pose;
    const Pose& goal = w.empty() ? query_goal : w.back().pose;
    if (!w.empty()) {
        if (s.scene) {  // the links and platform at their true widths, at the start and the goal only
            for (const vam::Waypoint* d : {&w.front(), &w.back()}) {
                Posture q;
                if (inverse_kinematics(mechanism, d->pose, q))
                    map.add_element(bodies_svg(map.frame(), q, *s.scene, mode_colour(d->mode), 0.2));
            }
        }
        map.add_element(mechanism_at(map.frame(), mechanism, start, w.front().mode));
        map.add_element(mechanism_at(map.frame(), mechanism, goal, w.back().mode));
    }
    // The ends first: the switches' labels are then placed clear of them.
    map.add_point(Vec2(start.x, start.y), "white", "start", 5.0);
    map.add_point(Vec2(goal.x, goal.y), "white", "goal", 5.0);
    int switch_number = 0;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        if (w[i].mode == w[i + 1].mode) continue;
        map.add_element(mechanism_at(map.frame(), mechanism, w[i].pose, w[i + 1].mode));
        map.add_point(Vec2(w[i].pose.x, w[i].pose.y), "black",
                      "switch " + std::to_string(++switch_number) + ": " + std::to_string(w[i].mode.number()) +
                          " to " + std::to_string(w[i + 1].mode.number()),
                      5.0);
    }
    if (switch_number > 0) map.add_legend_dot("black", "switch (at rest)");
    if (!w.empty()) {
        // The mechanism drawn at the start, the goal and each switch: which joints drive.
        map.add_legend("#222222", "mechanism at start, goal, switches", true);
        map.add_legend_dot(mode_colour(w.front().mode), "driven joint, in its mode's colour: A_i for α_i, B_i for δ_i");
        map.add_legend_dot("white", "joint not driven");
    }
    return map.str();
}

}  // namespace vam
