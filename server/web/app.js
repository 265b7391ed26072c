// The page of `vam serve` (docs/serve.md): it draws what the API returns and computes no
// index itself. World coordinates are the base frame's; y points up on screen.
"use strict";

// Which joint each leg drives in modes 1-8 (the paper's Table 1).
const DRIVES = ["ααα", "ααδ", "αδα", "δαα", "αδδ", "δδα", "δαδ", "δδδ"];
const COLOURS = ["#ffffff", "#fde0dd", "#fcc5c0", "#fa9fb5", "#c9e7c2", "#a1d99b", "#74c476", "#31a354", "#006d2c"];
// The colours of plan.svg and every picture of the vam program (render/include/vam/render/palette.hpp).
const MODE_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#e377c2", "#17becf", "#bcbd22"];
const NEUTRAL = "#bbbbbb";  // the platform when no mode is shown

const state = {
  geometry: null, scene: null, served: null, options: [], box: null, p: [5, 2.9], phi: 10,
  start: null, goal: null, plan: null, samples: null, series: null, mode: 1, sampleMode: 0,
  t: 0, playing: false, selected: -1, drag: null, edited: false, draft: null, indices: null,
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

// The view: a box that holds every posture the mechanism can take. Each elbow B_i lies
// within l1 of A_i; each platform point C_i within l1 + l2 of A_i, and within |c_i| of
// P, which lies within l1 + l2 + |c_j| of every A_j. Boxes of those discs, intersected,
// then widened by the links' and the platform's width.
function mechanismBox(geometry, scene) {
  const a = geometry.base_points, l1 = geometry.proximal_lengths, l2 = geometry.distal_lengths;
  const r = geometry.platform_points.map(([x, y]) => Math.hypot(x, y));
  const around = ([x, y], d) => ({ x0: x - d, x1: x + d, y0: y - d, y1: y + d });
  const meet = (u, v) => ({ x0: Math.max(u.x0, v.x0), x1: Math.min(u.x1, v.x1), y0: Math.max(u.y0, v.y0), y1: Math.min(u.y1, v.y1) });
  const join = (u, v) => ({ x0: Math.min(u.x0, v.x0), x1: Math.max(u.x1, v.x1), y0: Math.min(u.y0, v.y0), y1: Math.max(u.y1, v.y1) });
  const widen = (u, d) => ({ x0: u.x0 - d, x1: u.x1 + d, y0: u.y0 - d, y1: u.y1 + d });
  let pBox = around(a[0], l1[0] + l2[0] + r[0]);
  for (let j = 1; j < 3; j++) pBox = meet(pBox, around(a[j], l1[j] + l2[j] + r[j]));
  let box = around(a[0], 0);
  for (let i = 0; i < 3; i++) {
    const c = meet(around(a[i], l1[i] + l2[i]), widen(pBox, r[i]));
    box = join(join(box, around(a[i], l1[i])), c);
    pBox = meet(pBox, widen(c, r[i]));
  }
  box = join(box, pBox);
  const margin = 0.1 + Math.max(scene.link_radius || 0, scene.platform_radius || 0);
  return widen(box, margin);
}

// World <-> screen: the mechanism's box fills the picture, square cells.
function scale() {
  const [w, h] = [svg.width.baseVal.value, svg.height.baseVal.value];
  const b = state.box;
  const k = Math.min(w / (b.x1 - b.x0), h / (b.y1 - b.y0));
  // Centred in the picture.
  return { k, w, h, ox: (w - k * (b.x1 - b.x0)) / 2, oy: (h - k * (b.y1 - b.y0)) / 2 };
}
function toScreen([x, y]) {
  const { k, ox, oy } = scale();
  return [ox + (x - state.box.x0) * k, oy + (state.box.y1 - y) * k];
}
function toWorld(px, py) {
  const { k, ox, oy } = scale();
  return [state.box.x0 + (px - ox) / k, state.box.y1 - (py - oy) / k];
}
function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [a, v] of Object.entries(attrs)) e.setAttribute(a, v);
  if (parent) parent.appendChild(e);
  return e;
}
const round = (v, d = 3) => Number(v.toFixed(d));
const parallelogram = () => state.geometry.drive === "parallelogram";

// The mode the picture shows: the trajectory's at the player's time, else the row picked
// in the table.
const shownMode = () => state.sampleMode || state.mode;

