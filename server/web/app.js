// The page of `vam serve` (docs/serve.md): it draws what the API returns and computes no
// index itself. World coordinates are the base frame's; y points up on screen.
"use strict";

// Which joint each leg drives in modes 1-8 (the paper's Table 1).
const DRIVES = ["ααα", "ααδ", "αδα", "δαα", "αδδ", "δδα", "δαδ", "δδδ"];
const COLOURS = ["#ffffff", "#fde0dd", "#fcc5c0", "#fa9fb5", "#c9e7c2", "#a1d99b", "#74c476", "#31a354", "#006d2c"];
// The colours of plan.svg and every picture of the vam program (render/include/vam/render/palette.hpp).
const MODE_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#e377c2", "#17becf", "#bcbd22"];

const state = {
  geometry: null, scene: null, box: null, p: [5, 2.9], phi: 10,
  start: null, goal: null, plan: null, samples: null, series: null,
  t: 0, playing: false, selected: -1, drag: null, edited: false,
};
const $ = (id) => document.getElementById(id);
const svg = $("scene");
const NS = "http://www.w3.org/2000/svg";

function status(text, error) {
  $("status").textContent = text;
  $("status").className = error ? "error" : "";
}

async function api(path, body) {
  const r = await fetch(path, body === undefined ? {} :
    { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  const doc = await r.json();
  if (!r.ok) throw new Error(doc.error || r.statusText);
  return doc;
}

// World <-> screen: the base's reachable box fills the picture, square cells.
function scale() {
  const [w, h] = [svg.width.baseVal.value, svg.height.baseVal.value];
  const b = state.box;
  const k = Math.min(w / (b.x1 - b.x0), h / (b.y1 - b.y0));
  return { k, w, h };
}
function toScreen([x, y]) {
  const { k } = scale();
  return [(x - state.box.x0) * k, (state.box.y1 - y) * k];
}
function toWorld(px, py) {
  const { k } = scale();
  return [state.box.x0 + px / k, state.box.y1 - py / k];
}
function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [a, v] of Object.entries(attrs)) e.setAttribute(a, v);
  if (parent) parent.appendChild(e);
  return e;
}
const round = (v, d = 3) => Number(v.toFixed(d));

// The mechanism at a pose from the posture the server computed (b, c per leg).
function drawMechanism(posture, p) {
  const g = $("mechanism");
  g.replaceChildren();
  const { k } = scale();
  const a = state.geometry.base_points;
  el("polygon", { class: "base", points: a.map((q) => toScreen(q).join(",")).join(" ") }, g);
  if (!posture) return;
  const width = Math.max(2, 2 * (state.scene.link_radius || 0.1) * k);
  for (let i = 0; i < 3; i++) {
    const [ax, ay] = toScreen(a[i]), [bx, by] = toScreen(posture.b[i]), [cx, cy] = toScreen(posture.c[i]);
    el("path", { class: "link", d: `M${ax},${ay}L${bx},${by}L${cx},${cy}`, fill: "none", "stroke-width": width }, g);
    el("circle", { cx: ax, cy: ay, r: 4, fill: "#345" }, g);
  }
  el("polygon", { class: "platform", points: posture.c.map((q) => toScreen(q).join(",")).join(" ") }, g);
  const [px, py] = toScreen(p);
  el("circle", { id: "handle", class: "handle", cx: px, cy: py, r: 6 }, g);
}

function drawObstacles() {
  const g = $("obstacles");
  g.replaceChildren();
  const { k } = scale();
  state.scene.obstacles.forEach((o, i) => {
    const cls = "obstacle" + (i === state.selected ? " selected" : "");
    let e;
    if (o.circle) {
      const [cx, cy] = toScreen(o.circle.center);
      e = el("circle", { class: cls, cx, cy, r: o.circle.radius * k }, g);
    } else {
      e = el("polygon", { class: cls, points: o.polygon.map((q) => toScreen(q).join(",")).join(" ") }, g);
    }
    e.dataset.index = i;
  });
  $("delete-obstacle").disabled = state.selected < 0;
}

function drawMarkers() {
  const g = $("markers");
  g.replaceChildren();
  for (const [pose, colour, label] of [[state.start, "#06c", "S"], [state.goal, "#c60", "G"]]) {
    if (!pose) continue;
    const [x, y] = toScreen(pose);
    el("circle", { cx: x, cy: y, r: 7, fill: "none", stroke: colour, "stroke-width": 3 }, g);
    el("text", { x: x + 8, y: y - 8, fill: colour }, g).textContent = label;
  }
}

