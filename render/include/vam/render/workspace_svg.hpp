#pragma once
// SVG maps of the position plane: the paper's Figures 3 and 4, and the workspace at one
// orientation as a background for other pictures (e.g. a planned path).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vam/validity/workspace.hpp"

namespace vam {

/// World (x, y) to SVG pixels, x to the right and y up the page.
struct SvgFrame {
    Box2 world;          ///< the region drawn
    double scale = 1.0;  ///< pixels per length unit
    Vec2 offset{0.0, 0.0};  ///< pixel position of the world's top-left corner (lo.x, hi.y)
    double width = 0.0, height = 0.0;  ///< the whole canvas, pixels

    Vec2 to_pixel(const Vec2& p) const {
        return Vec2(offset.x() + scale * (p.x() - world.lo.x()), offset.y() + scale * (world.hi.y() - p.y()));
    }
};

/// Shades of Figures 3 and 4 (and of workspace_map_at), darkest first.
struct MapPalette {
    std::string dark = "#3c3c3c";   ///< phi cannot sweep the range / unreachable
    std::string mid = "#8c8c8c";    ///< reachable, criterion fails somewhere
    std::string light = "#e4e4e4";  ///< good
    std::string circle = "#d62728"; ///< RDW circle
};

/// The unit the pictures' x and y axes are labelled in: the geometry's own length unit,
/// or metres (the ticks then in metres) when the geometry gives `length_unit_m`.
struct AxisUnit {
    std::string name = "geometry units";
    double scale = 1.0;  ///< displayed value per geometry length unit
};

/// Metres when the geometry's elastostatics or dynamics object gives length_unit_m
/// (the elastostatics one first, as the deflection model reads them); the geometry's
/// units otherwise.
AxisUnit axis_unit(const Geometry& geometry);

/// An SVG picture of the position plane: title, axes with ticks and units, a legend, and
/// layers drawn in the order they are added, clipped to the plot. In the title,
/// "κ_F⁻¹" is typeset with F as a subscript.
class SvgMap {
public:
    /// `plot_width_px`: width of the plot area; its height follows the world's aspect.
    SvgMap(const Box2& world, std::string title, double plot_width_px = 480.0);

    const SvgFrame& frame() const noexcept { return frame_; }
    /// The unit of the x and y axes (default: the geometry's units).
    void set_axis_unit(const AxisUnit& unit) { unit_ = unit; }
    const AxisUnit& axis_unit() const noexcept { return unit_; }

    /// The grid's cells filled with palette[shade[node]]; an empty colour is not drawn.
    /// One rectangle per run of equal shades along a row.
    void add_cells(const PositionGrid& grid, const std::vector<std::uint8_t>& shade,
                   const std::vector<std::string>& palette);
    void add_circle(const Vec2& centre, double radius, const std::string& stroke, double stroke_px = 2.0);
    /// A polyline; point labels placed later keep off it when they can.
    void add_polyline(const std::vector<Vec2>& points, const std::string& stroke, double stroke_px = 2.0);
    /// A dot with an optional text label beside it: above right of the dot, or at the
    /// first other side of it where the label overlaps no text placed before and
    /// crosses no polyline (the least overlap when every side does).
    void add_point(const Vec2& p, const std::string& fill, const std::string& label = "", double radius_px = 4.0);
    /// Text centred on `p` (world coordinates), kept clear by later point labels; with a
    /// `halo` colour, outlined in it so that it reads on any background.
    void add_text(const Vec2& p, const std::string& text, double font_px, const std::string& fill,
                  const std::string& halo = "");
    /// Raw SVG in pixel coordinates (use frame().to_pixel), clipped to the plot.
    void add_element(const std::string& svg);
    /// A legend entry: a swatch ("fill") or, with `line` set, a stroke sample. A label
    /// wider than the legend column is wrapped at spaces onto further lines.
    void add_legend(const std::string& colour, const std::string& label, bool line = false);
    /// A legend entry whose sample is a dot filled with `fill` (outlined in dark grey).
    void add_legend_dot(const std::string& fill, const std::string& label);

    /// The whole document.
    std::string str() const;

private:
    SvgFrame frame_;
    std::string title_;
    std::string layers_;
    enum class Sample { Swatch, Line, Dot };
    struct LegendEntry {
        std::string label, colour;
        Sample sample;
    };
    std::vector<LegendEntry> legend_;
    /// Pixel boxes (left, top, right, bottom) of the texts placed in the plot so far.
    std::vector<std::array<double, 4>> text_boxes_;
    /// Pixel segments (x0, y0, x1, y1) of the polylines, which labels keep off.
    std::vector<std::array<double, 4>> segments_;
    AxisUnit unit_;
};

/// Text metrics the pictures lay out with (and their tests check against): a character
/// is at most 0.6 em wide, a line spans 0.8 em above its baseline and 0.25 em below.
constexpr double kSvgCharWidthEm = 0.6;

/// Figures 3-4: the three shades of `map` for one criterion and mode choice, the RDW
/// circle, and a legend; `title` goes above the plot.
std::string dextrous_map_svg(const DextrousMap& map, WorkspaceCriterion criterion, ModeChoice choice,
                             const Disc& rdw, const std::string& title, const MapPalette& palette = {},
                             const AxisUnit& unit = {});

/// The workspace at orientation `phi` (radians) on a grid of `grid` nodes over
/// Mechanism::reachable_box(phi): light where the pose is valid (the evaluator's own
/// rule and thresholds) in at least one mode of `modes`, mid where it is reachable
/// but not, dark where it is not reachable; axes in axis_unit() of the geometry. Add a
/// path with add_polyline and call str().
SvgMap workspace_map_at(const ModeEvaluator& evaluator, double phi, ModeSet modes = ModeSet::all(),
                        int grid = 201, const std::string& title = "", const MapPalette& palette = {});

}  // namespace vam