// The mechanism at a pose from the posture the server computed (b, c per leg), the
// platform in the shown mode's colour, the driven joints ringed.
function drawMechanism(posture, p, phi) {
  const g = $("mechanism");
  g.replaceChildren();
  const { k } = scale();
  const a = state.geometry.base_points;
  el("polygon", { class: "base", points: a.map((q) => toScreen(q).join(",")).join(" ") }, g);
  g.dataset.pose = `${p[0]},${p[1]},${phi}`;
  if (!posture) { drawHandle(p); return; }
  const mode = shownMode();
  const width = Math.max(2, 2 * (state.scene.link_radius || 0.1) * k);
  el("polygon", { class: "platform", fill: mode ? MODE_COLOURS[mode - 1] : NEUTRAL,
    points: posture.c.map((q) => toScreen(q).join(",")).join(" ") }, g);
  for (let i = 0; i < 3; i++) {
    const [ax, ay] = toScreen(a[i]), [bx, by] = toScreen(posture.b[i]), [cx, cy] = toScreen(posture.c[i]);
    el("path", { class: "link", d: `M${ax},${ay}L${bx},${by}L${cx},${cy}`, fill: "none", "stroke-width": width }, g);
    el("circle", { cx: ax, cy: ay, r: 4, fill: "#345" }, g);
    el("circle", { cx: bx, cy: by, r: 3, fill: "#345" }, g);
    // The driven joint of leg i in the shown mode: A_i (alpha) or B_i (delta; under the
    // parallelogram drive the direction theta of B_iC_i, turned from the base).
    const delta = DRIVES[mode - 1][i] === "δ";
    const [jx, jy] = delta ? [bx, by] : [ax, ay];
    el("circle", { class: "driven", cx: jx, cy: jy, r: 7, "data-leg": i + 1, "data-joint": delta ? "B" : "A" }, g);
  }
  drawHandle(p);
}
function drawHandle(p) {
  const g = $("markers").querySelector("#handle-layer") || el("g", { id: "handle-layer" }, $("markers"));
  g.replaceChildren();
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
  $("reset-scene").disabled = !state.edited;
  const roadmap = state.served && state.served.roadmap && state.edited;
  $("scene-note").textContent = roadmap ? "this server plans on a roadmap of its own scene: reset the scene to plan" : "";
  $("plan").disabled = !!roadmap;
}

function drawDraft() {
  const g = $("draft");
  g.replaceChildren();
  if (!state.draft || !state.draft.length) return;
  const pts = state.draft.map((q) => toScreen(q).join(",")).join(" ");
  el("polyline", { points: pts, fill: "none", stroke: "#d00", "stroke-dasharray": "4 2" }, g);
  for (const q of state.draft) { const [x, y] = toScreen(q); el("circle", { cx: x, cy: y, r: 3, fill: "#d00" }, g); }
}

// Start and goal: a ring at P and a tick along the platform's orientation φ.
function drawMarkers() {
  const g = $("markers");
  for (const e of [...g.children]) if (e.id !== "handle-layer") e.remove();
  for (const [key, colour, label] of [["start", "#06c", "S"], ["goal", "#c60", "G"]]) {
    const pose = state[key];
    if (!pose) continue;
    const [x, y] = toScreen(pose);
    const f = pose[2] * Math.PI / 180;
    const m = el("g", { class: "marker", "data-kind": key }, g);
    el("circle", { cx: x, cy: y, r: 7, fill: "none", stroke: colour, "stroke-width": 3 }, m);
    el("line", { x1: x, y1: y, x2: x + 14 * Math.cos(f), y2: y - 14 * Math.sin(f), stroke: colour, "stroke-width": 2 }, m);
    el("text", { x: x + 8, y: y - 8, fill: colour, "font-weight": "bold" }, m).textContent = label;
  }
  const h = g.querySelector("#handle-layer");
  if (h) g.appendChild(h);  // the handle stays on top
}

function drawLegend() {
  const parts = ["valid modes at φ:"];
  for (let n = 0; n <= 8; n++) parts.push(`<span class="swatch" data-n="${n}" style="background:${COLOURS[n]};color:${n > 6 ? "#fff" : "#000"}">${n}</span>`);
  parts.push(`<span class="key">path, platform: mode</span>`);
  for (let m = 1; m <= 8; m++) parts.push(`<span class="swatch mode" data-mode="${m}" style="background:${MODE_COLOURS[m - 1]};color:#fff">${m}</span>`);
  parts.push(`<span class="key">■ switch · ○ driven joint · S start, G goal</span>`);
  $("legend").innerHTML = parts.join("");
}

// Why a mode is not valid at the pose, from the fields the indices answer carries and
// the thresholds the server serves (GET /api/options); the first reasons first.
function reasons(doc, i, n) {
  if (!doc.reachable[i]) return ["unreachable"];
  const out = [];
  if (doc.collision_free && !doc.collision_free[i]) out.push("collides");
  if (doc.within_limits && !doc.within_limits[i]) out.push("outside the joint limits");
  const s = state.served;
  const k = doc.inv_kappa[i][n], psi = doc.psi_deg[i][n];
  if (!(k > s.min_inv_kappa)) out.push(`κ < ${s.min_inv_kappa}`);
  if (!(psi < s.max_psi_deg)) out.push(`ψ > ${s.max_psi_deg}°`);
  if (!out.length) out.push(s.torque_limit ? "static torque over the limit" : "not valid");
  return out;
}

// The joints mode n drives, as the drives column names them: alpha_i, delta_i, or under
// the parallelogram drive the motor angle theta_i (the direction of B_iC_i, which the
// server's delta_deg then holds).
const drives = (n) => (parallelogram() ? DRIVES[n].replace(/δ/g, "θ") : DRIVES[n]);
function actuated(doc, i, n) {
  if (!doc.alpha_deg[i]) return "–";
  return [0, 1, 2].map((j) => (DRIVES[n][j] === "α" ? doc.alpha_deg[i][j] : doc.delta_deg[i][j]).toFixed(1)).join(", ");
}

