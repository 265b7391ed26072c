#include "vam/render/torque_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "vam/elastostatics/compliance.hpp"
#include "vam/base/error.hpp"
#include "vam/render/deflection_plot.hpp"

namespace vam {
namespace {

// Page layout, in pixels: the plot area and the legend to its right.
constexpr double kWidth = 900, kHeight = 380;
constexpr double kLeft = 72, kRight = 590, kTop = 36, kBottom = 318;
// The deflection panel below the torques (on the same time axis), or in their place.
constexpr double kDeflectionTop = 400, kDeflectionBottom = 600, kHeightWithDeflection = 660;
constexpr const char* kLegColour[3] = {"#1f77b4", "#d62728", "#2ca02c"};

std::string fixed(double v, int decimals = 2) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s = buf;
    if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = decimals > 0 ? "0" : "0";
    return s;
}

// A limit as the user wrote it: up to 6 significant digits, no trailing zeros.
std::string short_num(double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// A round tick step (1, 2 or 5 times a power of ten) giving about `target` intervals over `span`.
double nice_step(double span, int target) {
    const double raw = span / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / p;
    return (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * p;
}

// Decimals that print every multiple of `step` exactly (step = d * 10^k, d in {1, 2, 5}).
int decimals_of(double step) { return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))); }

struct Axis {
    double lo = 0, hi = 1, step = 1;
    int decimals = 0;
};

// [lo, hi] widened to multiples of a round step.
Axis round_axis(double lo, double hi, int target) {
    if (!(hi > lo)) {
        const double pad = std::max(1.0, std::abs(lo)) * 0.5;
        lo -= pad;
        hi += pad;
    }
    Axis a;
    a.step = nice_step(hi - lo, target);
    a.lo = std::floor(lo / a.step + 1e-9) * a.step;
    a.hi = std::ceil(hi / a.step - 1e-9) * a.step;
    a.decimals = decimals_of(a.step);
    return a;
}

struct Frame {
    Axis t, tau;
    double x(double time) const { return kLeft + (time - t.lo) / (t.hi - t.lo) * (kRight - kLeft); }
    double y(double torque) const { return kBottom - (torque - tau.lo) / (tau.hi - tau.lo) * (kBottom - kTop); }
};

