#include "vam/render/scene_svg.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/render/palette.hpp"

#include "svg_number.hpp"

namespace vam {
namespace {

using render_detail::num;

/// The polygon clipped to the box (Sutherland-Hodgman); empty when they do not meet.
std::vector<Vec2> clip_to_box(std::vector<Vec2> poly, const Box2& box) {
    for (int edge = 0; edge < 4 && !poly.empty(); ++edge) {
        const int axis = edge % 2;
        const bool low = edge < 2;
        const double bound = low ? box.lo[axis] : box.hi[axis];
        const auto inside = [&](const Vec2& p) { return low ? p[axis] >= bound : p[axis] <= bound; };
        std::vector<Vec2> out;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Vec2& a = poly[i];
            const Vec2& b = poly[(i + 1) % poly.size()];
            if (inside(a)) out.push_back(a);
            if (inside(a) != inside(b)) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
        }
        poly = std::move(out);
    }
    return poly;
}

/// What an obstacle blocks, from its layers and the scene's body layers
/// (docs/conventions.md section 7): "the links", "the links and the platform", ...
std::string blocked_bodies(const Obstacle& o, const BodyLayers& layers) {
    const bool proximal = o.on_layer(layers.proximal), distal = o.on_layer(layers.distal),
               platform = o.on_layer(layers.platform);
    std::string links = proximal && distal ? "the links" : proximal ? "the proximal links" : distal ? "the distal links" : "";
    if (platform) return links.empty() ? "the platform only" : links + " and the platform";
    return links.empty() ? "no body (none is on its layers)" : links + ", not the platform";
}

}  // namespace

std::vector<ObstacleLegendEntry> obstacle_legend(const Scene& scene) {
    std::vector<std::pair<std::string, std::vector<std::size_t>>> groups;  // what they block, which
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
        const std::string blocks = blocked_bodies(scene.obstacles[k], scene.layers);
        auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& e) { return e.first == blocks; });
        if (g == groups.end()) groups.push_back({blocks, {k}});
        else g->second.push_back(k);
    }
    // One entry per kind: "obstacles 1, 2: block the links, not the platform".
    std::vector<ObstacleLegendEntry> out;
    for (const auto& [blocks, which] : groups) {
        std::string numbers;
        for (std::size_t i = 0; i < which.size(); ++i) numbers += (i ? ", " : "") + std::to_string(which[i] + 1);
        const bool one = which.size() == 1;
        out.push_back({scene.obstacles[which.front()].on_layer(scene.layers.platform),
                       (one ? "obstacle " : "obstacles ") + numbers + (one ? ": blocks " : ": block ") + blocks});
    }
    return out;
}

void add_obstacles(SvgMap& map, const Scene& scene, const std::string& fill) {
    const SvgFrame& f = map.frame();
    // Obstacles the platform passes over (link layers only) are drawn lighter.
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
        const Obstacle& o = scene.obstacles[k];
        const bool platform = o.on_layer(scene.layers.platform);
        const std::string colour = platform ? fill : kLinkObstacleColour;
        Vec2 label_at;
        if (o.shape == Obstacle::Shape::Circle) {
            const Vec2 c = f.to_pixel(o.center);
            map.add_element("<circle cx=\"" + num(c.x()) + "\" cy=\"" + num(c.y()) + "\" r=\"" +
                            num(o.radius * f.scale) + "\" fill=\"" + colour + "\" fill-opacity=\"0.85\" stroke=\"#5a2d0c\" stroke-width=\"1\"/>");
            label_at = o.center.cwiseMax(f.world.lo).cwiseMin(f.world.hi);
        } else {
            std::string points;
            for (const Vec2& v : o.polygon) {
                const Vec2 p = f.to_pixel(v);
                points += num(p.x()) + "," + num(p.y()) + " ";
            }
            // The number goes on the part of the obstacle inside the picture.
            const std::vector<Vec2> seen = clip_to_box(o.polygon, f.world);
            label_at = Vec2::Zero();
            for (const Vec2& v : seen.empty() ? o.polygon : seen) label_at += v;
            label_at /= static_cast<double>(seen.empty() ? o.polygon.size() : seen.size());
            map.add_element("<polygon points=\"" + points + "\" fill=\"" + colour + "\" fill-opacity=\"0.85\" stroke=\"#5a2d0c\" stroke-width=\"1\"/>");
        }
        // Kept 6 px inside the plot, so that the number is never clipped away.
        const double inset = 6.0 / f.scale;
        label_at = label_at.cwiseMax(f.world.lo + Vec2(inset, inset)).cwiseMin(f.world.hi - Vec2(inset, inset));
        // Dark on a light halo: readable on the obstacle's colour, a thin wall and the maps.
        map.add_text(label_at, std::to_string(k + 1), 11.0, "#1a1a1a", "#ffffff");
    }
    for (const ObstacleLegendEntry& e : obstacle_legend(scene))
        map.add_legend(e.blocks_platform ? fill : kLinkObstacleColour, e.text);
}

