// SVG maps of the position plane (the paper's Figures 3 and 4).

#include "vam/render/workspace_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "vam/kinematics/error.hpp"

namespace vam {
namespace {

constexpr double kMarginLeft = 56.0, kMarginRight = 250.0, kMarginTop = 44.0, kMarginBottom = 48.0;

std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", v);
    return buffer;
}

std::string escape(const std::string& text) {
    std::string out;
    for (char ch : text) {
        switch (ch) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += ch;
        }
    }
    return out;
}

// 1, 2 or 5 times a power of ten, giving about `target` ticks over `span`.
double tick_step(double span, int target) {
    const double raw = span / target;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (m * power >= raw) return m * power;
    }
    return 10.0 * power;
}

std::string tick_label(double v, double step) {
    char buffer[32];
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
    return buffer;
}

}  // namespace

SvgMap::SvgMap(const Box2& world, std::string title, double plot_width_px) : title_(std::move(title)) {
    const Vec2 extent = world.hi - world.lo;
    if (!(extent.x() > 0.0) || !(extent.y() > 0.0) || !extent.allFinite()) {
        throw_invalid("svg map", "the region to draw is empty");
    }
    if (!(plot_width_px > 10.0)) throw_invalid("svg map", "plot width must exceed 10 pixels");
    frame_.world = world;
    frame_.scale = plot_width_px / extent.x();
    frame_.offset = Vec2(kMarginLeft, kMarginTop);
    frame_.width = kMarginLeft + plot_width_px + kMarginRight;
    frame_.height = kMarginTop + frame_.scale * extent.y() + kMarginBottom;
}

void SvgMap::add_cells(const PositionGrid& grid, const std::vector<std::uint8_t>& shade,
                       const std::vector<std::string>& palette) {
    if (shade.size() != grid.size()) throw_invalid("svg map", "shade count does not match the grid");
    const auto colour = [&](std::uint8_t s) { return s < palette.size() ? palette[s] : std::string(); };
    // The most frequent shade is one background rectangle; runs of the others go on top.
    std::vector<std::size_t> counts(256, 0);
    for (std::uint8_t s : shade) ++counts[s];
    const auto background = static_cast<std::uint8_t>(std::max_element(counts.begin(), counts.end()) - counts.begin());
    // Pixel edges rounded once, so neighbouring rectangles share them exactly.
    const auto px = [](double v) { return std::round(v * 100.0) / 100.0; };
    const double h = grid.step;
    const Box2 b = grid.bounds();
    const Vec2 top_left = frame_.to_pixel(Vec2(b.lo.x(), b.hi.y())), bottom_right = frame_.to_pixel(Vec2(b.hi.x(), b.lo.y()));
    std::ostringstream out;
    const auto rect = [&](double left, double top, double right, double bottom, const std::string& fill) {
        out << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(right - left)
            << "\" height=\"" << num(bottom - top) << "\" fill=\"" << fill << "\"/>\n";
    };
    if (!colour(background).empty()) {
        rect(px(top_left.x()), px(top_left.y()), px(bottom_right.x()), px(bottom_right.y()), colour(background));
    }
    for (int iy = 0; iy < grid.ny; ++iy) {
        const double top = px(frame_.to_pixel(grid.node(0, iy) + Vec2(0.0, 0.5 * h)).y());
        const double bottom = px(frame_.to_pixel(grid.node(0, iy) - Vec2(0.0, 0.5 * h)).y());
        for (int start = 0; start < grid.nx;) {
            const std::uint8_t s = shade[grid.index(start, iy)];
            int end = start + 1;
            while (end < grid.nx && shade[grid.index(end, iy)] == s) ++end;
            if (s != background && !colour(s).empty()) {
                rect(px(frame_.to_pixel(grid.node(start, iy) - Vec2(0.5 * h, 0.0)).x()), top,
                     px(frame_.to_pixel(grid.node(end - 1, iy) + Vec2(0.5 * h, 0.0)).x()), bottom, colour(s));
            }
            start = end;
        }
    }
    layers_ += "<g shape-rendering=\"crispEdges\" stroke=\"none\">\n" + out.str() + "</g>\n";
}

