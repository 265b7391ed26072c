// The page of `vam serve` in a headless Chromium (puppeteer-core): it loads, dragging P
// changes the per-mode table, the wheel turns phi, the demonstration query plans with a
// switch, the player plays and the plots (kappa, psi, joint speeds) follow, obstacles
// are added, moved, deleted and downloaded as a scene the program reads, the edited
// scene changes the table and the map (sent with their requests) and a re-plan goes
// around an obstacle; with the table-top geometry (a dynamics object) the torques are
// plotted; no console error appears. Screenshots of each view go to $SCREENSHOT_DIR.
// Usage: node browser_test.mjs PATH_TO_VAM. Exit 77 (skipped) without Chromium or puppeteer-core.
import { spawn, spawnSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { browserTools, sleep, Tally } from "../browser_support.mjs";

const { puppeteer, chromium, shots } = browserTools();
const tally = new Tally();
const check = (ok, what) => tally.check(ok, what);

// What the page must show, by sources other than the page: the driven joints of each
// mode (the paper's Table 1, docs/conventions.md) and the modes' colours of every
// picture (render/include/vam/render/palette.hpp).
const TABLE1 = ["ααα", "ααδ", "αδα", "δαα", "αδδ", "δδα", "δαδ", "δδδ"];
const PALETTE = readFileSync(new URL("../../render/include/vam/render/palette.hpp", import.meta.url), "utf8")
  .match(/\{("#[0-9a-f]{6}",?\s*){8}\}/)[0].match(/#[0-9a-f]{6}/g);

// Every "no" of the mode table names its reasons, and they agree with the indices the
// server answered for the pose and the thresholds it serves: a κ reason exactly when
// κF⁻¹ is not above its threshold, a ψ reason exactly when ψ is not below its own.
async function checkReasons(pg, what, expect) {
  const r = await pg.evaluate(() => ({
    rows: [...document.querySelectorAll("#modes tbody tr")].map((tr) => tr.cells[4].textContent),
    doc: state.indices, served: state.served }));
  const bad = [];
  r.rows.forEach((cell, n) => {
    const valid = r.doc.valid[0][n];
    if (valid !== (cell === "yes")) bad.push(`mode ${n + 1}: "${cell}" but valid ${valid}`);
    if (valid) return;
    const why = cell.replace(/^no: /, "");
    if (!why || why === cell) bad.push(`mode ${n + 1}: no reason`);
    if (!r.doc.reachable[0]) return;
    if (/κ/.test(why) !== !(r.doc.inv_kappa[0][n] > r.served.min_inv_kappa)) bad.push(`mode ${n + 1}: κ "${why}"`);
    if (/ψ/.test(why) !== !(r.doc.psi_deg[0][n] < r.served.max_psi_deg)) bad.push(`mode ${n + 1}: ψ "${why}"`);
    if (r.doc.collision_free && /collides/.test(why) !== !r.doc.collision_free[0]) bad.push(`mode ${n + 1}: collision "${why}"`);
    if (expect && !expect.test(why)) bad.push(`mode ${n + 1}: "${why}" lacks ${expect}`);
  });
  check(r.rows.length === 8 && bad.length === 0, `${what}: every "no" gives its reasons (${bad.join("; ")})`);
}

// The map is drawn at the slider's φ, which is the pose's (within the time a map takes).
async function checkMapPhi(pg, what) {
  const same = () => {
    const m = Number(document.getElementById("map").dataset.phi), s = Number(document.getElementById("phi").value);
    return Math.abs(m - s) < 1e-9 && Math.abs(s - state.phi) < 1e-9;
  };
  const ok = await pg.waitForFunction(same, { timeout: 5000 }).then(() => true, () => false);
  const v = await pg.evaluate(() => [document.getElementById("map").dataset.phi, document.getElementById("phi").value, state.phi]);
  check(ok, `${what}: the map's φ is the slider's and the pose's (map, slider, pose: ${v})`);
}

// At every sample of the planned trajectory the drawn mechanism (links at their width,
// joints, platform, driven-joint rings, the base) lies inside the picture.
async function checkMechanismInView(pg, what) {
  const r = await pg.evaluate(async () => {
    const s = state.samples, mech = document.getElementById("mechanism"), view = document.getElementById("scene");
    const [w, h] = [view.width.baseVal.value, view.height.baseVal.value];
    const outside = [];
    for (let i = 0; i < s.t.length; i++) {
      seek(s.t[i]);
      const want = `${state.p[0]},${state.p[1]},${state.phi}`;
      for (let k = 0; k < 2000 && mech.dataset.pose !== want; k++) await new Promise((f) => setTimeout(f, 2));
      const b = mech.getBBox();
      const half = Math.max(3, ...[...mech.querySelectorAll(".link")].map((l) => Number(l.getAttribute("stroke-width")))) / 2;
      if (mech.dataset.pose !== want || !mech.querySelector(".platform") || b.x - half < 0 || b.y - half < 0 ||
          b.x + b.width + half > w || b.y + b.height + half > h) outside.push(`${i}: ${[b.x, b.y, b.width, b.height].map(Math.round)}`);
    }
    return { n: s.t.length, outside, w, h };
  });
  check(r.n > 10 && r.outside.length === 0,
    `${what}: the mechanism lies inside the ${r.w} x ${r.h} view at all ${r.n} poses (outside: ${r.outside.slice(0, 4).join("; ")})`);
}

// Each plot has numbered axes whose scale is the data's: the extreme values of its
// series fall where the y tick labels place them; the x ticks are times within the
// trajectory's; the note gives the series' extreme (κ: least, ψ: greatest, speeds and
// torques: the largest magnitude).
async function checkPlots(pg, ids, what) {
  for (const id of ids) {
    const r = await pg.evaluate((id) => {
      const g = document.getElementById(id);
      const centre = (t) => { const b = t.getBBox(); return b.y + b.height / 2; };
      const ys = [...g.querySelectorAll("text.tick.y")].map((t) => [Number(t.textContent), centre(t)]);
      const xs = [...g.querySelectorAll("text.tick.x")].map((t) => Number(t.textContent));
      const pts = [...g.querySelectorAll("polyline")].flatMap((p) => p.getAttribute("points").trim().split(" ")
        .map((q) => Number(q.split(",")[1])));
      const series = { "plot-kappa": [state.series.kappa], "plot-psi": [state.series.psi],
        "plot-speeds": state.samples.qd_deg_s, "plot-torques": state.samples.torque }[id].flat();
      const note = g.querySelector(".note");
      return { ys, xs, top: Math.min(...pts), bottom: Math.max(...pts), series, T: state.samples.t[state.samples.t.length - 1],
        note: note ? note.textContent : "" };
    }, id);
    const ok = r.ys.length >= 2 && r.xs.length >= 2 && r.ys.concat(r.xs.map((x) => [x])).every(([v]) => Number.isFinite(v));
    check(ok, `${what} ${id}: tick labels on both axes (${r.ys.map((y) => y[0])} / ${r.xs})`);
    if (!ok) continue;
    const [[v0, y0], [v1, y1]] = [r.ys[0], r.ys[r.ys.length - 1]];
    const at = (v) => y0 + (v - v0) * (y1 - y0) / (v1 - v0);
    const hi = Math.max(...r.series), lo = Math.min(...r.series);
    check(Math.abs(at(hi) - r.top) < 2 && Math.abs(at(lo) - r.bottom) < 2,
      `${what} ${id}: the data lie where the ticks say (${hi} at ${at(hi)} vs ${r.top}, ${lo} at ${at(lo)} vs ${r.bottom})`);
    check(r.xs.every((x, i) => i === 0 || x > r.xs[i - 1]) && r.xs[0] >= 0 && r.xs[r.xs.length - 1] <= r.T + 1e-9,
      `${what} ${id}: the time ticks lie within 0..${r.T} s (${r.xs})`);
    const extreme = { "plot-kappa": lo, "plot-psi": hi }[id] ?? Math.max(hi, -lo);
    const shown = Number((r.note.match(/-?\d+(\.\d+)?(e-?\d+)?/) || [])[0]);
    check(Math.abs(shown - extreme) <= 0.005 * Math.abs(extreme) + 1e-9, `${what} ${id}: the note "${r.note}" gives ${extreme}`);
  }
}

// The platform is in the shown mode's colour and the driven joint of each leg is ringed:
// A_i where alpha_i is driven, B_i (the elbow) where delta_i or theta_i is.
async function checkDriven(pg, what) {
  const r = await pg.evaluate(() => {
    const g = document.getElementById("mechanism");
    return { mode: state.samples ? state.samples.mode[state.samples.t.findLastIndex((t) => t <= state.t)] : null,
      fill: g.querySelector(".platform").getAttribute("fill"),
      legs: [...g.querySelectorAll(".link")].map((l) => l.getAttribute("d").slice(1).split("L").map((q) => q.split(",").map(Number))),
      rings: [...g.querySelectorAll(".driven")].map((c) => [Number(c.getAttribute("cx")), Number(c.getAttribute("cy"))]) };
  });
  check(r.fill.toLowerCase() === PALETTE[r.mode - 1], `${what}: the platform is in mode ${r.mode}'s colour (${r.fill})`);
  const ringed = r.rings.length === 3 && r.legs.length === 3 && r.rings.every(([x, y], i) => {
    const [jx, jy] = r.legs[i][TABLE1[r.mode - 1][i] === "α" ? 0 : 1];
    return Math.hypot(x - jx, y - jy) < 0.5;
  });
  check(ringed, `${what}: the driven joints of mode ${r.mode} are ringed (${JSON.stringify(r.rings)})`);
}

function serve(...extra) {
  const proc = spawn(process.argv[2], ["serve", "--port", "0", ...extra], { stdio: ["ignore", "pipe", "inherit"] });
  const url = new Promise((resolve, reject) => {
    let text = "";
    proc.stdout.on("data", (d) => { text += d; if (text.includes("\n")) resolve(text.trim()); });
    proc.on("exit", (code) => reject(new Error(`vam serve exited with ${code}`)));
  });
  return [proc, url];
}
const exited = (proc) => new Promise((r) => (proc.exitCode !== null ? r(proc.exitCode) : proc.on("exit", r)));
const [server, urlPromise] = serve();
const url = await urlPromise;
const tabletop = new URL("../../examples/geometries/tabletop.json", import.meta.url).pathname;

const profile = mkdtempSync(path.join(tmpdir(), "vam-chromium-"));
const browser = await puppeteer.launch({
  executablePath: chromium, headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    `--user-data-dir=${profile}`],
});
const errors = [];
const scratch = [profile];  // temporary folders, removed at the end
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1240, height: 760 });
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url, { waitUntil: "networkidle0" });
  await page.waitForSelector("body[data-ready='1']");
  await page.waitForFunction(() => document.querySelectorAll("#modes tbody tr").length === 8);
  await page.waitForFunction(() => document.getElementById("map").getAttribute("href"));
  const table = () => page.$eval("#modes tbody", (t) => t.textContent);
  const before = await table();
  check(/yes/.test(before), "some mode valid at the first pose");

  // Drag P by 60 px to the right and 40 up.
  const h = await (await page.$("#handle")).boundingBox();
  const [x, y] = [h.x + h.width / 2, h.y + h.height / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(x + 6 * k, y - 4 * k);
  await page.mouse.up();
  await page.waitForFunction((b) => document.querySelector("#modes tbody").textContent !== b, {}, before);
  check((await table()) !== before, "dragging P changes the table");
  await page.screenshot({ path: path.join(shots, "serve-drag.png") });

  // Interaction speed, measured in the page (fetch and JSON parse included): a drag
  // update (one pose, all eight modes) and a map of 200 nodes, medians of repeated
  // requests. Printed as JSON; checked against loose bounds only (a loaded machine).
  const speed = await page.evaluate(async () => {
    const median = (v) => v.sort((a, b) => a - b)[Math.floor(v.length / 2)];
    const time = async (n, f) => {
      const out = [];
      for (let k = 0; k < n; k++) {
        const t0 = performance.now();
        await f(k);
        out.push(performance.now() - t0);
      }
      return median(out);
    };
    // Server time: from the request's start to the answer's first byte (Resource Timing).
    const server = (part) => median(performance.getEntriesByType("resource").filter((e) => e.name.includes(part))
      .map((e) => e.responseStart - e.requestStart));
    performance.clearResourceTimings();
    const drag = await time(40, (k) => api("/api/indices", { poses: [[5 + 0.01 * k, 2.9, 10]], mode: 0 }));
    const map = await time(10, (k) => api(`/api/map?phi_deg=${k}&grid=200`));
    return { drag_update_ms: drag, drag_update_server_ms: server("/api/indices"), map_200_ms: map,
      map_200_server_ms: server("grid=200") };
  });
  console.log("interaction speed:", JSON.stringify(speed));
  check(speed.drag_update_ms < 100 && speed.map_200_ms < 1000, `interaction speed: ${JSON.stringify(speed)}`);

  // The wheel turns phi.
  await page.mouse.move(x, y);
  await page.mouse.wheel({ deltaY: -100 });
  check((await page.$eval("#phi", (e) => e.value)) === "11", "the wheel turns phi");

  // The demonstration query: click start and goal, then type their exact values.
  for (const [tool, pose] of [["start", [4.2, 0.25, 10]], ["goal", [7.65, 3.6, 10]]]) {
    await page.click(`input[value=${tool}]`);
    const [sx, sy] = await page.evaluate((p) => {
      const r = document.getElementById("scene").getBoundingClientRect();
      const [u, v] = toScreen(p);
      return [r.left + u, r.top + v];
    }, pose);
    await page.mouse.click(sx, sy);
    check((await page.$eval(`#${tool}`, (e) => e.value)) !== "", `a click sets the ${tool}`);
    await page.$eval(`#${tool}`, (e, v) => { e.value = v; e.dispatchEvent(new Event("input")); }, pose.join(", "));
  }
  // A typed start or goal gets its marker, where the pose is.
  const marker = await page.evaluate(() => {
    const m = document.querySelector("#markers [data-kind=start] circle");
    return m ? [Number(m.getAttribute("cx")), Number(m.getAttribute("cy")), ...toScreen(state.start)] : null;
  });
  check(marker && Math.hypot(marker[0] - marker[2], marker[1] - marker[3]) < 0.5, `a typed start has its marker: ${marker}`);
  await checkReasons(page, "at the first pose");
  // Turned to 25 deg, then planned at 10 deg: the map must follow the trajectory's phi.
  await page.$eval("#phi", (e) => { e.value = 25; e.dispatchEvent(new Event("input")); });
  await checkMapPhi(page, "turned to 25°");
  await page.click("#plan");
  await page.waitForFunction(() => /switch/.test(document.getElementById("plan-result").textContent) ||
    document.getElementById("status").className === "error", { timeout: 60000 });
  await checkMapPhi(page, "after the plan");
  const result = await page.$eval("#plan-result", (e) => e.textContent);
  const switches = Number((result.match(/(\d+) switch/) || [])[1]);
  check(switches >= 1, `the demonstration plan switches: "${result}"`);
  check((await page.$$eval("#path line", (l) => l.length)) > 0, "the path is drawn");
  check((await page.$eval("#plot-kappa", (e) => e.querySelectorAll("polyline").length)) === 1, "kappa plot");
  check((await page.$eval("#plot-speeds", (e) => e.querySelectorAll("polyline").length)) === 3, "joint speed plot");
  check((await page.$eval("#plot-speeds", (e) => e.querySelectorAll("line.limit").length)) === 2,
    "the joint speed limits are drawn");
  check((await page.$eval("#plot-torques", (e) => e.style.display)) === "none" &&
    /no dynamics/.test(await page.$eval("#no-torques", (e) => e.textContent)),
    "without dynamics no torque plot, and the page says why");
  const speedPoints = () => page.$eval("#plot-speeds polyline", (p) => p.getAttribute("points"));
  const firstSpeeds = await speedPoints();
  check(firstSpeeds.split(" ").length > 10, "the speed plot has its samples");
  const cursor = () => page.$eval("#plot-speeds-cursor", (c) => Number(c.getAttribute("x1")));
  const cursorBefore = await cursor();

  // Play for a second: the time advances and the pose follows.
  await page.click("#play");
  await new Promise((r) => setTimeout(r, 1200));
  const t = Number(await page.$eval("#time", (e) => e.value));
  check(t > 0.3, `the player advances (t = ${t})`);
  check((await cursor()) > cursorBefore, "the plots' time cursor follows the player");
  await page.screenshot({ path: path.join(shots, "serve-plan.png") });
  await page.click("#play");
  await checkMapPhi(page, "after playing");
  await checkDriven(page, "while playing");
  await checkPlots(page, ["plot-kappa", "plot-psi", "plot-speeds"], "the demonstration");
  await page.evaluate(() => seek(state.samples.t[state.samples.t.length - 1] * 0.8));
  await checkMapPhi(page, "after a seek");
  await checkDriven(page, "after a seek");
  await checkMechanismInView(page, "the demonstration");
  await checkMapPhi(page, "after seeking every sample");
  await page.evaluate(() => seek(0));

  // Obstacles: add one by a click, drag it, delete it; add another and download the scene,
  // which `vam indices --scene` must accept.
  const world = (p) => page.evaluate((q) => {
    const r = document.getElementById("scene").getBoundingClientRect();
    const [u, v] = toScreen(q);
    return [r.left + u, r.top + v];
  }, p);
  const count = () => page.$$eval("#obstacles > *", (o) => o.length);
  await page.click("input[value=obstacle]");
  let [ox, oy] = await world([2, 6]);
  await page.mouse.click(ox, oy);
  check((await count()) === 1, "a click adds an obstacle");
  await page.mouse.click(ox, oy);
  check((await count()) === 1, "a click on an obstacle grabs it and adds no second one");
  await page.mouse.move(ox, oy);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(ox + 4 * k, oy);
  await page.mouse.up();
  const moved = await page.$eval("#obstacles circle", (c) => Number(c.getAttribute("cx")));
  check(Math.abs(moved - (ox + 20 - (await page.$eval("#scene", (e) => e.getBoundingClientRect().left)))) < 2,
    "dragging moves the obstacle");
  // In P mode a press on an obstacle drags the obstacle, not P; so does one on an
  // obstacle under a link (the mechanism is drawn beneath the obstacles, and the press
  // is tested against the obstacles first).
  const dragIn = async (tool, at, what) => {
    await page.click(`input[value=${tool}]`);
    const pBefore = await page.evaluate(() => state.p);
    const [ax, ay] = await world(at);
    const i = await page.evaluate((q) => obstacleAt(q), at);
    const centre = () => page.evaluate((i) => state.scene.obstacles[i].circle.center, i);
    const c0 = await centre();
    await page.mouse.move(ax, ay);
    await page.mouse.down();
    for (let k = 1; k <= 5; k++) await page.mouse.move(ax, ay + 4 * k);
    await page.mouse.up();
    const c1 = await centre(), k = await page.evaluate(() => scale().k);
    check(i >= 0 && Math.abs((c0[1] - c1[1]) * k - 20) < 1 && Math.abs(c0[0] - c1[0]) * k < 1,
      `${what}: the obstacle moves 20 px (${c0} -> ${c1})`);
    check(JSON.stringify(pBefore) === JSON.stringify(await page.evaluate(() => state.p)), `${what}: P stays`);
  };
  await dragIn("move", await page.evaluate(() => state.scene.obstacles[0].circle.center), "in P mode");
  await page.click("#delete-obstacle");
  check((await count()) === 0, "delete removes the obstacle");
  // A disc of radius 0.7 on the middle of the first leg's proximal link.
  await page.click("input[value=obstacle]");
  await page.$eval("#disc-radius", (e) => { e.value = "0.7"; });
  const onLink = await page.evaluate(() => {
    const [a, b] = [state.geometry.base_points[0], state.indices.posture[0].b[0]];
    return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
  });
  [ox, oy] = await world(onLink);
  const hitLink = await page.evaluate(([x, y]) => document.elementFromPoint(x, y).getAttribute("class"), [ox, oy]);
  await page.mouse.click(ox, oy);
  const disc = await page.evaluate(() => [state.scene.obstacles.length, state.scene.obstacles[0].circle.radius,
    Number(document.querySelector("#obstacles circle").getAttribute("r")) / scale().k]);
  check(disc[0] === 1 && disc[1] === 0.7 && Math.abs(disc[2] - 0.7) < 1e-9, `the radius control sets the new disc's radius: ${disc}`);
  await dragIn("move", onLink, `a disc over the link (the pointer over "${hitLink}")`);
  await page.click("#delete-obstacle");
  await page.click("input[value=obstacle]");
  await page.$eval("#disc-radius", (e) => { e.value = "0.4"; });
  check((await count()) === 0, "delete removes the obstacle");
  [ox, oy] = await world([1.5, 7]);
  await page.mouse.click(ox, oy);
  // A polygon: three clicks, then close it.
  await page.click("input[value=polygon]");
  const triangle = [[0.2, 9.4], [1.4, 9.4], [0.8, 10.4]];
  for (const q of triangle) { const [u, v] = await world(q); await page.mouse.click(u, v); }
  await page.click("#close-polygon");
  const polygon = await page.evaluate(() => state.scene.obstacles[state.scene.obstacles.length - 1].polygon);
  check(polygon && polygon.length === 3 && polygon.every((q, i) => Math.hypot(q[0] - triangle[i][0], q[1] - triangle[i][1]) < 0.02),
    `the polygon tool adds the clicked triangle: ${JSON.stringify(polygon)}`);
  check((await count()) === 2, "the polygon is drawn");
  await page.click("input[value=obstacle]");
  const downloads = mkdtempSync(path.join(tmpdir(), "vam-downloads-"));
  scratch.push(downloads);
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
  await page.click("#download-scene");
  const file = path.join(downloads, "scene.json");
  for (let k = 0; k < 50 && !existsSync(file); k++) await new Promise((r) => setTimeout(r, 100));
  check(existsSync(file), "the scene downloads");
  if (existsSync(file)) {
    const cli = spawnSync(process.argv[2], ["indices", "--scene", file], { input: "x,y,phi_deg,mode\n5,2.9,10,0\n" });
    check(cli.status === 0 && String(cli.stdout).includes("collision_free"),
      `vam indices accepts the downloaded scene: ${cli.stderr}`);
    check(JSON.parse(readFileSync(file, "utf8")).obstacles.length === 2, "the downloaded scene has the disc and the polygon");
  }

  // The edited scene is sent with the table's and the map's requests: an obstacle over
  // the mechanism makes the current pose collide (the table changes) and takes valid
  // nodes out of the map.
  const sent = [];
  page.on("request", (r) => {
    if (/\/api\/(map|indices)/.test(r.url()) && r.method() === "POST") sent.push([r.url(), r.postData() || ""]);
  });
  await page.$eval("#phi", (e) => { e.value = 10; e.dispatchEvent(new Event("input")); });
  await page.waitForFunction(() => document.getElementById("map").dataset.phi === "10");
  const mapBefore = Number(await page.$eval("#map", (e) => e.dataset.valid));
  const tableBefore = await table();
  const p = await page.evaluate(() => state.p);
  [ox, oy] = await world(p);  // on the platform
  await page.mouse.click(ox, oy);
  await page.waitForFunction((n) => document.getElementById("map").dataset.phi === "10" &&
    Number(document.getElementById("map").dataset.valid) !== n, { timeout: 10000 }, mapBefore).catch(() => {});
  const mapAfter = Number(await page.$eval("#map", (e) => e.dataset.valid));
  check(mapAfter < mapBefore, `the edited scene takes nodes out of the map (${mapBefore} -> ${mapAfter})`);
  await page.waitForFunction((b) => document.querySelector("#modes tbody").textContent !== b, { timeout: 10000 },
    tableBefore).catch(() => {});
  check((await table()) !== tableBefore, "the edited scene changes the table");
  await checkReasons(page, "an obstacle on the platform", /collides/);
  check(sent.some(([u, b]) => u.endsWith("/api/map") && JSON.parse(b).scene.obstacles.length === 3),
    "the map request carries the edited scene");
  check(sent.some(([u, b]) => u.endsWith("/api/indices") && JSON.parse(b).scene), "the indices request carries it");
  await page.screenshot({ path: path.join(shots, "serve-scene.png") });

  // Re-plan the demonstration query among the pegs of examples/scenes/pegs.json (which
  // block its straight motion): the first path hits them, the new one avoids them, and
  // the plots are redrawn.
  const firstPath = await page.evaluate(() => state.plan.waypoints.map((w) => [w.x, w.y]));
  const pegs = JSON.parse(readFileSync(new URL("../../examples/scenes/pegs.json", import.meta.url), "utf8"));
  const firstHits = await page.evaluate(async (obstacles) => {
    const s = state.samples;
    const doc = await api("/api/indices", { poses: s.t.map((_, i) => [s.x[i], s.y[i], s.phi_deg[i]]), mode: 1,
      scene: { ...state.scene, obstacles } });
    return doc.collision_free.filter((f) => !f).length;
  }, pegs.obstacles);
  check(firstHits > 0, `the pegs are in the first path's way (${firstHits} samples collide)`);
  await page.evaluate((obstacles) => {
    state.scene.obstacles = obstacles;
    sceneChanged();
  }, pegs.obstacles);
  await page.$eval("#opt-time", (e) => { e.value = 2; });
  const plansBefore = await page.evaluate(() => Number(document.body.dataset.plans));
  await page.click("#plan");
  await page.waitForFunction((b) => Number(document.body.dataset.plans) > b, { timeout: 60000 }, plansBefore);
  const replan = await page.evaluate(() => [state.plan.status, document.getElementById("status").textContent]);
  check(replan[0] === "solved", `the re-plan among the pegs succeeds: ${replan}`);
  const replanned = await page.evaluate(() => (state.plan.waypoints || []).map((w) => [w.x, w.y]));
  check(JSON.stringify(replanned) !== JSON.stringify(firstPath), "the re-planned path differs");
  check((await speedPoints()) !== firstSpeeds, "the speed plot is redrawn for the new plan");
  await page.evaluate(() => seek(state.samples.t[state.samples.t.length - 1] * 0.4));
  await page.screenshot({ path: path.join(shots, "serve-replan.png") });
  await page.close();

  // Downloads: the scene, plan.json and the trajectory's CSV.
  const fetchDownload = async (pg, button, name) => {
    const dir = mkdtempSync(path.join(tmpdir(), "vam-downloads-"));
    scratch.push(dir);
    const session = await pg.createCDPSession();
    await session.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: dir });
    await pg.click(button);
    const f = path.join(dir, name);
    for (let k = 0; k < 50 && !existsSync(f); k++) await sleep(100);
    return existsSync(f) ? readFileSync(f, "utf8") : null;
  };

  // The table-top geometry has a dynamics object: the plan's torques are plotted with
  // the actuators' limit.
  const [dyn, dynUrl] = serve("--geometry", tabletop);
  try {
    const tp = await browser.newPage();
    await tp.setViewport({ width: 1240, height: 760 });
    tp.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    tp.on("pageerror", (e) => errors.push(e.message));
    await tp.goto(await dynUrl, { waitUntil: "networkidle0" });
    await tp.waitForSelector("body[data-ready='1']");
    await tp.$eval("#start", (e) => { e.value = "4.2, 0.25, 10"; });
    await tp.$eval("#goal", (e) => { e.value = "7.65, 3.6, 10"; });
    // Under the parallelogram drive a delta-driven leg's joint column is its motor angle
    // theta_i, the direction of B_iC_i (docs/conventions.md section 7), here from the posture.
    await tp.evaluate(() => { state.mode = 8; updatePose(state.p, state.phi); });
    await tp.waitForFunction(() => document.querySelector("#modes tr.shown td:first-child")?.textContent === "8");
    const motor = await tp.evaluate(async () => {
      const doc = await api("/api/indices", { poses: [[state.p[0], state.p[1], state.phi]], mode: 0 });
      const { b, c } = doc.posture[0];
      const theta = [0, 1, 2].map((i) => Math.atan2(c[i][1] - b[i][1], c[i][0] - b[i][0]) * 180 / Math.PI);
      const row = document.querySelectorAll("#modes tbody tr")[7];
      return { theta, drives: row.cells[1].textContent, cell: row.cells[5].textContent };
    });
    const shownTheta = motor.cell.split(",").map(Number);
    check(motor.drives === "θθθ" && shownTheta.length === 3 && shownTheta.every((v, i) => Math.abs(v - motor.theta[i]) < 0.051),
      `mode 8 under the parallelogram drive shows the motor angles θ (${motor.drives}: ${motor.cell}; ${motor.theta})`);
    await tp.click("#plan");
    await tp.waitForFunction(() => /switch/.test(document.getElementById("plan-result").textContent) ||
      document.getElementById("status").className === "error", { timeout: 60000 });
    check((await tp.$eval("#plot-torques", (e) => e.querySelectorAll("polyline").length)) === 3,
      `the torque plot with dynamics: ${await tp.$eval("#status", (e) => e.textContent)}`);
    check(/limit/.test(await tp.$eval("#plot-torques", (e) => e.textContent)), "the torque plot names the limit");
    const peak = await tp.evaluate(() => Math.max(...state.samples.torque.flat().map(Math.abs)));
    const reported = await tp.evaluate(() => Math.max(...state.plan.trajectory.max_abs_torque));
    check(peak > 0 && peak <= reported + 1e-12, `plotted torques within the reported peak (${peak}, ${reported})`);
    await checkPlots(tp, ["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"], "the table-top");
    // The limit is drawn, or the title says it is off the scale; the note gives the
    // margin, the least of limit - peak over the actuators; the axis is the data's
    // (its largest tick at most twice the larger of the peak and a drawn limit).
    const torque = await tp.evaluate(() => {
      const g = document.getElementById("plot-torques");
      return { limits: [...g.querySelectorAll("line.limit")].length, title: g.querySelector(".title").textContent,
        note: g.querySelector(".note").textContent, ticks: [...g.querySelectorAll("text.tick.y")].map((t) => Number(t.textContent)),
        max: state.limits.max_torque, tau: state.samples.torque };
    });
    const limitOf = (i) => (Array.isArray(torque.max) ? torque.max[i] : torque.max);
    const margin = Math.min(...[0, 1, 2].map((i) => limitOf(i) - Math.max(...torque.tau.map((r) => Math.abs(r[i])))));
    const shownMargin = Number((torque.note.match(/margin (-?[\d.e-]+)/) || [])[1]);
    check(Math.abs(shownMargin - margin) <= 0.005 * Math.abs(margin) + 1e-9, `the torque note gives the margin ${margin}: "${torque.note}"`);
    const drawn = torque.limits > 0;
    check(drawn ? torque.limits >= 2 : /off the scale/.test(torque.title), `the torque limit is drawn or placed: "${torque.title}"`);
    const top = Math.max(...torque.ticks.map(Math.abs)), scaleOf = Math.max(peak, drawn ? Math.max(limitOf(0), limitOf(1), limitOf(2)) : 0);
    check(top <= 2 * scaleOf && top >= peak * 0.5, `the torque axis (to ${top}) is the data's (peak ${peak})`);
    await tp.evaluate(() => seek(state.samples.t[state.samples.t.length - 1] / 2));
    await tp.screenshot({ path: path.join(shots, "serve-torques.png") });
    await tp.close();  // before its server stops: a request still on its way would be refused
  } finally {
    dyn.kill("SIGTERM");
  }
  check((await exited(dyn)) === 0, "the table-top server exits 0");

  // On a prepared roadmap (no scene): the page's plan is the roadmap's query.
  const rmDir = mkdtempSync(path.join(tmpdir(), "vam-roadmap-"));
  scratch.push(rmDir);
  const rmFile = path.join(rmDir, "rm.bin");
  const built = spawnSync(process.argv[2], ["roadmap", "build", "--quiet", "--samples", "3000", "--out", rmFile]);
  check(built.status === 0, `vam roadmap build: ${built.stderr}`);
  const [rms, rmUrl] = serve("--roadmap", rmFile);
  try {
    const rp = await browser.newPage();
    rp.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    rp.on("pageerror", (e) => errors.push(e.message));
    await rp.goto(await rmUrl, { waitUntil: "networkidle0" });
    await rp.waitForSelector("body[data-ready='1']");
    await rp.$eval("#start", (e) => { e.value = "4.2, 0.25, 10"; });
    await rp.$eval("#goal", (e) => { e.value = "7.65, 3.6, 10"; });
    await rp.click("#plan");
    await rp.waitForFunction(() => Number(document.body.dataset.plans) > 0, { timeout: 60000 });
    const planned = await rp.evaluate(() => [state.plan && state.plan.planner, state.plan && state.plan.status,
      document.getElementById("status").textContent]);
    check(planned[0] === "roadmap" && planned[1] === "solved", `the page plans on the roadmap: ${planned}`);
    // An edited scene cannot be planned on the roadmap: the page says so and offers the reset.
    await rp.evaluate(() => { state.scene.obstacles.push({ circle: { center: [1, 8], radius: 0.3 } }); sceneChanged(); });
    const blocked = await rp.evaluate(() => [document.getElementById("plan").disabled, document.getElementById("scene-note").textContent]);
    check(blocked[0] && /roadmap/.test(blocked[1]), `an edited scene under --roadmap: the page says why it cannot plan (${blocked})`);
    await rp.click("#reset-scene");
    await rp.waitForFunction(() => !document.getElementById("plan").disabled && state.scene.obstacles.length === 0);
    const again = await rp.evaluate(() => Number(document.body.dataset.plans));
    await rp.click("#plan");
    await rp.waitForFunction((n) => Number(document.body.dataset.plans) > n, { timeout: 60000 }, again);
    check(await rp.evaluate(() => state.plan && state.plan.status === "solved"), "after the reset the roadmap plans again");
    await rp.close();
  } finally {
    rms.kill("SIGTERM");
  }
  check((await exited(rms)) === 0, "the roadmap server exits 0");

  // The plan options at 1024 x 768: a control per option of the server's table; a plan
  // with the CLI's options set gives the plan and trajectory of `vam plan`, downloaded;
  // the plots lie above the fold; a failed plan clears the old one.
  const op = await browser.newPage();
  await op.setViewport({ width: 1024, height: 768 });
  // The one refusal asked for below (an unreachable goal) is logged by Chromium as a failed load.
  let refusalExpected = false;
  op.on("console", (m) => {
    if (m.type() === "error" && !(refusalExpected && /status of 400/.test(m.text()))) errors.push(m.text());
  });
  op.on("pageerror", (e) => errors.push(e.message));
  await op.goto(url, { waitUntil: "networkidle0" });
  await op.waitForSelector("body[data-ready='1']");
  const legend = await op.$$eval("#legend .swatch[data-n]", (s) => s.map((e) => e.textContent).join(""));
  check(legend === "012345678", `the legend keys every count of valid modes: ${legend}`);
  const optionTable = await op.evaluate(() => api("/api/options"));
  const keys = optionTable.options.map((o) => o.key).filter((k) => !["start", "goal", "scene"].includes(k));
  const missing = await op.evaluate((k) => k.filter((key) => !document.getElementById("opt-" + key)), keys);
  check(keys.length >= 15 && missing.length === 0, `a control for each of the server's ${keys.length} plan options (missing ${missing})`);
  const cliOptions = { iterations: "3000", max_joint_velocity: "20", switch_duration: "0.3", payload: "0.5, 0, 0" };
  for (const [k, v] of Object.entries(cliOptions)) await op.$eval(`#opt-${k}`, (e, v) => { e.value = v; }, v);
  await op.$$eval("#opt-modes input", (b) => b.forEach((e) => { e.checked = Number(e.value) > 2; }));
  await op.$eval("#start", (e) => { e.value = "4.2, 0.25, 10"; e.dispatchEvent(new Event("input")); });
  await op.$eval("#goal", (e) => { e.value = "7.65, 3.6, 10"; e.dispatchEvent(new Event("input")); });
  const bodies = [];
  op.on("request", (r) => { if (r.url().endsWith("/api/plan")) bodies.push(JSON.parse(r.postData())); });
  await op.click("#plan");
  await op.waitForFunction(() => Number(document.body.dataset.plans) > 0, { timeout: 60000 });
  const sentPlan = bodies[0] || {};
  check(sentPlan.iterations === 3000 && sentPlan.max_joint_velocity === 20 && sentPlan.switch_duration === 0.3 &&
    JSON.stringify(sentPlan.payload) === "[0.5,0,0]" && JSON.stringify(sentPlan.modes) === "[3,4,5,6,7,8]",
    `the plan request carries the options set: ${JSON.stringify(sentPlan)}`);
  const got = await op.evaluate(() => [state.plan.status, state.plan.trajectory && state.plan.trajectory.limits,
    state.plan.waypoints.map((w) => w.mode), document.getElementById("status").textContent]);
  check(got[0] === "solved" && got[1].max_velocity_deg_s === 20 && got[1].switch_duration_s === 0.3 && got[2].every((m) => m > 2),
    `the plan follows the options: ${JSON.stringify(got)}`);
  await checkPlots(op, ["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"], "with a payload");
  const fold = await op.evaluate(() => [window.innerHeight, ...["plot-kappa", "plot-psi", "plot-speeds", "plot-torques"]
    .map((id) => document.getElementById(id).getBoundingClientRect().bottom)]);
  check(fold.slice(1).every((b) => b > 0 && b <= fold[0]), `the plots lie above the fold at 1024 x 768: ${fold}`);
  await op.evaluate(() => seek(state.samples.t[state.samples.t.length - 1] * 0.3));
  await op.screenshot({ path: path.join(shots, "serve-options.png") });
  const planText = await fetchDownload(op, "#download-plan", "plan.json");
  const csvText = await fetchDownload(op, "#download-csv", "trajectory.csv");
  check(planText !== null && csvText !== null, "plan.json and the trajectory CSV download");
  const cliDir = mkdtempSync(path.join(tmpdir(), "vam-cli-"));
  scratch.push(cliDir);
  const cliPlan = spawnSync(process.argv[2], ["plan", "--start", "4.2,0.25,10", "--goal", "7.65,3.6,10", "--iterations", "3000",
    "--max-joint-velocity", "20", "--switch-duration", "0.3", "--payload", "0.5,0,0", "--modes", "3,4,5,6,7,8",
    "--out", path.join(cliDir, "plan.json"), "--trajectory", path.join(cliDir, "t.csv")]);
  check(cliPlan.status === 0, `vam plan with the same options: ${cliPlan.stderr}`);
  if (planText && csvText && cliPlan.status === 0) {
    const [mine, theirs] = [JSON.parse(planText), JSON.parse(readFileSync(path.join(cliDir, "plan.json"), "utf8"))];
    const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));
    check(near(mine.cost, theirs.cost) && mine.switches === theirs.switches && mine.waypoints.length === theirs.waypoints.length &&
      mine.waypoints.every((w, i) => w.mode === theirs.waypoints[i].mode && near(w.x, theirs.waypoints[i].x) && near(w.y, theirs.waypoints[i].y)),
      `the downloaded plan.json is vam plan's (cost ${mine.cost} vs ${theirs.cost})`);
    check(near(mine.trajectory.duration_s, theirs.trajectory.duration_s), "and its trajectory's duration");
    const rows = (text) => { const [head, ...lines] = text.trim().split("\n"); return [head.split(","), lines.map((l) => l.split(",").map(Number))]; };
    const [h1, r1] = rows(csvText), [h2, r2] = rows(readFileSync(path.join(cliDir, "t.csv"), "utf8"));
    const stride = Math.floor(r2.length / 600) + 1;
    const kept = r2.filter((_, i) => i % stride === 0 || i === r2.length - 1);
    const shared = h1.filter((c) => h2.includes(c));
    const differ = [];
    r1.forEach((row, i) => shared.forEach((c) => {
      const [a, b] = [row[h1.indexOf(c)], kept[i] ? kept[i][h2.indexOf(c)] : NaN];
      if (!(Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b)))) differ.push(`${i}.${c}: ${a} vs ${b}`);
    }));
    check(shared.length >= 11 && shared.includes("tau1") && r1.length === kept.length && differ.length === 0,
      `the CSV's ${shared.length} columns are vam plan --trajectory's at every ${stride}th row (${r1.length} rows; ${differ.slice(0, 3)})`);
  }
  // A failed plan clears the one before: no path, no plots, no player.
  await op.$eval("#goal", (e) => { e.value = "100, 100, 10"; e.dispatchEvent(new Event("input")); });
  refusalExpected = true;
  await op.click("#plan");
  await op.waitForFunction(() => Number(document.body.dataset.plans) > 1, { timeout: 60000 });
  const cleared = await op.evaluate(() => [document.getElementById("status").className,
    document.querySelectorAll("#path > *").length, document.querySelectorAll(".plot polyline").length,
    document.getElementById("play").disabled, document.getElementById("download-csv").disabled, state.samples]);
  check(cleared[0] === "error" && cleared[1] === 0 && cleared[2] === 0 && cleared[3] && cleared[4] && cleared[5] === null,
    `a failed plan clears the old path, plots and player: ${JSON.stringify(cleared)}`);
  await op.close();
} finally {
  await browser.close();
  server.kill("SIGTERM");
  for (const d of scratch) rmSync(d, { recursive: true, force: true });
}
const code = await exited(server);
check(code === 0, `vam serve exits 0 on SIGTERM (got ${code})`);
check(errors.length === 0, `no console error: ${errors.join("; ")}`);
process.exit(tally.finish(`; screenshots in ${shots}`));