std::string bodies_svg(const SvgFrame& f, const Posture& q, const Scene& scene, const std::string& colour,
                       double opacity) {
    std::string out = "<g opacity=\"" + num(opacity) + "\" stroke=\"" + colour + "\" stroke-linecap=\"round\" "
                      "stroke-linejoin=\"round\" fill=\"" + colour + "\">";
    const double link_px = 2.0 * scene.link_radius * f.scale;
    for (int i = 0; i < 3; ++i) {
        for (const auto& seg : {std::make_pair(q.a[i], q.b[i]), std::make_pair(q.b[i], q.c[i])}) {
            const Vec2 p = f.to_pixel(seg.first), r = f.to_pixel(seg.second);
            out += "<line x1=\"" + num(p.x()) + "\" y1=\"" + num(p.y()) + "\" x2=\"" + num(r.x()) + "\" y2=\"" +
                   num(r.y()) + "\" stroke-width=\"" + num(link_px) + "\"/>";
        }
    }
    std::string tri;
    for (int i = 0; i < 3; ++i) {
        const Vec2 p = f.to_pixel(q.c[i]);
        tri += num(p.x()) + "," + num(p.y()) + " ";
    }
    // A stroke of twice the radius grows the triangle by the radius (half of it outside).
    out += "<polygon points=\"" + tri + "\" stroke-width=\"" + num(2.0 * scene.platform_radius * f.scale) + "\"/>";
    return out + "</g>";
}

FeasibilityMap feasibility_map_at(const ModeEvaluator& evaluator, double phi, int grid, const std::string& title) {
    require_finite("phi", phi);
    const Mechanism& mechanism = evaluator.mechanism();
    const ModeEvaluator indices_only(mechanism, evaluator.options(), evaluator.thresholds());
    const PositionGrid g = PositionGrid::covering(mechanism.reachable_box(phi), grid);
    std::vector<std::uint8_t> shade(g.size());
    FeasibilityMap out{SvgMap(g.bounds(), title), 0, 0};
    out.svg.set_axis_unit(axis_unit(mechanism.geometry()));
    Posture posture;
    for (int iy = 0; iy < g.ny; ++iy) {
        for (int ix = 0; ix < g.nx; ++ix) {
            const Vec2 p = g.node(ix, iy);
            const Pose pose{p.x(), p.y(), phi};
            std::uint8_t s = 0;
            if (inverse_kinematics(mechanism, pose, posture)) {
                const bool by_indices = !indices_only.valid_modes(pose).empty();
                const bool valid = by_indices && !evaluator.valid_modes(pose).empty();
                s = valid ? 3 : by_indices ? 2 : 1;
                out.valid += valid;
                out.removed += by_indices && !valid;
            }
            shade[g.index(ix, iy)] = s;
        }
    }
    const MapPalette palette;
    const std::string removed = "#9ecae1";  // unlike the obstacles' browns and the greys
    out.svg.add_cells(g, shade, {palette.dark, palette.mid, removed, palette.light});
    out.svg.add_legend(palette.dark, "unreachable");
    out.svg.add_legend(palette.mid, "valid in no mode");
    out.svg.add_legend(removed, "valid by the indices, infeasible (joint limits or scene)");
    out.svg.add_legend(palette.light, "valid in some mode, feasible");
    if (const Feasibility* f = evaluator.feasibility())
        if (f->scene()) add_obstacles(out.svg, *f->scene());
    return out;
}

}  // namespace vam