// The table of the eight modes at the current pose (POST /api/indices, mode 0).
function fillTable(doc) {
  const rows = [];
  for (let n = 0; n < 8; n++) {
    const valid = doc.valid[0][n];
    const q = doc.alpha_deg[0] ? [0, 1, 2].map((i) =>
      (DRIVES[n][i] === "α" ? doc.alpha_deg[0][i] : doc.delta_deg[0][i]).toFixed(1)).join(", ") : "–";
    rows.push(`<tr class="${valid ? "valid" : ""}"><td>${n + 1}</td><td>${DRIVES[n]}</td>` +
      `<td>${doc.inv_kappa[0][n].toFixed(4)}</td><td>${doc.psi_deg[0][n].toFixed(2)}</td>` +
      `<td>${valid ? "yes" : "no"}</td><td>${q}</td></tr>`);
  }
  $("modes").tBodies[0].innerHTML = rows.join("");
  $("joints").textContent = doc.reachable[0] ? "" : "unreachable pose";
}

// The edited scene goes with every indices, map and plan request once it differs from
// the served one (the server then evaluates in it).
const withScene = (body) => (state.edited ? { ...body, scene: state.scene } : body);
function sceneChanged() {
  state.edited = true;
  drawObstacles();
  updatePose(state.p, state.phi);
  updateMap();
}

// One indices request in flight; the latest pose waits for it (smooth dragging).
let pending = null, busy = false;
async function updatePose(p, phi) {
  pending = [p, phi];
  if (busy) return;
  busy = true;
  while (pending) {
    const [q, f] = pending;
    pending = null;
    try {
      const doc = await api("/api/indices", withScene({ poses: [[q[0], q[1], f]], mode: 0 }));
      drawMechanism(doc.posture[0], q);
      fillTable(doc);
      $("p-value").textContent = `(${round(q[0])}, ${round(q[1])})`;
    } catch (e) { status(e.message, true); }
  }
  busy = false;
}

// The valid-mode map at the current phi, drawn through a canvas into the SVG.
let mapTimer = 0;
function updateMap() {
  clearTimeout(mapTimer);
  mapTimer = setTimeout(async () => {
    try {
      const m = state.edited ? await api("/api/map", withScene({ phi_deg: state.phi, grid: 120 }))
        : await api(`/api/map?phi_deg=${state.phi}&grid=120`);
      const c = document.createElement("canvas");
      c.width = m.x.length; c.height = m.y.length;
      const ctx = c.getContext("2d");
      m.valid_modes.forEach((row, j) => row.forEach((n, i) => {
        ctx.fillStyle = COLOURS[n];
        ctx.fillRect(i, m.y.length - 1 - j, 1, 1);
      }));
      const step = m.x[1] - m.x[0];
      const [x0, y1] = toScreen([m.x[0] - step / 2, m.y[m.y.length - 1] + step / 2]);
      const [x1, y0] = toScreen([m.x[m.x.length - 1] + step / 2, m.y[0] - step / 2]);
      Object.entries({ href: c.toDataURL(), x: x0, y: y1, width: x1 - x0, height: y0 - y1 })
        .forEach(([a, v]) => $("map").setAttribute(a, v));
      // What the browser test reads: the map's phi and its total of valid modes.
      $("map").dataset.phi = m.phi_deg;
      $("map").dataset.valid = m.valid_modes.flat().reduce((a, b) => a + b, 0);
    } catch (e) { status(e.message, true); }
  }, 60);
}

function setPhi(phi) {
  state.phi = Math.max(-60, Math.min(60, phi));
  $("phi").value = state.phi;
  $("phi-value").textContent = `${state.phi}°`;
  updatePose(state.p, state.phi);
  updateMap();
}

const poseText = (p) => `${round(p[0])}, ${round(p[1])}, ${state.phi}`;
function readPose(id) {
  const v = $(id).value.split(",").map(Number);
  if (v.length !== 3 || v.some((x) => !Number.isFinite(x))) throw new Error(`${id}: expected x, y, φ`);
  return v;
}

