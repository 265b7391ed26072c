// SVG maps of the position plane (the paper's Figures 3 and 4).

#include "vam/render/workspace_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "vam/base/error.hpp"

#include "svg_number.hpp"

namespace vam {
namespace {

constexpr double kMarginLeft = 56.0, kMarginRight = 270.0, kMarginTop = 44.0, kMarginBottom = 48.0;
// The legend column: samples at 16 px right of the plot, text 24 px further, 11 px font.
constexpr double kLegendFont = 11.0;
constexpr std::size_t kLegendChars =
    static_cast<std::size_t>((kMarginRight - 16.0 - 24.0 - 4.0) / (kSvgCharWidthEm * kLegendFont));

std::size_t utf8_chars(const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
}

/// `text` wrapped at spaces into lines of at most `width` characters (UTF-8 aware: a
/// Greek letter counts once).
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
    const auto chars = utf8_chars;
    std::vector<std::string> lines;
    std::string line;
    std::size_t at = 0;
    while (at <= text.size()) {
        std::size_t end = text.find(' ', at);
        if (end == std::string::npos) end = text.size();
        const std::string word = text.substr(at, end - at);
        if (!line.empty() && chars(line) + 1 + chars(word) > width) {
            lines.push_back(line);
            line = word;
        } else {
            line += (line.empty() ? "" : " ") + word;
        }
        at = end + 1;
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
}


bool overlaps(const std::array<double, 4>& a, const std::array<double, 4>& b) {
    return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

using render_detail::num;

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

// The length of the segment (x0, y0)-(x1, y1) inside the box (Liang-Barsky clipping).
double length_inside(const std::array<double, 4>& seg, const std::array<double, 4>& box) {
    const double dx = seg[2] - seg[0], dy = seg[3] - seg[1];
    double t0 = 0.0, t1 = 1.0;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {seg[0] - box[0], box[2] - seg[0], seg[1] - box[1], box[3] - seg[1]};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0.0) {
            if (q[k] < 0.0) return 0.0;
            continue;
        }
        const double r = q[k] / p[k];
        if (p[k] < 0.0) t0 = std::max(t0, r);
        else t1 = std::min(t1, r);
        if (t0 > t1) return 0.0;
    }
    return (t1 - t0) * std::hypot(dx, dy);
}

// The title with "κ_F⁻¹" typeset: F as a subscript.
std::string typeset_title(const std::string& escaped) {
    const std::string plain = "\u03ba_F\u207b\u00b9";
    const std::string set = "\u03ba<tspan baseline-shift=\"sub\" font-size=\"11\">F</tspan>\u207b\u00b9";
    std::string out = escaped;
    for (auto at = out.find(plain); at != std::string::npos; at = out.find(plain, at + set.size())) out.replace(at, plain.size(), set);
    return out;
}

}  // namespace

AxisUnit axis_unit(const Geometry& geometry) {
    AxisUnit u;
    std::optional<double> metres;
    if (geometry.elastostatics && geometry.elastostatics->length_unit_m) metres = geometry.elastostatics->length_unit_m;
    else if (geometry.dynamics) metres = geometry.dynamics->length_unit_m;
    if (metres) {
        u.name = "m";
        u.scale = *metres;
    }
    return u;
}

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
    for (std::size_t k = 1; k < points.size(); ++k) {
        const Vec2 a = frame_.to_pixel(points[k - 1]), b = frame_.to_pixel(points[k]);
        segments_.push_back({a.x(), a.y(), b.x(), b.y()});
    }
}