void SvgMap::add_circle(const Vec2& centre, double radius, const std::string& stroke, double stroke_px) {
    const Vec2 c = frame_.to_pixel(centre);
    layers_ += "<circle cx=\"" + num(c.x()) + "\" cy=\"" + num(c.y()) + "\" r=\"" + num(radius * frame_.scale) +
               "\" fill=\"none\" stroke=\"" + stroke + "\" stroke-width=\"" + num(stroke_px) + "\"/>\n";
}

void SvgMap::add_polyline(const std::vector<Vec2>& points, const std::string& stroke, double stroke_px) {
    std::string list;
    for (const Vec2& p : points) {
        const Vec2 q = frame_.to_pixel(p);
        list += (list.empty() ? "" : " ") + num(q.x()) + "," + num(q.y());
    }
    layers_ += "<polyline points=\"" + list + "\" fill=\"none\" stroke=\"" + stroke + "\" stroke-width=\"" +
               num(stroke_px) + "\" stroke-linejoin=\"round\"/>\n";
}

void SvgMap::add_point(const Vec2& p, const std::string& fill, const std::string& label, double radius_px) {
    const Vec2 q = frame_.to_pixel(p);
    layers_ += "<circle cx=\"" + num(q.x()) + "\" cy=\"" + num(q.y()) + "\" r=\"" + num(radius_px) + "\" fill=\"" +
               fill + "\"/>\n";
    if (!label.empty()) {
        layers_ += "<text x=\"" + num(q.x() + radius_px + 3.0) + "\" y=\"" + num(q.y() - radius_px) +
                   "\" font-size=\"12\">" + escape(label) + "</text>\n";
    }
}

void SvgMap::add_element(const std::string& svg) { layers_ += svg + "\n"; }

void SvgMap::add_legend(const std::string& colour, const std::string& label, bool line) {
    legend_.push_back({label, {colour, line}});
}

std::string SvgMap::str() const {
    const SvgFrame& f = frame_;
    const Vec2 lo = f.to_pixel(Vec2(f.world.lo.x(), f.world.hi.y()));  // top-left
    const Vec2 hi = f.to_pixel(Vec2(f.world.hi.x(), f.world.lo.y()));  // bottom-right
    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(f.width) << "\" height=\"" << num(f.height)
        << "\" viewBox=\"0 0 " << num(f.width) << " " << num(f.height) << "\" font-family=\"sans-serif\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<defs><clipPath id=\"plot\"><rect x=\"" << num(lo.x()) << "\" y=\"" << num(lo.y()) << "\" width=\""
        << num(hi.x() - lo.x()) << "\" height=\"" << num(hi.y() - lo.y()) << "\"/></clipPath></defs>\n"
        << "<text x=\"" << num(f.width / 2) << "\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">" << escape(title_)
        << "</text>\n<g clip-path=\"url(#plot)\">\n" << layers_ << "</g>\n"
        << "<rect x=\"" << num(lo.x()) << "\" y=\"" << num(lo.y()) << "\" width=\"" << num(hi.x() - lo.x())
        << "\" height=\"" << num(hi.y() - lo.y()) << "\" fill=\"none\" stroke=\"black\"/>\n";
    // Axes: ticks on the bottom (x) and left (y) edges of the plot.
    for (int axis = 0; axis < 2; ++axis) {
        const double a = f.world.lo[axis], b = f.world.hi[axis];
        const double step = tick_step(b - a, 8);
        for (double v = std::ceil(a / step - 1e-9) * step; v <= b + 1e-9 * step; v += step) {
            const Vec2 p = f.to_pixel(axis == 0 ? Vec2(v, f.world.lo.y()) : Vec2(f.world.lo.x(), v));
            if (axis == 0) {
                out << "<line x1=\"" << num(p.x()) << "\" y1=\"" << num(p.y()) << "\" x2=\"" << num(p.x())
                    << "\" y2=\"" << num(p.y() + 5) << "\" stroke=\"black\"/><text x=\"" << num(p.x()) << "\" y=\""
                    << num(p.y() + 18) << "\" font-size=\"11\" text-anchor=\"middle\">" << tick_label(v, step)
                    << "</text>\n";
            } else {
                out << "<line x1=\"" << num(p.x() - 5) << "\" y1=\"" << num(p.y()) << "\" x2=\"" << num(p.x())
                    << "\" y2=\"" << num(p.y()) << "\" stroke=\"black\"/><text x=\"" << num(p.x() - 8) << "\" y=\""
                    << num(p.y() + 4) << "\" font-size=\"11\" text-anchor=\"end\">" << tick_label(v, step)
                    << "</text>\n";
            }
        }
    }
    out << "<text x=\"" << num((lo.x() + hi.x()) / 2) << "\" y=\"" << num(hi.y() + 38)
        << "\" font-size=\"13\" text-anchor=\"middle\" font-style=\"italic\">x</text>\n"
        << "<text x=\"" << num(lo.x() - 40) << "\" y=\"" << num((lo.y() + hi.y()) / 2)
        << "\" font-size=\"13\" text-anchor=\"middle\" font-style=\"italic\">y</text>\n";
    double y = lo.y() + 8;
    const double x = hi.x() + 16;
    for (const auto& [label, style] : legend_) {
        if (style.second) {
            out << "<line x1=\"" << num(x) << "\" y1=\"" << num(y + 7) << "\" x2=\"" << num(x + 18) << "\" y2=\""
                << num(y + 7) << "\" stroke=\"" << style.first << "\" stroke-width=\"2\"/>\n";
        } else {
            out << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"18\" height=\"14\" fill=\""
                << style.first << "\" stroke=\"black\" stroke-width=\"0.5\"/>\n";
        }
        out << "<text x=\"" << num(x + 24) << "\" y=\"" << num(y + 11) << "\" font-size=\"11\">" << escape(label)
            << "</text>\n";
        y += 22;
    }
    out << "</svg>\n";
    return out.str();
}