// Three significant digits, for peaks and margins (0.0612, 2.94, 118).
std::string sig3(double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

void torque_panel(std::ostringstream& o, const Trajectory& tr, Frame& f, bool cursor);
void deflection_panel(std::ostringstream& o, const Trajectory& tr, const DeflectionCurve& d, const Axis& time, double top,
                      double bottom);

std::string body(const Trajectory& tr, const DeflectionCurve* deflection, bool cursor) {
    const bool torques = has_torque_plot(tr);
    if (!torques && !(deflection && has_deflection_plot(tr)))
        throw_invalid("trajectory", tr.samples.empty() ? "has no samples to plot"
                                                       : "carries no inverse-dynamics torques (the geometry has no "
                                                         "dynamics object)");
    // The curves come from the finer evaluation when the trajectory has one.
    const std::vector<TrajectorySample>& points = tr.plot_points();
    Frame f;
    f.t = round_axis(0.0, std::max(tr.duration, points.back().t), 8);
    f.t.lo = 0.0;
    // With torques the deflection panel sits below them; without, in their place.
    const double d_top = torques ? kDeflectionTop : kTop, d_bottom = torques ? kDeflectionBottom : kBottom;
    const double height = !deflection ? kHeight : torques ? kHeightWithDeflection : kHeight;
    const std::string title = !deflection ? "Actuator torques over time"
                              : torques   ? "Actuator torques and deflection over time"
                                          : "Deflection over time";

    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fixed(kWidth, 0) << "\" height=\"" << fixed(height, 0)
      << "\" viewBox=\"0 0 " << fixed(kWidth, 0) << " " << fixed(height, 0) << "\" font-family=\"sans-serif\" font-size=\"12\""
      << " data-x0=\"" << fixed(f.x(0.0), 3) << "\" data-px-per-s=\"" << fixed((kRight - kLeft) / (f.t.hi - f.t.lo), 6)
      << "\">\n";
    o << "<title>" << title << "</title>\n";
    o << "<rect x=\"0\" y=\"0\" width=\"" << fixed(kWidth, 0) << "\" height=\"" << fixed(height, 0) << "\" fill=\"#ffffff\"/>\n";
    o << "<text x=\"" << fixed(kLeft, 0) << "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" << title << "</text>\n";
    // The cursor spans both panels when there are two.
    if (torques) torque_panel(o, tr, f, cursor && !deflection);
    if (deflection) {
        deflection_panel(o, tr, *deflection, f.t, d_top, d_bottom);
        if (cursor)
            o << "<line id=\"torque-cursor\" x1=\"" << fixed(f.x(0.0)) << "\" y1=\"" << fixed(kTop) << "\" x2=\""
              << fixed(f.x(0.0)) << "\" y2=\"" << fixed(d_bottom) << "\" stroke=\"#000\" stroke-width=\"1\"/>\n";
    }
    o << "</svg>\n";
    return o.str();
}

// The torques, their limits, the switch holds and their legend, in f's frame; the time
// cursor over them when `cursor`.
void torque_panel(std::ostringstream& o, const Trajectory& tr, Frame& f, bool cursor) {
    const std::vector<TrajectorySample>& points = tr.plot_points();
    // The axis is scaled to the data and zero (docs/dynamics.md, "Torque plots").
    double lo = 0.0, hi = 0.0;
    std::array<double, 3> peak{};
    for (const TrajectorySample& s : points)
        for (int i = 0; i < 3; ++i) {
            lo = std::min(lo, s.torque[i]);
            hi = std::max(hi, s.torque[i]);
            peak[i] = std::max(peak[i], std::abs(s.torque[i]));
        }
    const double data_lo = lo, data_hi = hi;
    // The limits: one set when the three are equal, one per leg otherwise. A side of a
    // limit is marked (and the axis widened to it) when it lies within three times the
    // data's extent on that side of zero; otherwise the legend says it is off the scale.
    bool same_limit = true;
    if (tr.max_torque)
        for (int i = 1; i < 3; ++i) same_limit = same_limit && (*tr.max_torque)[i] == (*tr.max_torque)[0];
    const int limit_count = tr.max_torque ? (same_limit ? 1 : 3) : 0;
    std::array<std::array<bool, 2>, 3> marked{};  // [limit][0: +L, 1: -L]
    for (int i = 0; i < limit_count; ++i) {
        const double l = (*tr.max_torque)[i];
        marked[i][0] = data_hi > 0.0 && l <= 3.0 * data_hi;
        marked[i][1] = data_lo < 0.0 && l <= 3.0 * -data_lo;
        if (marked[i][0]) hi = std::max(hi, l);
        if (marked[i][1]) lo = std::min(lo, -l);
    }
    const double pad = 0.04 * (hi - lo);
    f.tau = round_axis(lo - pad, hi + pad, 6);

    // Switch holds: the clutches change while the pose is still.
    for (const SwitchEvent& e : tr.switches) {
        const double x0 = f.x(e.t_start), x1 = f.x(e.t_end);
        o << "<g class=\"switch-hold\" data-t-start=\"" << fixed(e.t_start, 6) << "\" data-t-end=\"" << fixed(e.t_end, 6) << "\">"
          << "<title>switch " << e.from.number() << " to " << e.to.number() << ", t = " << fixed(e.t_start, 3) << " to "
          << fixed(e.t_end, 3) << " s</title>"
          << "<rect x=\"" << fixed(x0) << "\" y=\"" << fixed(kTop) << "\" width=\"" << fixed(std::max(x1 - x0, 1.0))
          << "\" height=\"" << fixed(kBottom - kTop) << "\" fill=\"#fd8d3c\" fill-opacity=\"0.25\"/>"
          << "<text x=\"" << fixed(0.5 * (x0 + x1)) << "\" y=\"" << fixed(kTop + 12) << "\" text-anchor=\"middle\" "
          << "font-size=\"10\" fill=\"#7f2704\">mode " << e.from.number() << "\u2192" << e.to.number() << "</text></g>\n";
    }

    // Grid and ticks: each tick a group translated to its position, with its value as text.
    o << "<g class=\"axes\" stroke=\"#000\" fill=\"none\">"
      << "<rect x=\"" << fixed(kLeft) << "\" y=\"" << fixed(kTop) << "\" width=\"" << fixed(kRight - kLeft) << "\" height=\""
      << fixed(kBottom - kTop) << "\"/></g>\n";
    const int nt = static_cast<int>(std::lround((f.t.hi - f.t.lo) / f.t.step));
    for (int k = 0; k <= nt; ++k) {
        const double v = f.t.lo + k * f.t.step;
        o << "<g class=\"xtick\" transform=\"translate(" << fixed(f.x(v)) << "," << fixed(kBottom) << ")\">"
          << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"5\" stroke=\"#000\"/>"
          << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"" << fixed(kTop - kBottom) << "\" stroke=\"#e0e0e0\"/>"
          << "<text x=\"0\" y=\"18\" text-anchor=\"middle\">" << fixed(v, f.t.decimals) << "</text></g>\n";
    }
    const int ny = static_cast<int>(std::lround((f.tau.hi - f.tau.lo) / f.tau.step));
    for (int k = 0; k <= ny; ++k) {
        const double v = f.tau.lo + k * f.tau.step;
        o << "<g class=\"ytick\" transform=\"translate(" << fixed(kLeft) << "," << fixed(f.y(v)) << ")\">"
          << "<line x1=\"-5\" y1=\"0\" x2=\"0\" y2=\"0\" stroke=\"#000\"/>"
          << "<line x1=\"0\" y1=\"0\" x2=\"" << fixed(kRight - kLeft) << "\" y2=\"0\" stroke=\"#e0e0e0\"/>"
          << "<text x=\"-8\" y=\"4\" text-anchor=\"end\">" << fixed(v, f.tau.decimals) << "</text></g>\n";
    }
    o << "<text class=\"xlabel\" x=\"" << fixed(0.5 * (kLeft + kRight)) << "\" y=\"" << fixed(kBottom + 38)
      << "\" text-anchor=\"middle\">time t (s)</text>\n";
    o << "<text class=\"ylabel\" transform=\"translate(18," << fixed(0.5 * (kTop + kBottom))
      << ") rotate(-90)\" text-anchor=\"middle\">actuator torque \u03c4 (N\u00b7m)</text>\n";

    // The marked sides of the limits, dashed.
    for (int i = 0; i < limit_count; ++i) {
        const double l = (*tr.max_torque)[i];
        const char* colour = same_limit ? "#444444" : kLegColour[i];
        for (int side = 0; side < 2; ++side) {
            if (!marked[i][side]) continue;
            const double v = side == 0 ? l : -l;
            o << "<line class=\"limit\" data-leg=\"" << (same_limit ? 0 : i + 1) << "\" x1=\"" << fixed(kLeft)
              << "\" y1=\"" << fixed(f.y(v)) << "\" x2=\"" << fixed(kRight) << "\" y2=\"" << fixed(f.y(v)) << "\" stroke=\""
              << colour << "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n";
        }
    }

    // One polyline per actuator through every plotted point.
    for (int i = 0; i < 3; ++i) {
        o << "<polyline class=\"torque\" data-leg=\"" << i + 1 << "\" fill=\"none\" stroke=\"" << kLegColour[i]
          << "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
        for (std::size_t k = 0; k < points.size(); ++k) {
            const TrajectorySample& s = points[k];
            o << (k ? " " : "") << fixed(f.x(s.t)) << "," << fixed(f.y(s.torque[i]));
        }
        o << "\"/>\n";
    }
    if (cursor)
        o << "<line id=\"torque-cursor\" x1=\"" << fixed(f.x(0.0)) << "\" y1=\"" << fixed(kTop) << "\" x2=\"" << fixed(f.x(0.0))
          << "\" y2=\"" << fixed(kBottom) << "\" stroke=\"#000\" stroke-width=\"1\"/>\n";

    // Legend: the three actuators with their peaks and margins, then the limits and the
    // switch holds.
    o << "<g class=\"legend\" transform=\"translate(" << fixed(kRight + 16) << "," << fixed(kTop + 6) << ")\">\n";
    double y = 0.0;
    for (int i = 0; i < 3; ++i, y += 34) {
        o << "<g class=\"legend-entry actuator\" data-leg=\"" << i + 1 << "\" data-peak=\"" << sig3(peak[i]) << "\"";
        if (tr.max_torque) o << " data-margin=\"" << sig3((*tr.max_torque)[i] - peak[i]) << "\"";
        o << " transform=\"translate(0," << fixed(y) << ")\">"
          << "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"" << kLegColour[i] << "\" stroke-width=\"2\"/>"
          << "<text x=\"28\" y=\"4\">\u03c4" << i + 1 << ", leg " << i + 1 << "</text>"
          << "<text class=\"peak\" x=\"28\" y=\"18\" font-size=\"11\">peak " << sig3(peak[i]) << " N\u00b7m";
        if (tr.max_torque) {
            const double l = (*tr.max_torque)[i];
            o << ", margin " << sig3(l - peak[i]) << " N\u00b7m (" << fixed(100.0 * (l - peak[i]) / l, 0) << " %)";
        }
        o << "</text></g>\n";
    }
    for (int i = 0; i < limit_count; ++i) {
        const bool any = marked[i][0] || marked[i][1];
        o << "<g class=\"legend-entry limit\" data-marked=\"" << (any ? "true" : "false") << "\" transform=\"translate(0,"
          << fixed(y) << ")\">";
        if (any)
            o << "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"" << (same_limit ? "#444444" : kLegColour[i])
              << "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>";
        o << "<text x=\"28\" y=\"4\">" << (same_limit ? std::string("limit") : "leg " + std::to_string(i + 1) + " limit")
          << " \u00b1" << short_num((*tr.max_torque)[i]) << " N\u00b7m</text>";
        if (!any) {
            // Where the limit lies: beyond the axis, the largest peak it bounds a share of it.
            double worst = 0.0;
            for (int k = 0; k < 3; ++k)
                if (same_limit || k == i) worst = std::max(worst, peak[k] / (*tr.max_torque)[i]);
            o << "<text class=\"off-scale\" x=\"28\" y=\"18\" font-size=\"11\">off the scale: peak "
              << fixed(100.0 * worst, worst < 0.1 ? 1 : 0) << " % of it</text>";
        }
        o << "</g>\n";
        y += any ? 20 : 34;
    }
    if (!tr.switches.empty())
        o << "<g class=\"legend-entry switches\" transform=\"translate(0," << fixed(y) << ")\">"
          << "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"#fd8d3c\" fill-opacity=\"0.25\"/>"
          << "<text x=\"28\" y=\"4\">mode switch (hold)</text></g>\n";
    o << "</g>\n";
}

// P's deflection |(dx, dy)| over the time axis `time`, between the heights top and bottom:
// the axis from zero to the data, the peak and the bound; the switch holds shaded.
void deflection_panel(std::ostringstream& o, const Trajectory& tr, const DeflectionCurve& d, const Axis& time, double top,
                      double bottom) {
    double hi = 0.0;
    bool unbounded = !std::isfinite(d.peak);
    for (const auto& p : d.points) {
        if (std::isfinite(p.second))
            hi = std::max(hi, p.second);
        else
            unbounded = true;
    }
    if (std::isfinite(d.peak)) hi = std::max(hi, d.peak);
    if (d.bound) hi = std::max(hi, *d.bound);
    Axis ax = hi > 0.0 ? round_axis(0.0, 1.04 * hi, 5) : round_axis(0.0, 1.0, 5);
    ax.lo = 0.0;
    const auto x = [&](double t) { return kLeft + (t - time.lo) / (time.hi - time.lo) * (kRight - kLeft); };
    const auto y = [&](double v) { return bottom - (v - ax.lo) / (ax.hi - ax.lo) * (bottom - top); };
    const std::string unit = d.unit == "mm" ? " mm" : " (geometry units)";
    char full[48];
    std::snprintf(full, sizeof full, "%.17g", d.peak);
    o << "<g class=\"deflection-panel\" data-unit=\"" << d.unit << "\" data-peak=\""
      << (std::isfinite(d.peak) ? std::string(full) : std::string("unbounded")) << "\">\n";
    for (const SwitchEvent& e : tr.switches) {
        const double x0 = x(e.t_start), x1 = x(e.t_end);
        o << "<g class=\"switch-hold\" data-t-start=\"" << fixed(e.t_start, 6) << "\" data-t-end=\"" << fixed(e.t_end, 6) << "\">"
          << "<title>switch " << e.from.number() << " to " << e.to.number() << "</title>"
          << "<rect x=\"" << fixed(x0) << "\" y=\"" << fixed(top) << "\" width=\"" << fixed(std::max(x1 - x0, 1.0))
          << "\" height=\"" << fixed(bottom - top) << "\" fill=\"#fd8d3c\" fill-opacity=\"0.25\"/>"
          << "<text x=\"" << fixed(0.5 * (x0 + x1)) << "\" y=\"" << fixed(top + 12) << "\" text-anchor=\"middle\" "
          << "font-size=\"10\" fill=\"#7f2704\">mode " << e.from.number() << "\u2192" << e.to.number() << "</text></g>\n";
    }
    o << "<g class=\"axes\" stroke=\"#000\" fill=\"none\"><rect x=\"" << fixed(kLeft) << "\" y=\"" << fixed(top)
      << "\" width=\"" << fixed(kRight - kLeft) << "\" height=\"" << fixed(bottom - top) << "\"/></g>\n";
    const int nt = static_cast<int>(std::lround((time.hi - time.lo) / time.step));
    for (int k = 0; k <= nt; ++k) {
        const double v = time.lo + k * time.step;
        o << "<g class=\"deflection-xtick\" transform=\"translate(" << fixed(x(v)) << "," << fixed(bottom) << ")\">"
          << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"5\" stroke=\"#000\"/>"
          << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"" << fixed(top - bottom) << "\" stroke=\"#e0e0e0\"/>"
          << "<text x=\"0\" y=\"18\" text-anchor=\"middle\">" << fixed(v, time.decimals) << "</text></g>\n";
    }
    const int ny = static_cast<int>(std::lround((ax.hi - ax.lo) / ax.step));
    for (int k = 0; k <= ny; ++k) {
        const double v = ax.lo + k * ax.step;
        o << "<g class=\"deflection-ytick\" transform=\"translate(" << fixed(kLeft) << "," << fixed(y(v)) << ")\">"
          << "<line x1=\"-5\" y1=\"0\" x2=\"0\" y2=\"0\" stroke=\"#000\"/>"
          << "<line x1=\"0\" y1=\"0\" x2=\"" << fixed(kRight - kLeft) << "\" y2=\"0\" stroke=\"#e0e0e0\"/>"
          << "<text x=\"-8\" y=\"4\" text-anchor=\"end\">" << fixed(v, ax.decimals) << "</text></g>\n";
    }
    o << "<text class=\"xlabel\" x=\"" << fixed(0.5 * (kLeft + kRight)) << "\" y=\"" << fixed(bottom + 38)
      << "\" text-anchor=\"middle\">time t (s)</text>\n";
    o << "<text class=\"ylabel\" transform=\"translate(18," << fixed(0.5 * (top + bottom))
      << ") rotate(-90)\" text-anchor=\"middle\">deflection |(\u03b4x, \u03b4y)|" << (d.unit == "mm" ? " (mm)" : " (geometry units)")
      << "</text>\n";
    if (d.bound)
        o << "<line class=\"deflection-bound\" data-value=\"" << short_num(*d.bound) << "\" x1=\"" << fixed(kLeft) << "\" y1=\""
          << fixed(y(*d.bound)) << "\" x2=\"" << fixed(kRight) << "\" y2=\"" << fixed(y(*d.bound))
          << "\" stroke=\"#444444\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n";
    // The curve, broken where C is unbounded.
    bool open = false;
    for (const auto& p : d.points) {
        if (!std::isfinite(p.second)) {
            if (open) o << "\"/>\n";
            open = false;
            continue;
        }
        if (!open)
            o << "<polyline class=\"deflection\" fill=\"none\" stroke=\"#6a3d9a\" stroke-width=\"1.5\" "
                 "stroke-linejoin=\"round\" points=\"";
        else
            o << " ";
        o << fixed(x(p.first)) << "," << fixed(y(p.second));
        open = true;
    }
    if (open) o << "\"/>\n";
    // Legend: the curve with the plan's peak, the bound, and where C is unbounded.
    o << "<g class=\"legend\" transform=\"translate(" << fixed(kRight + 16) << "," << fixed(top + 6) << ")\">\n"
      << "<g class=\"legend-entry deflection\"><line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"#6a3d9a\" "
         "stroke-width=\"2\"/><text x=\"28\" y=\"4\">|(\u03b4x, \u03b4y)| under the process wrench</text>"
      << "<text class=\"peak\" x=\"28\" y=\"18\" font-size=\"11\">peak "
      << (std::isfinite(d.peak) ? sig3(d.peak) + unit : std::string("unbounded (near a singularity)")) << "</text></g>\n";
    double ly = 34;
    if (d.bound) {
        o << "<g class=\"legend-entry deflection-bound\" transform=\"translate(0," << fixed(ly) << ")\">"
          << "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"#444444\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>"
          << "<text x=\"28\" y=\"4\">bound " << short_num(*d.bound) << unit << "</text>";
        if (std::isfinite(d.peak))
            o << "<text class=\"margin\" x=\"28\" y=\"18\" font-size=\"11\">margin " << sig3(*d.bound - d.peak) << unit << " ("
              << fixed(100.0 * (*d.bound - d.peak) / *d.bound, 0) << " %)</text>";
        o << "</g>\n";
        ly += 34;
    }
    if (unbounded)
        o << "<g class=\"legend-entry unbounded\" transform=\"translate(0," << fixed(ly) << ")\"><text x=\"0\" y=\"4\">"
          << "gaps: C unbounded (a singularity)</text></g>\n";
    if (!tr.switches.empty())
        o << "<g class=\"legend-entry switches\" transform=\"translate(0," << fixed(ly + (unbounded ? 20 : 0)) << ")\">"
          << "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"#fd8d3c\" fill-opacity=\"0.25\"/>"
          << "<text x=\"28\" y=\"4\">mode switch (hold)</text></g>\n";
    o << "</g>\n</g>\n";
}

}  // namespace