void SvgMap::add_point(const Vec2& p, const std::string& fill, const std::string& label, double radius_px) {
    const Vec2 q = frame_.to_pixel(p);
    layers_ += "<circle cx=\"" + num(q.x()) + "\" cy=\"" + num(q.y()) + "\" r=\"" + num(radius_px) + "\" fill=\"" +
               fill + "\" stroke=\"black\" stroke-width=\"1\"/>\n";
    // Later labels keep off the dot too.
    text_boxes_.push_back({q.x() - radius_px, q.y() - radius_px, q.x() + radius_px, q.y() + radius_px});
    const Vec2 plot_lo = frame_.to_pixel(Vec2(frame_.world.lo.x(), frame_.world.hi.y()));
    const Vec2 plot_hi = frame_.to_pixel(Vec2(frame_.world.hi.x(), frame_.world.lo.y()));
    // A point outside the plot is clipped away, and so would its label be.
    if (label.empty() || q.x() < plot_lo.x() || q.x() > plot_hi.x() || q.y() < plot_lo.y() || q.y() > plot_hi.y()) return;
    constexpr double font = 12.0;
    const double w = kSvgCharWidthEm * font * static_cast<double>(utf8_chars(label)), pad = 2.0;
    const double gap = radius_px + 3.0;
    // Candidate baselines (left x, baseline y): above right first, as before, then the
    // other sides and further out.
    std::vector<std::pair<double, double>> candidates;
    for (double ring : {0.0, 1.0, 2.0}) {
        const double up = q.y() - radius_px - ring * (font + 2.0), down = q.y() + radius_px + 0.8 * font + ring * (font + 2.0);
        candidates.push_back({q.x() + gap, up});
        candidates.push_back({q.x() + gap, down});
        candidates.push_back({q.x() - gap - w, up});
        candidates.push_back({q.x() - gap - w, down});
        candidates.push_back({q.x() - w / 2, q.y() - gap - 0.25 * font - ring * (font + 2.0)});
        candidates.push_back({q.x() - w / 2, q.y() + gap + 0.8 * font + ring * (font + 2.0)});
    }
    std::array<double, 4> chosen{};
    double best = -1.0;
    for (const auto& [x, y] : candidates) {
        const std::array<double, 4> box{x - pad, y - 0.8 * font - pad, x + w + pad, y + 0.25 * font + pad};
        // Overlap with the texts so far, and any part outside the plot, count against it.
        double penalty = 0.0;
        for (std::size_t i = 0; i + 1 < text_boxes_.size(); ++i) {  // not this point's own dot
            const auto& other = text_boxes_[i];
            if (overlaps(box, other))  // overlapping text weighs far more than a crossing line
                penalty += 100.0 * (std::min(box[2], other[2]) - std::max(box[0], other[0])) *
                           (std::min(box[3], other[3]) - std::max(box[1], other[1]));
        }
        // A line through the label: its length inside, weighted as a strip of 4 px.
        for (const auto& seg : segments_) penalty += 4.0 * length_inside(seg, box);
        if (box[0] < plot_lo.x() || box[2] > plot_hi.x() || box[1] < plot_lo.y() || box[3] > plot_hi.y())
            penalty += 1e6;
        if (best < 0.0 || penalty < best) {
            best = penalty;
            chosen = box;
        }
        if (penalty == 0.0) break;
    }
    text_boxes_.push_back(chosen);
    layers_ += "<text x=\"" + num(chosen[0] + pad) + "\" y=\"" + num(chosen[3] - pad - 0.25 * font) +
               "\" font-size=\"12\">" + escape(label) + "</text>\n";
}

void SvgMap::add_text(const Vec2& p, const std::string& text, double font_px, const std::string& fill,
                      const std::string& halo) {
    const Vec2 q = frame_.to_pixel(p);
    const double w = kSvgCharWidthEm * font_px * static_cast<double>(utf8_chars(text));
    const double baseline = q.y() + 0.3 * font_px;  // centred vertically about p
    text_boxes_.push_back({q.x() - w / 2 - 1.0, baseline - 0.8 * font_px - 1.0, q.x() + w / 2 + 1.0,
                           baseline + 0.25 * font_px + 1.0});
    layers_ += "<text x=\"" + num(q.x()) + "\" y=\"" + num(baseline) + "\" font-size=\"" + num(font_px) +
               "\" text-anchor=\"middle\" fill=\"" + fill + "\"" +
               (halo.empty() ? std::string() : " stroke=\"" + halo + "\" stroke-width=\"3\" paint-order=\"stroke\"") + ">" +
               escape(text) + "</text>\n";
}

void SvgMap::add_element(const std::string& svg) { layers_ += svg + "\n"; }

void SvgMap::add_legend(const std::string& colour, const std::string& label, bool line) {
    legend_.push_back({label, colour, line ? Sample::Line : Sample::Swatch});
}

void SvgMap::add_legend_dot(const std::string& fill, const std::string& label) {
    legend_.push_back({label, fill, Sample::Dot});
}