std::string dextrous_map_svg(const DextrousMap& map, WorkspaceCriterion criterion, ModeChoice choice,
                             const Disc& rdw, const std::string& title, const MapPalette& palette) {
    // Shades of Figures 3-4, in the order of DextrousMap::Shade.
    std::vector<std::uint8_t> shade(map.grid.size());
    for (std::size_t i = 0; i < shade.size(); ++i) shade[i] = static_cast<std::uint8_t>(map.shade(i, criterion, choice));
    SvgMap svg(map.grid.bounds(), title);
    svg.add_cells(map.grid, shade, {palette.dark, palette.mid, palette.light});
    if (rdw.found) svg.add_circle(rdw.centre, rdw.radius, palette.circle);
    svg.add_legend(palette.dark, "φ cannot sweep the range");
    svg.add_legend(palette.mid, "criterion fails somewhere");
    svg.add_legend(palette.light, "good for every φ");
    svg.add_legend(palette.circle, "RDW, r = " + num(rdw.radius), true);
    return svg.str();
}

SvgMap workspace_map_at(const ModeEvaluator& evaluator, double phi, ModeSet modes, int grid, const std::string& title,
                        const MapPalette& palette) {
    require_finite("phi", phi);
    const Mechanism& mechanism = evaluator.mechanism();
    const PositionGrid g = PositionGrid::covering(mechanism.reachable_box(phi), grid);
    std::vector<std::uint8_t> shade(g.size());
    Posture posture;
    for (int iy = 0; iy < g.ny; ++iy) {
        for (int ix = 0; ix < g.nx; ++ix) {
            const Vec2 p = g.node(ix, iy);
            const Pose pose{p.x(), p.y(), phi};
            const bool reachable = inverse_kinematics(mechanism, pose, posture);
            const bool valid = reachable && !(evaluator.valid_modes(pose) & modes).empty();
            shade[g.index(ix, iy)] = valid ? 2 : reachable ? 1 : 0;
        }
    }
    SvgMap svg(g.bounds(), title);
    svg.add_cells(g, shade, {palette.dark, palette.mid, palette.light});
    svg.add_legend(palette.dark, "unreachable");
    svg.add_legend(palette.mid, "valid in no mode of " + modes.str());
    svg.add_legend(palette.light, "valid in a mode of " + modes.str());
    return svg;
}

}  // namespace vam
