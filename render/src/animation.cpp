#include "vam/render/animation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/render/palette.hpp"
#include "vam/render/scene_svg.hpp"
#include "vam/render/torque_plot.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam {

namespace {

// Frames for the page: at most ~1500, always including the last sample.
nlohmann::json frames(const Mechanism& m, const vam::Trajectory& tr) {
    const std::size_t n = tr.samples.size();
    const std::size_t stride = std::max<std::size_t>(1, n / 1500);
    nlohmann::json f = nlohmann::json::array();
    auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    for (std::size_t k = 0; k < n; k = (k + stride < n || k == n - 1) ? k + stride : n - 1) {
        const auto& s = tr.samples[k];
        Posture q;
        if (!inverse_kinematics(m, s.pose, q)) continue;
        nlohmann::json row = {r4(s.t), s.mode.number(), r4(rad_to_deg(s.pose.phi))};
        for (int i = 0; i < 3; ++i) {
            row.push_back(r4(q.b[i].x()));
            row.push_back(r4(q.b[i].y()));
            row.push_back(r4(q.c[i].x()));
            row.push_back(r4(q.c[i].y()));
        }
        row.push_back(r4(s.pose.x));
        row.push_back(r4(s.pose.y));
        f.push_back(row);
        if (k == n - 1) break;
    }
    return f;
}

}  // namespace

