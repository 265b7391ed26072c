// The deflection column and the assembly-mode panel of `vam serve`'s page in a headless
// Chromium (puppeteer-core). With the stiff table-top (an elastostatics object) the page
// offers a process wrench, and the table's |(dx, dy)| per mode is the one POST
// /api/indices answers for the current pose (in mm through the geometry's length unit),
// "∞" with an explanation where the server says unbounded. The assembly panel is
// prefilled with the current pose's driven joints (as /api/indices gives them), lists as
// many solutions as POST /api/forward answers, draws each as a ghost whose platform
// points are the server's C_i at that pose, marks the current one, and a click on a ghost
// or a row moves P there. With the paper's geometry (no elastostatics) the wrench and
// the column are hidden. A screenshot goes to $SCREENSHOT_DIR (serve-assembly.png).
// Usage: node page_panels_browser_test.mjs PATH_TO_VAM. Exit 77 (skipped) without Chromium or puppeteer-core.
import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { browserTools, sleep, Tally } from "../browser_support.mjs";

const { puppeteer, chromium, shots } = browserTools();
const tally = new Tally();
const check = (ok, what) => tally.check(ok, what);
// Whether an element takes room on the page (a hidden one is not laid out).
const laidOut = (pg, sel) => pg.$eval(sel, (e) => e.getClientRects().length > 0 && getComputedStyle(e).display !== "none");
async function until(pg, fn, arg, ms = 10000) {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(50)) if (await pg.evaluate(fn, arg)) return true;
  return false;
}
const close = (a, b, tol) => Math.abs(a - b) <= tol * Math.max(1, Math.abs(a), Math.abs(b));