std::string SvgMap::str() const {
    const SvgFrame& f = frame_;
    const Vec2 lo = f.to_pixel(Vec2(f.world.lo.x(), f.world.hi.y()));  // top-left
    const Vec2 hi = f.to_pixel(Vec2(f.world.hi.x(), f.world.lo.y()));  // bottom-right
    // The canvas grows downwards when the legend is longer than the plot is high.
    double legend_bottom = lo.y() + 8;
    for (const LegendEntry& e : legend_) legend_bottom += 14.0 * static_cast<double>(wrap(e.label, kLegendChars).size()) + 8;
    const double height = std::max(f.height, legend_bottom + 8);
    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(f.width) << "\" height=\"" << num(height)
        << "\" viewBox=\"0 0 " << num(f.width) << " " << num(height) << "\" font-family=\"sans-serif\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<defs><clipPath id=\"plot\"><rect x=\"" << num(lo.x()) << "\" y=\"" << num(lo.y()) << "\" width=\""
        << num(hi.x() - lo.x()) << "\" height=\"" << num(hi.y() - lo.y()) << "\"/></clipPath></defs>\n"
        << "<text class=\"title\" x=\"" << num(f.width / 2) << "\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">"
        << typeset_title(escape(title_))
        << "</text>\n<g clip-path=\"url(#plot)\">\n" << layers_ << "</g>\n"
        << "<rect x=\"" << num(lo.x()) << "\" y=\"" << num(lo.y()) << "\" width=\"" << num(hi.x() - lo.x())
        << "\" height=\"" << num(hi.y() - lo.y()) << "\" fill=\"none\" stroke=\"black\"/>\n";
    // Axes: ticks on the bottom (x) and left (y) edges of the plot, in the axis unit.
    const double scale = unit_.scale;
    for (int axis = 0; axis < 2; ++axis) {
        const double a = f.world.lo[axis] * scale, b = f.world.hi[axis] * scale;
        const double step = tick_step(b - a, 8);
        for (double v = std::ceil(a / step - 1e-9) * step; v <= b + 1e-9 * step; v += step) {
            const double w = v / scale;  // the tick in geometry units
            const Vec2 p = f.to_pixel(axis == 0 ? Vec2(w, f.world.lo.y()) : Vec2(f.world.lo.x(), w));
            if (axis == 0) {
                out << "<g class=\"xtick\"><line x1=\"" << num(p.x()) << "\" y1=\"" << num(p.y()) << "\" x2=\"" << num(p.x())
                    << "\" y2=\"" << num(p.y() + 5) << "\" stroke=\"black\"/><text x=\"" << num(p.x()) << "\" y=\""
                    << num(p.y() + 18) << "\" font-size=\"11\" text-anchor=\"middle\">" << tick_label(v, step)
                    << "</text></g>\n";
            } else {
                out << "<g class=\"ytick\"><line x1=\"" << num(p.x() - 5) << "\" y1=\"" << num(p.y()) << "\" x2=\"" << num(p.x())
                    << "\" y2=\"" << num(p.y()) << "\" stroke=\"black\"/><text x=\"" << num(p.x() - 8) << "\" y=\""
                    << num(p.y() + 4) << "\" font-size=\"11\" text-anchor=\"end\">" << tick_label(v, step)
                    << "</text></g>\n";
            }
        }
    }
    out << "<text x=\"" << num((lo.x() + hi.x()) / 2) << "\" y=\"" << num(hi.y() + 38)
        << "\" font-size=\"13\" text-anchor=\"middle\" class=\"xlabel\">x ("
        << escape(unit_.name) << ")</text>\n"
        << "<text class=\"ylabel\" transform=\"translate(" << num(lo.x() - 40) << "," << num((lo.y() + hi.y()) / 2)
        << ") rotate(-90)\" font-size=\"13\" text-anchor=\"middle\">y ("
        << escape(unit_.name) << ")</text>\n";
    double y = lo.y() + 8;
    const double x = hi.x() + 16;
    for (const LegendEntry& e : legend_) {
        if (e.sample == Sample::Line) {
            out << "<line x1=\"" << num(x) << "\" y1=\"" << num(y + 7) << "\" x2=\"" << num(x + 18) << "\" y2=\""
                << num(y + 7) << "\" stroke=\"" << e.colour << "\" stroke-width=\"2\"/>\n";
        } else if (e.sample == Sample::Dot) {
            out << "<circle cx=\"" << num(x + 9) << "\" cy=\"" << num(y + 7) << "\" r=\"3\" fill=\"" << e.colour
                << "\" stroke=\"#222222\" stroke-width=\"1\"/>\n";
        } else {
            out << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"18\" height=\"14\" fill=\""
                << e.colour << "\" stroke=\"black\" stroke-width=\"0.5\"/>\n";
        }
        for (const std::string& text : wrap(e.label, kLegendChars)) {
            out << "<text x=\"" << num(x + 24) << "\" y=\"" << num(y + 11) << "\" font-size=\"" << num(kLegendFont)
                << "\">" << escape(text) << "</text>\n";
            y += 14;
        }
        y += 8;
    }
    out << "</svg>\n";
    return out.str();
}

std::string dextrous_map_svg(const DextrousMap& map, WorkspaceCriterion criterion, ModeChoice choice,
                             const Disc& rdw, const std::string& title, const MapPalette& palette,
                             const AxisUnit& unit) {
    // Shades of Figures 3-4, in the order of DextrousMap::Shade.
    std::vector<std::uint8_t> shade(map.grid.size());
    for (std::size_t i = 0; i < shade.size(); ++i) shade[i] = static_cast<std::uint8_t>(map.shade(i, criterion, choice));
    SvgMap svg(map.grid.bounds(), title);
    svg.set_axis_unit(unit);
    svg.add_cells(map.grid, shade, {palette.dark, palette.mid, palette.light});
    if (rdw.found) svg.add_circle(rdw.centre, rdw.radius, palette.circle);
    svg.add_legend(palette.dark, "φ cannot sweep the range");
    svg.add_legend(palette.mid, "criterion fails somewhere");
    svg.add_legend(palette.light, "good for every φ");
    svg.add_legend(palette.circle, "RDW, r = " + num(rdw.radius * unit.scale) + " " + unit.name, true);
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
    svg.set_axis_unit(vam::axis_unit(mechanism.geometry()));
    svg.add_cells(g, shade, {palette.dark, palette.mid, palette.light});
    svg.add_legend(palette.dark, "unreachable");
    svg.add_legend(palette.mid, "valid in no mode of " + modes.str());
    svg.add_legend(palette.light, "valid in a mode of " + modes.str());
    return svg;
}

}  // namespace vam