std::string animation_html(const Mechanism& mechanism, const vam::Trajectory& trajectory, const Scene* scene) {
    const Box2 box = mechanism.reachable_box();
    const AxisUnit unit = axis_unit(mechanism.geometry());
    // The mode key: each mode's colour and driven joints; the one playing is marked.
    std::string key = "<div id=\"mode-key\">actuating modes: ";
    for (const ActuatingMode& m : all_actuating_modes()) {
        std::string joints = m.active_joints();
        for (const auto& [from, to] : {std::pair<std::string, std::string>{"alpha", "&alpha;"}, {"delta", "&delta;"}})
            for (auto at = joints.find(from); at != std::string::npos; at = joints.find(from, at + to.size()))
                joints.replace(at, from.size(), to);
        key += "<span class=\"mode\" data-mode=\"" + std::to_string(m.number()) + "\"><span class=\"swatch\" style=\"background:" +
               mode_colour(m) + "\"></span> " + std::to_string(m.number()) + " " + joints + "</span> ";
    }
    key += "</div>\n";
    // A short motion plays slowly at first: about four seconds on screen, 0.1x to 1x.
    const double speed = std::clamp(std::round(10.0 * trajectory.duration / 4.0) / 10.0, 0.1, 1.0);
    char speed_text[16];
    std::snprintf(speed_text, sizeof speed_text, "%.1f", speed);
    // docs/conventions.md section 7: the obstacles (numbered from 1 as in messages) and the links' width.
    nlohmann::json obstacles = nlohmann::json::array();
    if (scene) {
        for (const Obstacle& o : scene->obstacles) {
            // "platform": whether it blocks the platform (else the platform passes over it).
            const bool platform = o.on_layer(scene->layers.platform);
            if (o.shape == Obstacle::Shape::Circle) {
                obstacles.push_back({{"circle", {o.center.x(), o.center.y(), o.radius}}, {"platform", platform}});
            } else {
                nlohmann::json poly = nlohmann::json::array();
                for (const Vec2& v : o.polygon) poly.push_back({v.x(), v.y()});
                obstacles.push_back({{"polygon", poly}, {"platform", platform}});
            }
        }
    }
    nlohmann::json base = nlohmann::json::array();
    for (const auto& a : mechanism.geometry().base_points) base.push_back({a.x(), a.y()});
    // Where the mechanism rests on its way: switches (clutches change) and other stops.
    nlohmann::json marks = nlohmann::json::array();
    for (const auto& e : trajectory.switches)
        marks.push_back({{"t", e.t_start}, {"x", e.pose.x}, {"y", e.pose.y}, {"kind", "switch"},
                         {"label", "switch " + std::to_string(e.from.number()) + " to " + std::to_string(e.to.number())}});
    for (const auto& e : trajectory.stops)
        marks.push_back({{"t", e.t}, {"x", e.pose.x}, {"y", e.pose.y}, {"kind", "stop"},
                         {"label", std::string("stop (") + vam::to_string(e.reason) + ")"}});
    nlohmann::json data = {{"base", base},
                           {"marks", marks},
                           {"box", {box.lo.x(), box.lo.y(), box.hi.x(), box.hi.y()}},
                           {"duration", trajectory.duration},
                           {"hold", trajectory.switches.empty() ? 0.0
                                                                : trajectory.switches[0].t_end - trajectory.switches[0].t_start},
                           {"obstacles", obstacles},
                           {"obstacle_colours", {kObstacleColour, kLinkObstacleColour}},
                           {"link_width", scene ? 2.0 * scene->link_radius : 0.08},
                           {"frames", frames(mechanism, trajectory)},
                           // The colours of plan.svg and every picture: the platform and the driven
                           // joints take the active mode's.
                           {"mode_colours", std::vector<std::string>(kModeColours.begin(), kModeColours.end())},
                           {"unit", unit.name},
                           {"unit_scale", unit.scale}};
    // What the obstacles block, in the words and colours of the SVGs' legend.
    std::string obstacle_caption;
    if (scene) {
        for (const ObstacleLegendEntry& e : obstacle_legend(*scene))
            obstacle_caption += std::string(obstacle_caption.empty() ? "" : "<br>\n") +
                                "<span class=\"swatch\" style=\"background:" +
                                (e.blocks_platform ? kObstacleColour : kLinkObstacleColour) + "\"></span> " + e.text;
    }
    if (!obstacle_caption.empty()) obstacle_caption = "<p id=\"obstacles\">" + obstacle_caption + "</p>\n";
    std::ostringstream html;
    html << R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>vam trajectory</title>
<style>body{font-family:sans-serif;margin:12px}svg{border:1px solid #ccc;background:#fafafa}
.leg{stroke:#555;stroke-width:0.08;fill:none}.plat{fill:#9ecae1;fill-opacity:0.45;stroke:#08519c;stroke-width:0.06}
.base{fill:none;stroke:#999;stroke-width:0.05;stroke-dasharray:0.2 0.1}.joint{fill:#fff;stroke:#333;stroke-width:0.04}
.active{fill:#d62728;stroke:#7f0000;stroke-width:0.04}#info{margin:6px 0}
.trace{fill:none;stroke:#238b45;stroke-width:0.03}.switch{fill:#fd8d3c;stroke:#7f2704;stroke-width:0.02;fill-opacity:0.8}
.stop{fill:#6a3d9a;stroke:#3f007d;stroke-width:0.02;fill-opacity:0.8}
.swatch{display:inline-block;width:18px;height:12px;border:1px solid #333;vertical-align:middle}
#status{display:inline-block;width:72ch;white-space:nowrap;overflow:hidden;font-family:monospace;font-size:13px;vertical-align:middle}
#mode-key{margin:4px 0;font-size:13px}#mode-key .mode{margin-right:10px;padding:1px 3px;white-space:nowrap}
#mode-key .mode.on{outline:2px solid #000}.pmark{fill:#fff;stroke:#000;stroke-width:0.03}
.obstacle-number{fill:#1a1a1a;stroke:#fff;stroke-width:0.06;paint-order:stroke}.tick{fill:#333}</style></head>
<body><h3>3-RRR variable actuated mechanism: planned trajectory</h3>
<div id="info"><button id="play">pause</button> <input id="slider" type="range" min="0" max="1000" value="0" style="width:400px">
<label>speed <input id="speed" type="range" min="0.1" max="2" step="0.1" value=")html" << speed_text << R"html(" style="width:120px">
<output id="speed-value">)html" << speed_text << R"html(&times;</output></label><br>
<span id="status">loading</span></div>
)html" << key << R"html(<svg id="view" width="640" height="600"></svg>
)html" << (has_torque_plot(trajectory) ? "<div id=\"torques\">\n" + torque_plot_element(trajectory) +
                                                     "<p>Each actuator's torque over time against its limit (dashed); "
                                                     "shaded: the mode-switch holds. The black line follows the "
                                                     "playback.</p></div>\n"
                                                   : std::string()) << R"html(
<p>Filled joints are driven, in the actuating mode's colour (as in plan.svg; so is the platform): at A<sub>i</sub> when
leg i drives &alpha;<sub>i</sub>, at B<sub>i</sub> when it drives &delta;<sub>i</sub>.
Green: the path of P; the white dot marks P. Axes in )html" << (unit.name == "m" ? "metres" : "the geometry's units") << R"html(. The mechanism comes to rest only at the start, the goal, the orange squares (actuating-mode
switches) and the purple discs (other stops: <span id="stops">none</span>).</p>
)html" << obstacle_caption << R"html(<script>
const D = )html"
         << data.dump() << R"html(;
const NS = "http://www.w3.org/2000/svg";
const svg = document.getElementById("view");
// The view holds the base and every joint the trajectory visits.
const bx = D.base.map(p => p[0]), by = D.base.map(p => p[1]);
for (const f of D.frames) for (let i = 0; i < 3; i++) { bx.push(f[3 + 4 * i], f[5 + 4 * i]); by.push(f[4 + 4 * i], f[6 + 4 * i]); }
const pad = 0.6;
const x0 = Math.min(...bx) - pad, x1 = Math.max(...bx) + pad, y0 = Math.min(...by) - pad, y1 = Math.max(...by) + pad;
svg.setAttribute("viewBox", `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
const root = document.createElementNS(NS, "g");
root.setAttribute("transform", "scale(1,-1)");
svg.appendChild(root);
function el(tag, attrs) { const e = document.createElementNS(NS, tag); for (const k in attrs) e.setAttribute(k, attrs[k]); root.appendChild(e); return e; }
el("polygon", {class: "base", points: D.base.map(p => p.join(",")).join(" ")});
D.obstacles.forEach((o, k) => {
  const fill = o.platform ? D.obstacle_colours[0] : D.obstacle_colours[1];  // as in the SVGs
  if (o.circle) el("circle", {cx: o.circle[0], cy: o.circle[1], r: o.circle[2], fill: fill, "fill-opacity": 0.85});
  else el("polygon", {points: o.polygon.map(p => p.join(",")).join(" "), fill: fill, "fill-opacity": 0.85});
  // Numbered as in messages and in the caption; upright in the flipped view.
  const at = o.circle ? o.circle.slice(0, 2)
                      : [0, 1].map(i => o.polygon.reduce((s, p) => s + p[i], 0) / o.polygon.length);
  // Dark on a light halo, readable on either obstacle colour.
  el("text", {x: at[0], y: -at[1], transform: "scale(1,-1)", "font-size": 0.35, "text-anchor": "middle",
              "dominant-baseline": "middle", class: "obstacle-number"}).textContent = String(k + 1);
});
const legs = [0, 1, 2].map(() => el("polyline", {class: "leg", "stroke-width": D.link_width, "stroke-linecap": "round"}));
const plat = el("polygon", {class: "plat"});
const jA = D.base.map(p => el("circle", {cx: p[0], cy: p[1], r: 0.18, class: "joint"}));
const jB = [0, 1, 2].map(() => el("circle", {r: 0.15, class: "joint"}));
const jC = [0, 1, 2].map(() => el("circle", {r: 0.1, class: "joint"}));
// Drawn over the platform, which covers the path of P.
el("polyline", {class: "trace", points: D.frames.map(f => `${f[15]},${f[16]}`).join(" ")});
for (const m of D.marks) {
  const e = m.kind === "switch" ? el("rect", {class: "switch", x: m.x - 0.09, y: m.y - 0.09, width: 0.18, height: 0.18})
                                : el("circle", {class: "stop", cx: m.x, cy: m.y, r: 0.09});
  const title = document.createElementNS(NS, "title"); title.textContent = `${m.label} at t = ${m.t.toFixed(2)} s`; e.appendChild(title);
}
// The platform point P, over everything.
const pmark = el("circle", {class: "pmark", r: 0.09});
const plabel = el("text", {transform: "scale(1,-1)", "font-size": 0.3, "font-style": "italic"});
plabel.textContent = "P";
// Axes along the view's bottom and left edges: round ticks in the unit named below the view.
(function axes() {
  const s = D.unit_scale, span = Math.max(x1 - x0, y1 - y0), fs = span / 45;  // text about 1/45 of the view
  const raw = span * s / 8, p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map(m => m * p).find(m => m >= raw);
  const dec = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  const text = (cls, x, y, anchor, value) =>
    el("text", {class: cls, x: x, y: -y, transform: "scale(1,-1)", "text-anchor": anchor, "font-size": fs}).textContent = value;
  for (let v = Math.ceil(x0 * s / step) * step; v <= x1 * s; v += step) {
    el("line", {x1: v / s, y1: y0, x2: v / s, y2: y0 + 0.5 * fs, stroke: "#333", "stroke-width": 0.08 * fs});
    text("tick xtick", v / s, y0 + 0.7 * fs, "middle", v.toFixed(dec));
  }
  for (let v = Math.ceil(y0 * s / step) * step; v <= y1 * s; v += step) {
    el("line", {x1: x0, y1: v / s, x2: x0 + 0.5 * fs, y2: v / s, stroke: "#333", "stroke-width": 0.08 * fs});
    text("tick ytick", x0 + 0.7 * fs, v / s - 0.3 * fs, "start", v.toFixed(dec));
  }
  text("tick axis-label", x1 - 0.3 * fs, y0 + 1.9 * fs, "end", `x (${D.unit})`);
  text("tick axis-label", x0 + 0.7 * fs, y1 - 1.2 * fs, "start", `y (${D.unit})`);
})();
const keys = [...document.querySelectorAll("#mode-key .mode")];
const nstops = D.marks.filter(m => m.kind === "stop").length;
document.getElementById("stops").textContent = nstops ? String(nstops) : "none";
const DELTA = {1: [0,0,0], 2: [0,0,1], 3: [0,1,0], 4: [1,0,0], 5: [0,1,1], 6: [1,1,0], 7: [1,0,1], 8: [1,1,1]};
const status = document.getElementById("status"), slider = document.getElementById("slider");
// The torque plot's time cursor (when the geometry has a dynamics object).
const cursor = document.getElementById("torque-cursor"), tplot = cursor ? cursor.ownerSVGElement : null;
const cx0 = tplot ? Number(tplot.dataset.x0) : 0, pxps = tplot ? Number(tplot.dataset.pxPerS) : 0;
function show(k) {
  const f = D.frames[k], mode = f[1], delta = DELTA[mode];
  const C = [];
  for (let i = 0; i < 3; i++) {
    const b = [f[3 + 4 * i], f[4 + 4 * i]], c = [f[5 + 4 * i], f[6 + 4 * i]];
    C.push(c);
    legs[i].setAttribute("points", `${D.base[i].join(",")} ${b.join(",")} ${c.join(",")}`);
    jB[i].setAttribute("cx", b[0]); jB[i].setAttribute("cy", b[1]);
    jC[i].setAttribute("cx", c[0]); jC[i].setAttribute("cy", c[1]);
    jA[i].setAttribute("class", delta[i] ? "joint" : "active");
    jB[i].setAttribute("class", delta[i] ? "active" : "joint");
    jA[i].style.fill = delta[i] ? "" : D.mode_colours[mode - 1];
    jB[i].style.fill = delta[i] ? D.mode_colours[mode - 1] : "";
  }
  plat.style.fill = D.mode_colours[mode - 1];
  plat.style.stroke = D.mode_colours[mode - 1];
  plat.setAttribute("points", C.map(p => p.join(",")).join(" "));
  pmark.setAttribute("cx", f[15]); pmark.setAttribute("cy", f[16]);
  plabel.setAttribute("x", f[15] + 0.12); plabel.setAttribute("y", -(f[16] + 0.12));
  keys.forEach(e => e.classList.toggle("on", Number(e.dataset.mode) === mode));
  if (cursor) { const cx = cx0 + f[0] * pxps; cursor.setAttribute("x1", cx); cursor.setAttribute("x2", cx); }
  const at = D.marks.find(m => Math.abs(m.t - f[0]) < 0.02 || (m.kind === "switch" && f[0] >= m.t && f[0] <= m.t + D.hold));
  // Fixed width (the box does not grow or wrap), so the view never shifts while playing.
  status.textContent = `t = ${f[0].toFixed(2)} s of ${D.duration.toFixed(2)} s, mode ${mode}, \u03c6 = ${f[2].toFixed(1)}\u00b0` + (at ? `, at rest: ${at.label}` : "");
}
let playing = true, last = null, offset = 0;
const speed = document.getElementById("speed"), speedValue = document.getElementById("speed-value");
speed.oninput = () => { speedValue.textContent = `${Number(speed.value).toFixed(1)}\u00d7`; };
function frameAt(t) { let lo = 0, hi = D.frames.length - 1; while (lo < hi) { const m = (lo + hi + 1) >> 1; if (D.frames[m][0] <= t) lo = m; else hi = m - 1; } return lo; }
function tick(now) {
  if (playing) {
    // Time advances at the chosen speed (0.1x to 2x of real time).
    if (last !== null) offset = (offset + (now - last) / 1000 * Number(speed.value)) % Math.max(D.duration, 1e-3);
    last = now;
    slider.value = Math.round(1000 * offset / Math.max(D.duration, 1e-3));
    show(frameAt(offset));
  }
  requestAnimationFrame(tick);
}
document.getElementById("play").onclick = e => { playing = !playing; last = null; e.target.textContent = playing ? "pause" : "play"; };
slider.oninput = () => { playing = false; document.getElementById("play").textContent = "play"; offset = slider.value / 1000 * D.duration; show(frameAt(offset)); };
if (D.frames.length) { show(0); requestAnimationFrame(tick); } else status.textContent = "no frames";
</script></body></html>
)html";
    return html.str();
}

}  // namespace vam