bool has_torque_plot(const Trajectory& trajectory) { return trajectory.dynamic_torques && !trajectory.samples.empty(); }

std::string torque_plot_svg(const Trajectory& trajectory) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + body(trajectory, nullptr, false);
}

std::string torque_plot_path(const std::string& svg_path) {
    const std::string ext = ".svg";
    if (svg_path.size() <= ext.size() || svg_path.compare(svg_path.size() - ext.size(), ext.size(), ext) != 0) return {};
    const std::string stem = svg_path.substr(0, svg_path.size() - ext.size());
    if (stem.back() == '/') return {};  // "dir/.svg": no stem to extend
    return stem + "-torques.svg";
}

std::string torque_plot_element(const Trajectory& trajectory) { return body(trajectory, nullptr, true); }

DeflectionUnit deflection_unit(const Mechanism& mechanism) {
    const Geometry& g = mechanism.geometry();
    if (!g.elastostatics) throw_invalid("geometry.elastostatics", "is needed to show the deflection (docs/elastostatics.md)");
    // mm when the geometry says how long its unit is, else its own units.
    if (!g.elastostatics->length_unit_m && !g.dynamics) return {"geometry units", 1.0};
    return {"mm", 1e3 * ElastostaticModel(mechanism).length_unit()};
}

