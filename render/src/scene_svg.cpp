#include "vam/render/scene_svg.hpp"

#include <cstdio>

#include "vam/kinematics/error.hpp"

namespace vam {
namespace {

std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", v);
    return buffer;
}

}  // namespace

void add_obstacles(SvgMap& map, const Scene& scene, const std::string& fill) {
    const SvgFrame& f = map.frame();
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
        const Obstacle& o = scene.obstacles[k];
        Vec2 label_at;
        if (o.shape == Obstacle::Shape::Circle) {
            const Vec2 c = f.to_pixel(o.center);
            map.add_element("<circle cx=\"" + num(c.x()) + "\" cy=\"" + num(c.y()) + "\" r=\"" +
                            num(o.radius * f.scale) + "\" fill=\"" + fill + "\" fill-opacity=\"0.85\"/>");
            label_at = o.center;
        } else {
            std::string points;
            label_at = Vec2::Zero();
            for (const Vec2& v : o.polygon) {
                const Vec2 p = f.to_pixel(v);
                points += num(p.x()) + "," + num(p.y()) + " ";
                label_at += v / static_cast<double>(o.polygon.size());
            }
            map.add_element("<polygon points=\"" + points + "\" fill=\"" + fill + "\" fill-opacity=\"0.85\"/>");
        }
        const Vec2 p = f.to_pixel(label_at);
        map.add_element("<text x=\"" + num(p.x()) + "\" y=\"" + num(p.y() + 4.0) +
                        "\" font-size=\"10\" text-anchor=\"middle\" fill=\"white\">" + std::to_string(k + 1) + "</text>");
    }
    if (!scene.obstacles.empty()) map.add_legend(fill, "obstacle k");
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
    const std::string removed = "#f4a261";
    out.svg.add_cells(g, shade, {palette.dark, palette.mid, removed, palette.light});
    out.svg.add_legend(palette.dark, "unreachable");
    out.svg.add_legend(palette.mid, "valid in no mode");
    out.svg.add_legend(removed, "valid by the indices, infeasible (limits or scene)");
    out.svg.add_legend(palette.light, "valid in some mode, feasible");
    if (const Feasibility* f = evaluator.feasibility())
        if (f->scene()) add_obstacles(out.svg, *f->scene());
    return out;
}

}  // namespace vam