// The table of the eight modes at the current pose (POST /api/indices, mode 0).
function fillTable(doc) {
  state.indices = doc;
  const rows = [];
  for (let n = 0; n < 8; n++) {
    const valid = doc.valid[0][n];
    const why = valid ? [] : reasons(doc, 0, n);
    const cls = [valid ? "valid" : "", n + 1 === shownMode() ? "shown" : ""].join(" ");
    rows.push(`<tr class="${cls}" data-mode="${n + 1}" style="--mode-colour:${MODE_COLOURS[n]}"><td>${n + 1}</td><td>${drives(n)}</td>` +
      `<td>${doc.inv_kappa[0][n].toFixed(4)}</td><td>${doc.psi_deg[0][n].toFixed(2)}</td>` +
      `<td class="reason" title="${why.join("; ")}">${valid ? "yes" : "no: " + why.join(", ")}</td><td>${actuated(doc, 0, n)}</td>` +
      (elastic() ? deflectionCell(doc, n) : "") + "</tr>");
  }
  $("modes").tBodies[0].innerHTML = rows.join("");
  $("joints").textContent = doc.reachable[0] ? "" : "unreachable pose";
  if ($("reading-q1").value === "" && doc.reachable[0]) { $("reading-mode").value = shownMode(); fillReadings(); }
  if (state.solutions) drawSolutions();  // the current one's mark follows P
}
// The deflection column (docs/elastostatics.md), when the served geometry has an
// elastostatics object: |(dx, dy)| of P under the typed process wrench, as the server
// answers it (POST /api/indices, "deflection"), in mm when the geometry says how long its
// length unit is (length_unit_m of elastostatics, else of dynamics), else in its units.
const elastic = () => !!state.geometry.elastostatics;
function lengthUnitM() {
  const g = state.geometry;
  return (g.elastostatics && g.elastostatics.length_unit_m) || (g.dynamics && g.dynamics.length_unit_m) || null;
}
const deflectionUnit = () => (lengthUnitM() ? "mm" : "geometry units");
// The typed wrench [Fx, Fy, Mz]; null (not sent) while a field is blank. A field that is
// not a number goes as typed: the server refuses it, naming process_wrench.
function processWrench() {
  if (!elastic()) return null;
  const text = ["wrench-fx", "wrench-fy", "wrench-mz"].map((id) => $(id).value.trim());
  return text.some((t) => t === "") ? null : text.map(jsonNumber);
}
function deflectionCell(doc, n) {
  if (!doc.deflection) return "<td class=\"deflection\" title=\"type the process wrench Fx, Fy, Mz\">–</td>";
  const d = doc.deflection[0][n];
  if (d === null) {
    return "<td class=\"deflection unbounded\" title=\"unbounded: the compliance has no bound here (an unreachable pose or a " +
      "parallel singularity), so the linear model gives no finite deflection\">∞</td>";
  }
  const unit = lengthUnitM(), v = Math.hypot(d[0], d[1]) * (unit ? unit * 1000 : 1);
  return `<td class="deflection" data-value="${v}" title="dx ${fmt(d[0])}, dy ${fmt(d[1])} geometry units, dφ ${fmt(d[2])}°">${fmt(v)}</td>`;
}
for (const id of ["wrench-fx", "wrench-fy", "wrench-mz"]) $(id).addEventListener("input", () => updatePose(state.p, state.phi));

$("modes").tBodies[0].addEventListener("click", (ev) => {
  const tr = ev.target.closest("tr");
  if (!tr) return;
  state.mode = Number(tr.dataset.mode);
  state.sampleMode = 0;
  updatePose(state.p, state.phi);
});

// The edited scene goes with every indices, map and plan request once it differs from
// the served one (the server then evaluates in it).
const withScene = (body) => (state.edited ? { ...body, scene: state.scene } : body);
function sceneChanged() {
  state.edited = true;
  drawObstacles();
  updatePose(state.p, state.phi);
  updateMap();
}

// One request of a kind in flight; the latest arguments wait for it (smooth dragging
// and playing).
function latest(run) {
  let pending = null, busy = false;
  return async (...args) => {
    pending = args;
    if (busy) return;
    busy = true;
    while (pending) {
      const a = pending;
      pending = null;
      try { await run(...a); } catch (e) { status(e.message, true); }
    }
    busy = false;
  };
}
const updatePose = latest(async (q, f) => {
  const wrench = processWrench();
  const doc = await api("/api/indices", withScene({ poses: [[q[0], q[1], f]], mode: 0, ...(wrench ? { process_wrench: wrench } : {}) }));
  drawMechanism(doc.posture[0], q, f);
  fillTable(doc);
  // The wrench this table was asked with (the browser test waits for the one typed last:
  // while a request is under way the fields may already say another).
  $("modes").dataset.wrench = JSON.stringify(wrench);
  $("p-value").textContent = `(${round(q[0])}, ${round(q[1])})`;
});