function serve(...extra) {
  const proc = spawn(process.argv[2], ["serve", "--port", "0", ...extra], { stdio: ["ignore", "pipe", "inherit"] });
  const url = new Promise((resolve, reject) => {
    let text = "";
    proc.stdout.on("data", (d) => { text += d; if (text.includes("\n")) resolve(text.trim()); });
    proc.on("exit", (code) => reject(new Error(`vam serve exited with ${code}`)));
  });
  return [proc, url];
}
// The server asked directly, not through the page.
async function post(url, route, body) {
  const r = await fetch(new URL(route, url), { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  return r.json();
}

const stiffFile = new URL("../../examples/geometries/tabletop_stiff.json", import.meta.url).pathname;
const stiffGeometry = JSON.parse(readFileSync(stiffFile, "utf8"));
// Metres per geometry unit, read from the file: elastostatics' length_unit_m, else dynamics'.
const unitM = (stiffGeometry.elastostatics && stiffGeometry.elastostatics.length_unit_m) ||
  (stiffGeometry.dynamics && stiffGeometry.dynamics.length_unit_m);
const [stiff, stiffUrl] = serve("--geometry", stiffFile);
const [plain, plainUrl] = serve();
const profile = mkdtempSync(path.join(tmpdir(), "vam-chromium-"));
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", `--user-data-dir=${profile}`] });
const errors = [];
const pose = (pg) => pg.evaluate(() => [state.p[0], state.p[1], state.phi]);
// The table's deflection cells once the table shows `want` (x, y, phi) under `wrench`.
async function deflectionCells(pg, want, wrench) {
  await until(pg, ([w, f]) => {
    const d = document.getElementById("mechanism").dataset.pose;
    return d === w.join(",") && state.indices && JSON.stringify(processWrench()) === JSON.stringify(f) &&
      document.getElementById("modes").dataset.wrench === JSON.stringify(f) &&
      document.querySelectorAll("#modes tbody td.deflection").length === 8;
  }, [want, wrench]);
  return pg.$$eval("#modes tbody td.deflection", (cells) => cells.map((c) => ({ text: c.textContent, title: c.title,
    value: c.dataset.value === undefined ? null : Number(c.dataset.value) })));
}
async function checkDeflections(pg, url, wrench, what) {
  const p = await pose(pg);
  const cells = await deflectionCells(pg, p, wrench);
  const doc = await post(url, "/api/indices", { poses: [p], mode: 0, process_wrench: wrench });
  const bad = [];
  let finite = 0;
  doc.deflection[0].forEach((d, n) => {
    const c = cells[n];
    if (!c) { bad.push(`mode ${n + 1}: no cell`); return; }
    if (d === null) {
      if (c.text !== "∞" || !/unbounded/.test(c.title)) bad.push(`mode ${n + 1}: "${c.text}" for unbounded`);
      return;
    }
    finite++;
    const mm = Math.hypot(d[0], d[1]) * unitM * 1000;
    if (!(c.value !== null && close(c.value, mm, 1e-12) && close(Number(c.text), mm, 5e-3))) {
      bad.push(`mode ${n + 1}: cell ${c.text} (${c.value}) against ${mm} mm`);
    }
  });
  check(cells.length === 8 && bad.length === 0, `${what}: the deflection column is /api/indices' (${bad.join("; ")})`);
  return finite;
}

try {
  const pg = await browser.newPage();
  await pg.setViewport({ width: 1240, height: 1100 });
  // The one refusal asked for below (a bad reading) is logged by Chromium as a failed load.
  let refusalExpected = false;
  pg.on("console", (m) => {
    if (m.type() === "error" && !(refusalExpected && /status of 400/.test(m.text()))) errors.push(m.text());
  });
  pg.on("pageerror", (e) => errors.push(e.message));
  const url = await stiffUrl;
  await pg.goto(url, { waitUntil: "networkidle0" });
  await pg.waitForSelector("body[data-ready='1']");
  check(await laidOut(pg, "#wrench-row") && await laidOut(pg, "#deflection-head"),
    "with elastostatics: the process wrench and the deflection column are shown");
  const head = await pg.$eval("#deflection-head", (e) => e.textContent);
  check(/mm/.test(head), `the column says its unit: "${head}"`);
  const wrench0 = await pg.evaluate(() => processWrench());
  const finite = await checkDeflections(pg, url, wrench0, "the first pose");
  check(finite > 0, `some mode has a finite deflection at the first pose (${finite})`);

  // Another wrench, typed: the column follows.
  const typed = ["-5", "30", "0.5"];
  for (const [id, v] of [["wrench-fx", typed[0]], ["wrench-fy", typed[1]], ["wrench-mz", typed[2]]]) {
    await pg.$eval("#" + id, (e, v) => { e.value = v; e.dispatchEvent(new Event("input")); }, v);
  }
  await checkDeflections(pg, url, typed.map(Number), "a typed wrench");
  // A moved P.
  await pg.evaluate(() => { state.p = [5.4, 2.2]; updatePose(state.p, state.phi); });
  await checkDeflections(pg, url, typed.map(Number), "a moved P");
  // An unreachable pose: the server says unbounded for every mode, the page "∞".
  await pg.evaluate(() => { state.p = [40, -40]; updatePose(state.p, state.phi); });
  const far = await checkDeflections(pg, url, typed.map(Number), "an unreachable pose");
  check(far === 0, `an unreachable pose has no finite deflection (${far})`);
  // A blank field: no wrench is sent, the cells say so.
  await pg.evaluate(() => { state.p = [5, 2.9]; updatePose(state.p, state.phi); });
  await pg.$eval("#wrench-mz", (e) => { e.value = ""; e.dispatchEvent(new Event("input")); });
  check(await until(pg, () => state.indices && !state.indices.deflection &&
    [...document.querySelectorAll("#modes td.deflection")].every((c) => c.textContent === "–")),
  "a blank wrench field: no deflection asked, none shown");
  await pg.$eval("#wrench-mz", (e) => { e.value = "0"; e.dispatchEvent(new Event("input")); });

  // The assembly panel: prefilled with the current pose's driven joints in the chosen mode.
  for (const mode of [4, 1, 8]) {
    await pg.select("#reading-mode", String(mode));
    const p = await pose(pg);
    const doc = await post(url, "/api/indices", { poses: [p], mode: 0 });
    const drives = ["ααα", "ααδ", "αδα", "δαα", "αδδ", "δδα", "δαδ", "δδδ"][mode - 1];
    const want = [0, 1, 2].map((j) => (drives[j] === "α" ? doc.alpha_deg[0][j] : doc.delta_deg[0][j]));
    const q = await pg.evaluate(() => [1, 2, 3].map((j) => Number(document.getElementById("reading-q" + j).value)));
    check(q.every((v, j) => close(v, want[j], 1e-8)), `mode ${mode}: the readings are the pose's driven joints: ${q} against ${want}`);

    const solves = await pg.evaluate(() => Number(document.body.dataset.solves || 0));
    await pg.click("#reading-solve");
    check(await until(pg, (n) => Number(document.body.dataset.solves || 0) > n, solves), `mode ${mode}: the readings are solved`);
    const fk = await post(url, "/api/forward", { mode, q });
    const shown = await pg.evaluate(() => ({
      rows: document.querySelectorAll("#solutions tbody tr").length,
      current: [...document.querySelectorAll("#solutions tbody tr")].filter((r) => r.classList.contains("current")).length,
      ghosts: [...document.querySelectorAll("#ghosts polygon.ghost")].map((g) => ({
        k: Number(g.dataset.solution), current: g.classList.contains("current"),
        points: g.getAttribute("points").trim().split(" ").map((s) => s.split(",").map(Number)) })),
    }));
    const n = fk.x.length;
    check(n >= 1 && shown.rows === n && shown.ghosts.length === n,
      `mode ${mode}: as many rows (${shown.rows}) and ghosts (${shown.ghosts.length}) as /api/forward's solutions (${n})`);
    check(shown.current === 1 && shown.ghosts.filter((g) => g.current).length === 1, `mode ${mode}: one solution is marked current (${shown.current})`);
    // Each ghost's platform points: the server's C_i at that solution's pose, on screen.
    const postures = await post(url, "/api/indices", { poses: fk.x.map((x, k) => [x, fk.y[k], fk.phi_deg[k]]), mode: 1 });
    const bad = [];
    for (const g of shown.ghosts) {
      const c = postures.posture[g.k] && postures.posture[g.k].c;
      if (!c) { bad.push(`${g.k}: no posture`); continue; }
      const screen = await pg.evaluate((c) => c.map((q) => toScreen(q)), c);
      const err = Math.max(...screen.flatMap((s, i) => [Math.abs(s[0] - g.points[i][0]), Math.abs(s[1] - g.points[i][1])]));
      if (!(err < 1e-6)) bad.push(`${g.k}: ${err} px`);
    }
    check(bad.length === 0, `mode ${mode}: every ghost's platform is the server's C_1C_2C_3 (${bad.join("; ")})`);
  }

  // A click on a ghost other than the current one moves P there: found at the middle of
  // an edge of it that no other ghost covers.
  await pg.select("#reading-mode", "4");
  await pg.evaluate(() => fillReadings());
  const solves = await pg.evaluate(() => Number(document.body.dataset.solves || 0));
  await pg.click("#reading-solve");
  await until(pg, (n) => Number(document.body.dataset.solves || 0) > n, solves);
  await pg.screenshot({ path: path.join(shots, "serve-assembly.png"), clip: { x: 0, y: 0, width: 1240, height: 840 } });
  const spot = await pg.evaluate(() => {
    const view = document.getElementById("scene").getBoundingClientRect();
    // Within the slider's range of φ (±60°), where the page can turn the platform.
    for (const g of document.querySelectorAll("#ghosts polygon.ghost:not(.current)")) {
      if (Math.abs(state.solutions.phi_deg[Number(g.dataset.solution)]) > 60) continue;
      const p = g.getAttribute("points").trim().split(" ").map((s) => s.split(",").map(Number));
      for (let i = 0; i < 3; i++) {
        const [x, y] = [(p[i][0] + p[(i + 1) % 3][0]) / 2, (p[i][1] + p[(i + 1) % 3][1]) / 2];
        if (document.elementFromPoint(view.left + x, view.top + y) === g) return { k: Number(g.dataset.solution), x: view.left + x, y: view.top + y };
      }
    }
    return null;
  });
  const fkCount = await pg.evaluate(() => state.solutions.x.length);
  const others = await pg.evaluate(() => state.solutions.phi_deg.filter((f, k) => Math.abs(f) <= 60 &&
    !document.querySelector(`#ghosts polygon[data-solution="${k}"]`).classList.contains("current")).length);
  if (fkCount > 1 && others > 0) {
    check(spot !== null, "a ghost other than the current one can be clicked");
    if (spot) {
      const want = await pg.evaluate((k) => [state.solutions.x[k], state.solutions.y[k], state.solutions.phi_deg[k]], spot.k);
      await pg.mouse.click(spot.x, spot.y);
      const moved = await until(pg, (w) => document.getElementById("mechanism").dataset.pose === w.join(","), want);
      check(moved, `a click on ghost ${spot.k + 1} moves P to its pose ${want}`);
      const current = await pg.evaluate(() => [...document.querySelectorAll("#ghosts polygon.ghost.current")].map((g) => Number(g.dataset.solution)));
      check(current.length === 1 && current[0] === spot.k, `the clicked ghost is now the current one (${current})`);
    }
  }
  // A click on a row moves P to that row's pose.
  const row = await pg.evaluate(() => {
    const rows = [...document.querySelectorAll("#solutions tbody tr")].filter((r) => Math.abs(state.solutions.phi_deg[Number(r.dataset.solution)]) <= 60);
    return Number((rows.find((r) => !r.classList.contains("current")) || rows[0]).dataset.solution);
  });
  const wantRow = await pg.evaluate((k) => [state.solutions.x[k], state.solutions.y[k], state.solutions.phi_deg[k]], row);
  await pg.click(`#solutions tbody tr[data-solution="${row}"]`);
  check(await until(pg, (w) => document.getElementById("mechanism").dataset.pose === w.join(","), wantRow),
    `a click on row ${row + 1} moves P to its pose ${wantRow}`);
  // A bad reading is refused by the server, named, and clears the list.
  await pg.$eval("#reading-q2", (e) => { e.value = "abc"; });
  const before = await pg.evaluate(() => Number(document.body.dataset.solves || 0));
  refusalExpected = true;
  await pg.click("#reading-solve");
  await until(pg, (n) => Number(document.body.dataset.solves || 0) > n, before);
  const refused = await pg.evaluate(() => [document.getElementById("status").textContent,
    document.querySelectorAll("#solutions tbody tr").length, document.querySelectorAll("#ghosts polygon").length]);
  check(/q\[1\]/.test(refused[0]) && refused[1] === 0 && refused[2] === 0, `a bad reading is refused by name and clears the list: ${refused}`);

  // Without elastostatics: no wrench, no column, nothing asked.
  const p2 = await browser.newPage();
  p2.on("pageerror", (e) => errors.push(e.message));
  const asked = [];
  p2.on("request", (r) => { if (r.url().endsWith("/api/indices")) asked.push(JSON.parse(r.postData())); });
  await p2.goto(await plainUrl, { waitUntil: "networkidle0" });
  await p2.waitForSelector("body[data-ready='1']");
  await until(p2, () => document.querySelectorAll("#modes tbody tr").length === 8);
  const plainView = [!(await laidOut(p2, "#wrench-row")), !(await laidOut(p2, "#deflection-head")),
    await p2.evaluate(() => document.querySelectorAll("#modes td.deflection").length)];
  check(plainView[0] && plainView[1] && plainView[2] === 0, `without elastostatics the wrench and the column are hidden: ${plainView}`);
  check(asked.length > 0 && asked.every((b) => !("process_wrench" in b)), "without elastostatics no process wrench is sent");
  check(errors.length === 0, `console errors: ${errors}`);
} finally {
  await browser.close();
  stiff.kill("SIGTERM");
  plain.kill("SIGTERM");
  rmSync(profile, { recursive: true, force: true });
}
process.exit(tally.finish(``));
