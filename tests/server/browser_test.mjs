// The page of `vam serve` in a headless Chromium (puppeteer-core): it loads, dragging P
// changes the per-mode table, the wheel turns phi, the demonstration query plans with a
// switch, the player plays and the plots (kappa, psi, joint speeds) follow, obstacles
// are added, moved, deleted and downloaded as a scene the program reads, the edited
// scene changes the table and the map (sent with their requests) and a re-plan goes
// around an obstacle; with the table-top geometry (a dynamics object) the torques are
// plotted; no console error appears. Screenshots of each view go to $SCREENSHOT_DIR.
// Usage: node browser_test.mjs PATH_TO_VAM. Exit 77 (skipped) without Chromium or puppeteer-core.
import { spawn, spawnSync } from "node:child_process";
import { createRequire } from "node:module";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";

// Where a browser is required (VAM_REQUIRE_BROWSER, as the test command sets), a missing
// one is a failure, not a skip.
const SKIP = process.env.VAM_REQUIRE_BROWSER ? 1 : 77;
const chromium = process.env.CHROMIUM;
if (!chromium || !existsSync(chromium)) {
  console.log("SKIPPED: Chromium not found (set CHROMIUM)");
  process.exit(SKIP);
}
let puppeteer;
try {
  puppeteer = createRequire(path.join(process.env.NODE_PATH || ".", "x.js"))("puppeteer-core");
} catch (e) {
  console.log("SKIPPED: puppeteer-core not installed:", e.message);
  process.exit(SKIP);
}

const shots = process.env.SCREENSHOT_DIR || ".";
mkdirSync(shots, { recursive: true });
const failures = [];
let checks = 0;
function check(ok, what) {
  checks++;
  if (!ok) { failures.push(what); console.log("FAIL:", what); }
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
    await page.$eval(`#${tool}`, (e, v) => { e.value = v; }, pose.join(", "));
  }
  await page.click("#plan");
  await page.waitForFunction(() => /switch/.test(document.getElementById("plan-result").textContent) ||
    document.getElementById("status").className === "error", { timeout: 60000 });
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
  await page.mouse.move(ox, oy);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(ox + 4 * k, oy);
  await page.mouse.up();
  const moved = await page.$eval("#obstacles circle", (c) => Number(c.getAttribute("cx")));
  check(Math.abs(moved - (ox + 20 - (await page.$eval("#scene", (e) => e.getBoundingClientRect().left)))) < 2,
    "dragging moves the obstacle");
  await page.click("#delete-obstacle");
  check((await count()) === 0, "delete removes the obstacle");
  [ox, oy] = await world([1.5, 7]);
  await page.mouse.click(ox, oy);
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
    check(JSON.parse(readFileSync(file, "utf8")).obstacles.length === 1, "the downloaded scene has the obstacle");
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
  check(sent.some(([u, b]) => u.endsWith("/api/map") && JSON.parse(b).scene.obstacles.length === 2),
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
  await page.$eval("#plan-time", (e) => { e.value = 2; });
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
    await tp.click("#plan");
    await tp.waitForFunction(() => /switch/.test(document.getElementById("plan-result").textContent) ||
      document.getElementById("status").className === "error", { timeout: 60000 });
    check((await tp.$eval("#plot-torques", (e) => e.querySelectorAll("polyline").length)) === 3,
      `the torque plot with dynamics: ${await tp.$eval("#status", (e) => e.textContent)}`);
    check(/limit/.test(await tp.$eval("#plot-torques", (e) => e.textContent)), "the torque plot names the limit");
    const peak = await tp.evaluate(() => Math.max(...state.samples.torque.flat().map(Math.abs)));
    const reported = await tp.evaluate(() => Math.max(...state.plan.trajectory.max_abs_torque));
    check(peak > 0 && peak <= reported + 1e-12, `plotted torques within the reported peak (${peak}, ${reported})`);
    await tp.evaluate(() => seek(state.samples.t[state.samples.t.length - 1] / 2));
    await tp.screenshot({ path: path.join(shots, "serve-torques.png") });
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
  } finally {
    rms.kill("SIGTERM");
  }
  check((await exited(rms)) === 0, "the roadmap server exits 0");
} finally {
  await browser.close();
  server.kill("SIGTERM");
  for (const d of scratch) rmSync(d, { recursive: true, force: true });
}
const code = await exited(server);
check(code === 0, `vam serve exits 0 on SIGTERM (got ${code})`);
check(errors.length === 0, `no console error: ${errors.join("; ")}`);
console.log(`${checks - failures.length} of ${checks} checks passed; screenshots in ${shots}`);
process.exit(failures.length ? 1 : 0);