// The valid-mode map at the current phi (also while the player turns it), drawn through
// a canvas into the SVG.
const fetchMap = latest(async (phi) => {
  const m = state.edited ? await api("/api/map", withScene({ phi_deg: phi, grid: 120 }))
    : await api(`/api/map?phi_deg=${phi}&grid=120`);
  const c = document.createElement("canvas");
  c.width = m.x.length; c.height = m.y.length;
  const ctx = c.getContext("2d");
  // The payload layer (docs/dynamics.md, "Payload capacity"), when the server has one.
  $("payload-row").hidden = !m.payload_kg;
  const payload = m.payload_kg && $("payload-layer").checked ? payloadShades(m.payload_kg) : null;
  m.valid_modes.forEach((row, j) => row.forEach((n, i) => {
    ctx.fillStyle = payload ? payload(j, i) : COLOURS[n];
    ctx.fillRect(i, m.y.length - 1 - j, 1, 1);
  }));
  $("map").dataset.layer = payload ? "payload" : "modes";
  const step = m.x[1] - m.x[0];
  const [x0, y1] = toScreen([m.x[0] - step / 2, m.y[m.y.length - 1] + step / 2]);
  const [x1, y0] = toScreen([m.x[m.x.length - 1] + step / 2, m.y[0] - step / 2]);
  Object.entries({ href: c.toDataURL(), x: x0, y: y1, width: x1 - x0, height: y0 - y1 })
    .forEach(([a, v]) => $("map").setAttribute(a, v));
  // What the browser test reads: the map's phi and its total of valid modes.
  $("map").dataset.phi = m.phi_deg;
  $("map").dataset.valid = m.valid_modes.flat().reduce((a, b) => a + b, 0);
});
const updateMap = () => fetchMap(state.phi);
// Five bands of the payload capacity, dark red (little) to pale yellow (most), grey where
// no mode is valid; the legend names each band's range in kg.
const PAYLOAD_COLOURS = ["#b10026", "#fc4e2a", "#feb24c", "#fed976", "#ffffcc"];
function payloadShades(rows) {
  const top = Math.max(...rows.flat().filter((v) => v !== null), 1e-9);
  const edges = [0.1, 0.2, 0.4, 0.7].map((f) => f * top);
  const band = (v) => edges.filter((e) => v >= e).length;
  $("payload-legend").innerHTML = PAYLOAD_COLOURS.map((c, k) => `<span class="swatch" style="background:${c}">&nbsp;</span> ` +
    (k === 0 ? `< ${round(edges[0], 2)}` : k === 4 ? `≥ ${round(edges[3], 2)}` : `${round(edges[k - 1], 2)}–${round(edges[k], 2)}`))
    .join(" ") + ' <span class="swatch" style="background:#3c3c3c">&nbsp;</span> no valid mode';
  return (j, i) => rows[j][i] === null ? "#3c3c3c" : PAYLOAD_COLOURS[band(rows[j][i])];
}
$("payload-layer").addEventListener("change", () => updateMap());

function showPhi() {
  $("phi").value = state.phi;
  $("phi-value").textContent = `${round(state.phi, 2)}°`;
}
function setPhi(phi) {
  state.phi = Math.max(-60, Math.min(60, phi));
  showPhi();
  updatePose(state.p, state.phi);
  updateMap();
}

const poseText = (p) => `${round(p[0])}, ${round(p[1])}, ${round(p[2], 2)}`;
// A typed pose as three JSON numbers (the server checks them); null when not three numbers.
function typedPose(id) {
  const v = $(id).value.split(",").map((s) => s.trim() === "" ? NaN : Number(s));
  return v.length === 3 && v.every(Number.isFinite) ? v : null;
}
function readPose(id) {
  const v = typedPose(id);
  if (!v) throw new Error(`${id}: expected x, y, φ`);
  return v;
}
for (const id of ["start", "goal"]) {
  $(id).addEventListener("input", () => { state[id] = typedPose(id); drawMarkers(); });
}

// Which obstacle is under a world point (the topmost), -1 when none.
function obstacleAt([x, y]) {
  const obs = state.scene.obstacles;
  for (let i = obs.length - 1; i >= 0; i--) {
    const o = obs[i];
    if (o.circle) {
      if (Math.hypot(x - o.circle.center[0], y - o.circle.center[1]) <= o.circle.radius) return i;
    } else {
      let inside = false;
      const p = o.polygon;
      for (let a = 0, b = p.length - 1; a < p.length; b = a++) {
        if ((p[a][1] > y) !== (p[b][1] > y) && x < (p[b][0] - p[a][0]) * (y - p[a][1]) / (p[b][1] - p[a][1]) + p[a][0]) inside = !inside;
      }
      if (inside) return i;
    }
  }
  return -1;
}