function pointer(ev) {
  const r = svg.getBoundingClientRect();
  return toWorld(ev.clientX - r.left, ev.clientY - r.top);
}
svg.addEventListener("pointerdown", (ev) => {
  const w = pointer(ev);
  const tool = document.querySelector("input[name=tool]:checked").value;
  const target = ev.target.dataset && ev.target.dataset.index;
  if (target !== undefined) {
    state.selected = Number(target);
    const o = state.scene.obstacles[state.selected];
    state.drag = { kind: "obstacle", last: w, o };
    drawObstacles();
  } else if (tool === "start" || tool === "goal") {
    state[tool] = [w[0], w[1], state.phi];
    $(tool).value = poseText(w);
    drawMarkers();
  } else if (tool === "obstacle") {
    state.scene.obstacles.push({ circle: { center: [round(w[0]), round(w[1])], radius: 0.4 } });
    state.selected = state.scene.obstacles.length - 1;
    sceneChanged();
  } else {
    state.drag = { kind: "p" };
    state.p = w;
    updatePose(state.p, state.phi);
  }
  svg.setPointerCapture(ev.pointerId);
});
svg.addEventListener("pointermove", (ev) => {
  if (!state.drag) return;
  const w = pointer(ev);
  if (state.drag.kind === "p") {
    state.p = w;
    updatePose(state.p, state.phi);
  } else {
    const [dx, dy] = [w[0] - state.drag.last[0], w[1] - state.drag.last[1]];
    const o = state.drag.o;
    if (o.circle) o.circle.center = [o.circle.center[0] + dx, o.circle.center[1] + dy];
    else o.polygon = o.polygon.map(([x, y]) => [x + dx, y + dy]);
    state.drag.last = w;
    state.drag.moved = true;
    drawObstacles();
  }
});
svg.addEventListener("pointerup", () => {
  if (state.drag && state.drag.kind === "obstacle" && state.drag.moved) sceneChanged();
  state.drag = null;
});
svg.addEventListener("wheel", (ev) => { ev.preventDefault(); setPhi(state.phi + (ev.deltaY < 0 ? 1 : -1)); });
$("phi").addEventListener("input", () => setPhi(Number($("phi").value)));
$("delete-obstacle").addEventListener("click", () => {
  state.scene.obstacles.splice(state.selected, 1);
  state.selected = -1;
  sceneChanged();
});
$("download-scene").addEventListener("click", () => {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([JSON.stringify(state.scene, null, 2)], { type: "application/json" }));
  a.download = "scene.json";
  a.click();
});

// Plan, then the indices along the trajectory in the mode of each sample, for the plots.
$("plan").addEventListener("click", async () => {
  try {
    status("planning…");
    const body = withScene({ start: readPose("start"), goal: readPose("goal"), time: Number($("plan-time").value),
      switch_cost: Number($("switch-cost").value) });
    const doc = await api("/api/plan", body);
    state.plan = doc;
    if (doc.status !== "solved") { $("plan-result").textContent = "no path within the budget"; status(""); return; }
    const s = doc.trajectory.samples;
    const idx = await api("/api/indices", withScene({ poses: s.t.map((_, i) => [s.x[i], s.y[i], s.phi_deg[i]]), mode: 0 }));
    state.samples = s;
    state.limits = doc.trajectory.limits;
    state.series = { kappa: s.mode.map((m, i) => idx.inv_kappa[i][m - 1]), psi: s.mode.map((m, i) => idx.psi_deg[i][m - 1]) };
    $("plan-result").innerHTML = `cost <b>${doc.cost.toFixed(3)}</b>, length ${doc.length.toFixed(3)}, ` +
      `<b>${doc.switches}</b> switch(es); modes ${doc.waypoints.map((w) => w.mode).filter((m, i, a) => m !== a[i - 1]).join(" → ")}; ` +
      `duration ${doc.trajectory.duration_s.toFixed(2)} s`;
    drawPath(doc.waypoints);
    $("time").max = doc.trajectory.duration_s;
    $("time").disabled = $("play").disabled = false;
    drawPlots();
    seek(0);
    status("");
  } catch (e) {
    status(e.message, true);
    $("plan-result").textContent = "";
  } finally {
    document.body.dataset.plans = Number(document.body.dataset.plans || 0) + 1;  // answered plans
  }
});

function drawPath(waypoints) {
  const g = $("path");
  g.replaceChildren();
  for (let i = 1; i < waypoints.length; i++) {
    const [a, b] = [waypoints[i - 1], waypoints[i]];
    const [x0, y0] = toScreen([a.x, a.y]), [x1, y1] = toScreen([b.x, b.y]);
    if (a.mode !== b.mode) el("rect", { x: x1 - 5, y: y1 - 5, width: 10, height: 10, fill: "#000" }, g);
    else el("line", { x1: x0, y1: y0, x2: x1, y2: y1, stroke: MODE_COLOURS[b.mode - 1], "stroke-width": 3 }, g);
  }
}