DeflectionCurve deflection_curve(const Mechanism& mechanism, const Trajectory& trajectory, const Eigen::Vector3d& wrench,
                                 double peak, std::optional<double> bound) {
    const DeflectionUnit unit = deflection_unit(mechanism);
    const ElastostaticModel model(mechanism);
    ElastostaticData data;
    DeflectionCurve c;
    c.unit = unit.name;
    c.per_geometry_unit = unit.per_geometry_unit;
    const double per_metre = c.per_geometry_unit / model.length_unit();
    const double inf = std::numeric_limits<double>::infinity();
    for (const TrajectorySample& s : trajectory.plot_points()) {
        const ModeDeflection d = deflection(model, data, s.pose, s.mode, wrench);
        c.points.emplace_back(s.t, d.bounded() ? d.translation() * per_metre : inf);
    }
    c.peak = std::isfinite(peak) ? peak * c.per_geometry_unit : inf;
    if (bound) c.bound = *bound * c.per_geometry_unit;
    return c;
}

bool has_deflection_plot(const Trajectory& trajectory) { return !trajectory.samples.empty(); }

std::string torque_plot_svg(const Trajectory& trajectory, const DeflectionCurve& deflection) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + body(trajectory, &deflection, false);
}

std::string torque_plot_element(const Trajectory& trajectory, const DeflectionCurve& deflection) {
    return body(trajectory, &deflection, true);
}

}  // namespace vam