function pointer(ev) {
  const r = svg.getBoundingClientRect();
  return toWorld(ev.clientX - r.left, ev.clientY - r.top);
}
const tool = () => document.querySelector("input[name=tool]:checked").value;
// A press: the P handle in P mode drags P; else an obstacle under the pointer is grabbed
// (whatever is drawn over it); else the tool acts.
svg.addEventListener("pointerdown", (ev) => {
  const w = pointer(ev);
  const t = tool();
  const hit = t === "polygon" ? -1 : obstacleAt(w);
  if (ev.target.dataset && ev.target.dataset.solution !== undefined) {
    chooseSolution(Number(ev.target.dataset.solution));
    return;
  }
  if (t === "move" && ev.target.id === "handle") {
    state.drag = { kind: "p" };
  } else if (hit >= 0) {
    state.selected = hit;
    state.drag = { kind: "obstacle", last: w, o: state.scene.obstacles[hit] };
    drawObstacles();
  } else if (t === "start" || t === "goal") {
    state[t] = [w[0], w[1], state.phi];
    $(t).value = poseText(state[t]);
    drawMarkers();
  } else if (t === "obstacle") {
    const radius = $("disc-radius").valueAsNumber;
    state.scene.obstacles.push({ circle: { center: [round(w[0]), round(w[1])], radius: radius > 0 ? radius : 0.4 } });
    state.selected = state.scene.obstacles.length - 1;
    sceneChanged();
  } else if (t === "polygon") {
    state.draft = (state.draft || []).concat([[round(w[0]), round(w[1])]]);
    $("close-polygon").disabled = state.draft.length < 3;
    drawDraft();
  } else {
    state.drag = { kind: "p" };
    state.p = w;
    state.sampleMode = 0;
    updatePose(state.p, state.phi);
  }
  svg.setPointerCapture(ev.pointerId);
});
svg.addEventListener("pointermove", (ev) => {
  if (!state.drag) return;
  const w = pointer(ev);
  if (state.drag.kind === "p") {
    state.p = w;
    state.sampleMode = 0;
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
$("close-polygon").addEventListener("click", () => {
  if (!state.draft || state.draft.length < 3) return;
  state.scene.obstacles.push({ polygon: state.draft });
  state.selected = state.scene.obstacles.length - 1;
  state.draft = null;
  $("close-polygon").disabled = true;
  drawDraft();
  sceneChanged();
});
$("delete-obstacle").addEventListener("click", () => {
  state.scene.obstacles.splice(state.selected, 1);
  state.selected = -1;
  sceneChanged();
});
$("reset-scene").addEventListener("click", async () => {
  state.scene = await api("/api/scene");
  state.edited = false;
  state.selected = -1;
  drawObstacles();
  updatePose(state.p, state.phi);
  updateMap();
});
function download(name, text, type) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
}
$("download-scene").addEventListener("click", () => download("scene.json", JSON.stringify(state.scene, null, 2), "application/json"));
$("download-plan").addEventListener("click", () => download("plan.json", JSON.stringify(state.plan, null, 2), "application/json"));
// The player's samples as CSV, in the columns of `vam plan --trajectory` that they have
// (t,x,y,phi_deg,mode,q1..3, tau1..3 with torques), then the joint speeds qd1..3 (deg/s).
$("download-csv").addEventListener("click", () => download("trajectory.csv", trajectoryCsv(), "text/csv"));
function trajectoryCsv() {
  const s = state.samples, tau = !!s.torque;
  const lines = ["t,x,y,phi_deg,mode,q1,q2,q3" + (tau ? ",tau1,tau2,tau3" : "") + ",qd1_deg_s,qd2_deg_s,qd3_deg_s"];
  s.t.forEach((t, i) => lines.push([t, s.x[i], s.y[i], s.phi_deg[i], s.mode[i], ...s.q_deg[i],
    ...(tau ? s.torque[i] : []), ...s.qd_deg_s[i]].join(",")));
  return lines.join("\n") + "\n";
}

// The plan options, one control per option of the server's table (GET /api/options)
// besides the start, goal and scene, which the page sets itself. A blank control is not
// sent (the option's default); every value is checked by the server.
const OWN = new Set(["start", "goal", "scene"]);
function buildOptions() {
  const box = $("options");
  box.replaceChildren();
  for (const o of state.options) {
    if (OWN.has(o.key)) continue;
    const label = document.createElement("label");
    label.textContent = o.key.replace(/_/g, " ") + (o.unit ? ` (${o.unit})` : "");
    label.htmlFor = "opt-" + o.key;
    label.title = o.help;
    let control;
    if (o.type === "modes") {
      control = document.createElement("span");
      control.className = "modes";
      for (let m = 1; m <= 8; m++) {
        const l = document.createElement("label");
        l.innerHTML = `<input type="checkbox" value="${m}" checked>${m}`;
        control.appendChild(l);
      }
    } else if (o.choices.length) {
      control = document.createElement("select");
      control.innerHTML = `<option value="">${o.default ? o.default + " (default)" : "(none)"}</option>` +
        o.choices.filter((c) => c !== o.default).map((c) => `<option>${c}</option>`).join("");
    } else if (o.type === "flag") {
      control = document.createElement("input");
      control.type = "checkbox";
    } else {
      control = document.createElement("input");
      control.type = "text";
      control.placeholder = o.default !== null ? o.default : o.type === "triple" ? "fx, fy, mz" : o.type === "params" ? "NAME=VALUE, …" : "";
    }
    control.id = "opt-" + o.key;
    control.dataset.key = o.key;
    control.title = o.help + (o.bounds ? " " + o.bounds : "");
    box.append(label, control);
  }
}
// A typed number as JSON: a number when it reads as one, else the text (refused by the
// server, which names the option).
const jsonNumber = (text) => { try { const v = JSON.parse(text); return typeof v === "number" ? v : text; } catch { return text; } };
function optionValues() {
  const out = {};
  for (const o of state.options) {
    const c = $("opt-" + o.key);
    if (!c) continue;
    if (o.type === "modes") {
      const on = [...c.querySelectorAll("input")].filter((b) => b.checked).map((b) => Number(b.value));
      if (on.length < 8) out[o.key] = on;
      continue;
    }
    if (o.type === "flag") { if (c.checked) out[o.key] = true; continue; }
    const text = c.value.trim();
    if (text === "") continue;
    // "joints": one number for all three joints, or three.
    if (o.type === "real" || o.type === "integer" || (o.type === "joints" && !text.includes(","))) out[o.key] = jsonNumber(text);
    else if (o.type === "triple" || o.type === "joints") out[o.key] = text.split(",").map((s) => jsonNumber(s.trim()));
    else if (o.type === "params") {
      out[o.key] = Object.fromEntries(text.split(",").map((p) => p.trim()).filter(Boolean)
        .map((p) => [p.slice(0, p.indexOf("=") < 0 ? p.length : p.indexOf("=")), p.indexOf("=") < 0 ? "" : p.slice(p.indexOf("=") + 1)]));
    } else out[o.key] = text;
  }
  return out;
}

// No plan on screen: no path, no plots, no player (before a plan, and when one fails).
function clearPlan() {
  state.plan = state.samples = state.series = null;
  state.sampleMode = 0;
  $("path").replaceChildren();
  for (const id of ["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"]) $(id).replaceChildren();
  $("no-torques").textContent = "";
  $("time").disabled = $("play").disabled = $("download-plan").disabled = $("download-csv").disabled = true;
  $("time-value").textContent = "";
  state.playing = false;
  $("play").textContent = "play";
}

// Plan, then the indices along the trajectory in the mode of each sample, for the plots.
$("plan").addEventListener("click", async () => {
  try {
    status("planning…");
    clearPlan();
    $("plan-result").textContent = "";
    const body = withScene({ start: readPose("start"), goal: readPose("goal"), ...optionValues() });
    const doc = await api("/api/plan", body);
    state.plan = doc;
    $("download-plan").disabled = false;
    if (doc.status !== "solved") { $("plan-result").textContent = "no path within the budget"; status(""); return; }
    const s = doc.trajectory.samples;
    const idx = await api("/api/indices", withScene({ poses: s.t.map((_, i) => [s.x[i], s.y[i], s.phi_deg[i]]), mode: 0 }));
    state.samples = s;
    state.limits = doc.trajectory.limits;
    state.series = { kappa: s.mode.map((m, i) => idx.inv_kappa[i][m - 1]), psi: s.mode.map((m, i) => idx.psi_deg[i][m - 1]) };
    $("plan-result").innerHTML = `cost <b>${doc.cost.toFixed(3)}</b>, length ${doc.length.toFixed(3)}, ` +
      `<b>${doc.switches}</b> switch(es); modes ${doc.waypoints.map((w) => w.mode).filter((m, i, a) => m !== a[i - 1]).join(" → ")}; ` +
      `duration ${doc.trajectory.duration_s.toFixed(2)} s` + (doc.warnings ? `; <i>${doc.warnings.join("; ")}</i>` : "");
    drawPath(doc.waypoints);
    $("time").max = doc.trajectory.duration_s;
    $("time").disabled = $("play").disabled = $("download-csv").disabled = false;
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

// Tick values: about `n` round numbers covering [lo, hi].
function ticks(lo, hi, n = 4) {
  const span = hi - lo || Math.abs(hi) || 1;
  const raw = span / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const steps = [0.5, 1, 2, 2.5, 5, 10].map((f) => f * mag);
  // The coarsest round step not above span / n that still gives at least two ticks.
  for (let k = steps.findIndex((s) => s >= raw); k >= 0; k--) {
    const step = steps[k], out = [];
    for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    if (out.length >= 2 || k === 0) return { values: out, step };
  }
  return { values: [lo, hi], step: span };
}
const tickText = (v, step) => {
  const e = Math.floor(Math.log10(step) + 1e-9), quarter = Math.abs(step / Math.pow(10, e) - 2.5) < 1e-6;
  return v.toFixed(Math.min(6, Math.max(0, -e + (quarter ? 1 : 0))));
};
const fmt = (v) => (Math.abs(v) >= 100 ? v.toFixed(1) : Math.abs(v) >= 1 ? v.toFixed(3) : v.toPrecision(3));

// A plot over time of one or more series with axes, tick labels and the given
// thresholds dashed; `note` is written after the title (the peak, the margin).
const PLOT = { left: 40, right: 6, top: 26, bottom: 16 };
function plot(id, series, lo, hi, limits, title, note) {
  const g = $(id);
  g.replaceChildren();
  const [w, h] = [g.width.baseVal.value, g.height.baseVal.value];
  const t = state.samples.t, T = t[t.length - 1] || 1;
  if (!(hi > lo)) { const c = lo; lo = c - (Math.abs(c) || 1) * 0.1; hi = c + (Math.abs(c) || 1) * 0.1; }
  const yt = ticks(lo, hi, 3);
  lo = Math.min(lo, yt.values[0]); hi = Math.max(hi, yt.values[yt.values.length - 1]);
  const X = (v) => PLOT.left + (w - PLOT.left - PLOT.right) * v / T;
  const Y = (v) => h - PLOT.bottom - (h - PLOT.top - PLOT.bottom) * (v - lo) / (hi - lo);
  for (const v of yt.values) {
    el("line", { class: "grid", x1: PLOT.left, x2: w - PLOT.right, y1: Y(v), y2: Y(v) }, g);
    const label = el("text", { class: "tick y", x: PLOT.left - 3, y: Y(v) + 3, "text-anchor": "end", "data-value": v }, g);
    label.textContent = tickText(v, yt.step);
  }
  const xt = ticks(0, T, 5);
  for (const v of xt.values) {
    el("line", { class: "axis", x1: X(v), x2: X(v), y1: h - PLOT.bottom, y2: h - PLOT.bottom + 3 }, g);
    const label = el("text", { class: "tick x", x: X(v), y: h - 4, "text-anchor": "middle", "data-value": v }, g);
    label.textContent = tickText(v, xt.step);
  }
  el("text", { class: "tick unit", x: w - PLOT.right, y: h - 4, "text-anchor": "end" }, g).textContent = "t (s)";
  el("line", { class: "axis", x1: PLOT.left, x2: PLOT.left, y1: PLOT.top, y2: h - PLOT.bottom }, g);
  el("line", { class: "axis", x1: PLOT.left, x2: w - PLOT.right, y1: h - PLOT.bottom, y2: h - PLOT.bottom }, g);
  series.forEach((values, k) => el("polyline", { points: values.map((v, i) => `${X(t[i])},${Y(v)}`).join(" "),
    fill: "none", stroke: ["#236", "#c60", "#393"][k] }, g));
  for (const limit of limits) {
    el("line", { class: "limit", x1: PLOT.left, x2: w - PLOT.right, y1: Y(limit), y2: Y(limit), stroke: "#c00", "stroke-dasharray": "3 3" }, g);
  }
  el("text", { class: "title", x: PLOT.left, y: 11 }, g).textContent = title;
  const n = el("text", { class: "note", x: PLOT.left, y: 23, "font-weight": "bold" }, g);
  n.textContent = note.text;
  n.dataset.value = note.value;
  el("line", { id: id + "-cursor", x1: X(state.t), x2: X(state.t), y1: PLOT.top, y2: h - PLOT.bottom, stroke: "#888" }, g);
}
// Three series of a per-sample triple.
function triple(rows) { return [0, 1, 2].map((j) => rows.map((v) => v[j])); }
const extent = (values) => [Math.min(...values), Math.max(...values)];
const peakOf = (series) => Math.max(...series.flat().map(Math.abs));
function drawPlots() {
  const s = state.served;
  const kappa = state.series.kappa, psi = state.series.psi;
  const kMin = Math.min(...kappa), psiMax = Math.max(...psi);
  plot("plot-kappa", [kappa], 0, Math.max(...kappa, s.min_inv_kappa), [s.min_inv_kappa], "κF⁻¹, threshold dashed",
    { text: `min ${fmt(kMin)} (threshold ${s.min_inv_kappa})`, value: kMin });
  plot("plot-psi", [psi], Math.min(...psi, 0), 90, [s.max_psi_deg], "ψ (°), threshold dashed",
    { text: `max ${fmt(psiMax)}° (threshold ${s.max_psi_deg}°)`, value: psiMax });
  const qd = triple(state.samples.qd_deg_s), vmax = state.limits.max_velocity_deg_s, vPeak = peakOf(qd);
  plot("plot-speeds", qd, ...extent(qd.flat().concat([-vmax, vmax])), [-vmax, vmax], "q̇1, q̇2, q̇3 (°/s), limit dashed",
    { text: `peak ${fmt(vPeak)} of ${vmax} °/s`, value: vPeak });
  const box = $("plot-torques");
  if (state.samples.torque) {
    // Scaled to the torques; the limit is drawn when it lies within twice the peak,
    // else the label says where it lies. The margin is the least of limit - peak.
    const tau = triple(state.samples.torque), tmax = state.limits.max_torque, peak = peakOf(tau);
    const limitsPer = tmax === null || tmax === undefined ? null : [0, 1, 2].map((i) => (Array.isArray(tmax) ? tmax[i] : tmax));
    const [lo, hi] = extent(tau.flat());
    // N·m with a dynamics object; a payload alone gives them in the geometry's units.
    const unit = state.geometry.dynamics ? "N·m" : "geometry units";
    let text = `peak ${fmt(peak)} ${unit}`, title = `τ1, τ2, τ3 (${unit})`, limits = [], range = [lo, hi];
    if (limitsPer) {
      const peaks = [0, 1, 2].map((i) => Math.max(...tau[i].map(Math.abs)));
      const margin = Math.min(...limitsPer.map((l, i) => l - peaks[i]));
      const lim = Math.max(...limitsPer);
      text = `peak ${fmt(peak)} of ${[...new Set(limitsPer)].join(", ")} ${unit}, margin ${fmt(margin)} ${unit}`;
      if (lim <= 2 * peak) {
        limits = [...new Set(limitsPer.flatMap((v) => [-v, v]))];
        range = [Math.min(lo, -lim), Math.max(hi, lim)];
        title += ", limit dashed";
      } else {
        title += `, limit ±${[...new Set(limitsPer)].join(", ")} off the scale`;
      }
    }
    const pad = 0.1 * (range[1] - range[0] || 1);
    plot("plot-torques", tau, range[0] - pad, range[1] + pad, limits, title, { text, value: peak });
    box.style.display = "";
    $("no-torques").textContent = "";
  } else {
    box.replaceChildren();
    box.style.display = "none";
    $("no-torques").textContent = "torques: the geometry has no dynamics object (docs/dynamics.md)";
  }
}

// The pose of the trajectory at time t: the sample at or before it; the map follows φ.
function seek(t) {
  const s = state.samples;
  state.t = t;
  let i = 0;
  while (i + 1 < s.t.length && s.t[i + 1] <= t) i++;
  state.p = [s.x[i], s.y[i]];
  state.phi = s.phi_deg[i];
  state.sampleMode = s.mode[i];
  showPhi();
  $("time").value = t;
  $("time-value").textContent = `${t.toFixed(2)} s, mode ${s.mode[i]}`;
  updatePose(state.p, state.phi);
  updateMap();
  for (const id of ["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"]) {
    const c = $(id + "-cursor");
    if (!c) continue;
    const w = $(id).width.baseVal.value;
    const x = PLOT.left + (w - PLOT.left - PLOT.right) * t / (s.t[s.t.length - 1] || 1);
    c.setAttribute("x1", x); c.setAttribute("x2", x);
  }
}
let last = 0;
function frame(now) {
  if (!state.playing || !state.samples) return;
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

// The assembly modes of readings (POST /api/forward): the typed mode and q1..q3 (degrees,
// prefilled from the current pose's driven joints in that mode) give every pose the
// mechanism can take with them. Each is listed with κF⁻¹, ψ and its distance to a
// forward singularity (|det A| / ∏|A_i|, docs/forward-kinematics.md) and drawn as a ghost (its
// platform C_1C_2C_3 and P); the one at the current pose is marked; a click on a row or
// a ghost moves P there.
function fillReadings() {
  const doc = state.indices, n = Number($("reading-mode").value) - 1;
  if (!doc || !doc.alpha_deg[0]) return;
  [0, 1, 2].forEach((j) => { $("reading-q" + (j + 1)).value = round(DRIVES[n][j] === "α" ? doc.alpha_deg[0][j] : doc.delta_deg[0][j], 9); });
}
// The platform points C_i of a pose: P + R(φ) c_i, c_i the geometry's platform points.
function platformPoints(x, y, phiDeg) {
  const f = phiDeg * Math.PI / 180, [c, s] = [Math.cos(f), Math.sin(f)];
  return state.geometry.platform_points.map(([u, v]) => [x + c * u - s * v, y + s * u + c * v]);
}
const atCurrent = (doc, k) => Math.hypot(doc.x[k] - state.p[0], doc.y[k] - state.p[1]) < 1e-6 &&
  Math.abs(doc.phi_deg[k] - state.phi) < 1e-6;
function drawSolutions() {
  const doc = state.solutions, g = $("ghosts");
  g.replaceChildren();
  if (!doc) return;
  const rows = [];
  doc.x.forEach((x, k) => {
    const current = atCurrent(doc, k), c = platformPoints(x, doc.y[k], doc.phi_deg[k]);
    const ghost = el("polygon", { class: "ghost" + (current ? " current" : ""), "data-solution": k,
      points: c.map((q) => toScreen(q).join(",")).join(" ") }, g);
    ghost.dataset.pose = `${x},${doc.y[k]},${doc.phi_deg[k]}`;
    el("title", {}, ghost).textContent = `assembly mode ${k + 1}: click to move P there`;
    const [px, py] = toScreen([x, doc.y[k]]);
    el("circle", { cx: px, cy: py, r: 2.5, fill: "#333", "pointer-events": "none" }, g);
    el("text", { class: "ghost-label", x: px + 4, y: py - 4 }, g).textContent = k + 1;
    rows.push(`<tr class="${current ? "current" : ""}" data-solution="${k}"><td>${k + 1}</td><td>${x.toFixed(4)}</td>` +
      `<td>${doc.y[k].toFixed(4)}</td><td>${doc.phi_deg[k].toFixed(3)}</td><td>${doc.working_mode[k]}</td>` +
      `<td>${doc.inv_kappa[k].toFixed(4)}</td><td>${doc.psi_deg[k].toFixed(2)}</td>` +
      `<td>${doc.parallel_singularity[k].toPrecision(3)}</td><td>${current ? "current" : ""}</td></tr>`);
  });
  $("solutions").tBodies[0].innerHTML = rows.join("");
  $("solutions-note").textContent = (doc.x.length ? `${doc.x.length} assembly mode(s)` : "no pose gives these readings") +
    (doc.near_singularity ? "; the readings are at or near a forward singularity (two assembly modes close together)" : "");
}
const solveReadings = latest(async () => {
  const q = [1, 2, 3].map((j) => jsonNumber($("reading-q" + j).value.trim()));
  try {
    state.solutions = await api("/api/forward", { mode: Number($("reading-mode").value), q });
    status("");
  } catch (e) {
    state.solutions = null;
    $("solutions").tBodies[0].replaceChildren();
    $("solutions-note").textContent = "";
    throw e;
  } finally {
    drawSolutions();
    document.body.dataset.solves = Number(document.body.dataset.solves || 0) + 1;  // answered requests
  }
});
function chooseSolution(k) {
  const doc = state.solutions;
  state.p = [doc.x[k], doc.y[k]];
  state.sampleMode = 0;
  setPhi(doc.phi_deg[k]);
  if (state.phi !== doc.phi_deg[k]) status(`φ ${round(doc.phi_deg[k], 2)}° lies outside the slider's ±60°: P is shown at φ ${state.phi}°`, true);
  drawSolutions();
}
$("solutions").tBodies[0].addEventListener("click", (ev) => {
  const tr = ev.target.closest("tr");
  if (tr) chooseSolution(Number(tr.dataset.solution));
});
$("reading-mode").addEventListener("change", fillReadings);
$("reading-fill").addEventListener("click", fillReadings);
$("reading-solve").addEventListener("click", () => solveReadings());

async function init() {
  try {
    let options;
    [state.geometry, state.scene, options] = await Promise.all([api("/api/geometry"), api("/api/scene"), api("/api/options")]);
    state.options = options.options;
    state.served = options.served;
    state.box = mechanismBox(state.geometry, state.scene);
    // The picture takes the box's proportions at its width.
    const b = state.box, w = svg.width.baseVal.value;
    svg.setAttribute("height", Math.round(Math.min(560, Math.max(320, w * (b.y1 - b.y0) / (b.x1 - b.x0)))));
    $("wrench-row").hidden = $("deflection-head").hidden = !elastic();
    if (elastic()) $("deflection-head").insertAdjacentText("beforeend", ` (${deflectionUnit()})`);
    $("reading-mode").innerHTML = DRIVES.map((_, n) => `<option value="${n + 1}">${n + 1} (${drives(n)})</option>`).join("");
    if (parallelogram()) $("joints-head").title = "θ: the motor angle of the parallelogram, the direction of B_iC_i";
    drawLegend();
    buildOptions();
    drawObstacles();
    setPhi(state.phi);
    document.body.dataset.ready = "1";
  } catch (e) { status(e.message, true); }
}
init();