// A small plot over time of one or more series, with a dashed threshold when given.
function plot(id, series, lo, hi, limits, label) {
  const g = $(id);
  g.replaceChildren();
  const [w, h] = [g.width.baseVal.value, g.height.baseVal.value];
  const t = state.samples.t, T = t[t.length - 1] || 1;
  const X = (v) => 4 + (w - 8) * v / T, Y = (v) => h - 14 - (h - 20) * (v - lo) / (hi - lo || 1);
  series.forEach((values, k) => el("polyline", { points: values.map((v, i) => `${X(t[i])},${Y(v)}`).join(" "),
    fill: "none", stroke: ["#236", "#c60", "#393"][k] }, g));
  for (const limit of limits) {
    el("line", { class: "limit", x1: 0, x2: w, y1: Y(limit), y2: Y(limit), stroke: "#c00", "stroke-dasharray": "3 3" }, g);
  }
  el("text", { x: 4, y: h - 2, "font-size": 11 }, g).textContent = label;
  el("line", { id: id + "-cursor", x1: X(state.t), x2: X(state.t), y1: 0, y2: h, stroke: "#888" }, g);
}
// Three series of a per-sample triple, the range taking in the limits +-L.
function triple(rows) { return [0, 1, 2].map((j) => rows.map((v) => v[j])); }
function span(series, limit) {
  const all = series.flat().concat(limit === null || limit === undefined ? [] : [-limit, limit]);
  return [Math.min(...all), Math.max(...all)];
}
function drawPlots() {
  plot("plot-kappa", [state.series.kappa], 0, 1, [0.15], "κF⁻¹ over t (threshold dashed)");
  plot("plot-psi", [state.series.psi], 0, 90, [75], "ψ (°) over t (threshold dashed)");
  const qd = triple(state.samples.qd_deg_s), vmax = state.limits.max_velocity_deg_s;
  plot("plot-speeds", qd, ...span(qd, vmax), [-vmax, vmax], "actuated joint speeds q̇1, q̇2, q̇3 (°/s), limits dashed");
  const box = $("plot-torques");
  if (state.samples.torque) {
    // Scaled to the torques; the limits are drawn when they fall in that range.
    const tau = triple(state.samples.torque), tmax = state.limits.max_torque;
    const [lo, hi] = span(tau, null), pad = 0.1 * (hi - lo || 1);
    const limits = tmax ? [...new Set(tmax.flatMap((v) => [-v, v]))].filter((v) => v >= lo - pad && v <= hi + pad) : [];
    const limitText = !tmax ? "" : limits.length ? ", limits dashed"
      : `, limit ±${[...new Set(tmax)].join(", ")} N·m off the scale`;
    plot("plot-torques", tau, lo - pad, hi + pad, limits, "actuator torques τ1, τ2, τ3 (N·m)" + limitText);
    box.style.display = "";
    $("no-torques").textContent = "";
  } else {
    box.replaceChildren();
    box.style.display = "none";
    $("no-torques").textContent = "torques: the geometry has no dynamics object (docs/dynamics.md)";
  }
}

// The pose of the trajectory at time t: the sample at or before it.
function seek(t) {
  const s = state.samples;
  state.t = t;
  let i = 0;
  while (i + 1 < s.t.length && s.t[i + 1] <= t) i++;
  state.p = [s.x[i], s.y[i]];
  state.phi = s.phi_deg[i];
  $("phi").value = state.phi;
  $("phi-value").textContent = `${round(state.phi, 2)}°`;
  $("time").value = t;
  $("time-value").textContent = `${t.toFixed(2)} s, mode ${s.mode[i]}`;
  updatePose(state.p, state.phi);
  for (const id of ["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"]) {
    const c = $(id + "-cursor");
    if (!c) continue;
    const w = $(id).width.baseVal.value;
    const x = 4 + (w - 8) * t / (s.t[s.t.length - 1] || 1);
    c.setAttribute("x1", x); c.setAttribute("x2", x);
  }
}
let last = 0;
function frame(now) {
  if (!state.playing) return;
  const T = state.samples.t[state.samples.t.length - 1];
  const t = Math.min(T, state.t + (last ? (now - last) / 1000 : 0));
  last = now;
  seek(t);
  if (t >= T) { state.playing = false; $("play").textContent = "play"; return; }
  requestAnimationFrame(frame);
}
$("play").addEventListener("click", () => {
  state.playing = !state.playing;
  $("play").textContent = state.playing ? "pause" : "play";
  if (state.playing) {
    if (state.t >= state.samples.t[state.samples.t.length - 1]) state.t = 0;
    last = 0;
    requestAnimationFrame(frame);
  }
});
$("time").addEventListener("input", () => seek(Number($("time").value)));

async function init() {
  try {
    [state.geometry, state.scene] = await Promise.all([api("/api/geometry"), api("/api/scene")]);
    const a = state.geometry.base_points, pad = 1.5;
    state.box = { x0: Math.min(...a.map((q) => q[0])) - pad, x1: Math.max(...a.map((q) => q[0])) + pad,
      y0: Math.min(...a.map((q) => q[1])) - pad, y1: Math.max(...a.map((q) => q[1])) + pad };
    document.querySelectorAll(".swatch").forEach((s) => { s.style.background = COLOURS[s.dataset.n]; });
    drawObstacles();
    setPhi(state.phi);
    document.body.dataset.ready = "1";
  } catch (e) { status(e.message, true); }
}
init();
