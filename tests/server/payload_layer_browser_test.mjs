// The payload layer of `vam serve`'s page in a headless Chromium (puppeteer-core): with
// the upright table-top (a torque limit and gravity) the page offers the layer, ticking
// it redraws the map as the payload capacity with its bands named in kg, and unticking
// it brings the valid-mode map back; with the paper's geometry no layer is offered.
// A screenshot goes to $SCREENSHOT_DIR.
// Usage: node payload_layer_browser_test.mjs PATH_TO_VAM. Exit 77 (skipped) without Chromium or puppeteer-core.
import { spawn } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { browserTools, sleep, Tally } from "../browser_support.mjs";

const { puppeteer, chromium, shots } = browserTools();
const tally = new Tally();
const check = (ok, what) => tally.check(ok, what);
async function until(pg, fn, arg, ms = 10000) {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(100)) if (await pg.evaluate(fn, arg)) return true;
  return false;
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
const upright = new URL("../../examples/geometries/tabletop_upright.json", import.meta.url).pathname;
const [withLayer, withUrl] = serve("--geometry", upright);
const [plain, plainUrl] = serve();
const profile = mkdtempSync(path.join(tmpdir(), "vam-chromium-"));
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", `--user-data-dir=${profile}`] });
const errors = [];
try {
  const pg = await browser.newPage();
  await pg.setViewport({ width: 1240, height: 900 });
  pg.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  pg.on("pageerror", (e) => errors.push(e.message));
  await pg.goto(await withUrl, { waitUntil: "networkidle0" });
  check(await until(pg, () => document.getElementById("map").dataset.layer === "modes"), "the valid-mode map is drawn first");
  check(await pg.evaluate(() => !document.getElementById("payload-row").hidden), "the payload layer is offered");
  const modesImage = await pg.evaluate(() => document.getElementById("map").getAttribute("href"));
  await pg.click("#payload-layer");
  check(await until(pg, () => document.getElementById("map").dataset.layer === "payload"), "ticking draws the payload layer");
  const payloadImage = await pg.evaluate(() => document.getElementById("map").getAttribute("href"));
  check(payloadImage !== modesImage, "the payload layer is another picture");
  const legend = await pg.evaluate(() => document.getElementById("payload-legend").textContent);
  check(/kg|–/.test(legend) && (legend.match(/\d/g) || []).length >= 4, `the layer's bands are named: "${legend}"`);
  const label = await pg.evaluate(() => document.getElementById("payload-row").textContent);
  check(label.includes("kg"), `the layer says its unit: "${label}"`);
  await pg.screenshot({ path: path.join(shots, "serve-payload.png") });
  await pg.click("#payload-layer");
  check(await until(pg, () => document.getElementById("map").dataset.layer === "modes"), "unticking brings the valid-mode map back");

  const p2 = await browser.newPage();
  await p2.goto(await plainUrl, { waitUntil: "networkidle0" });
  check(await until(p2, () => document.getElementById("map").dataset.layer === "modes"), "the paper's geometry: the map is drawn");
  check(await p2.evaluate(() => document.getElementById("payload-row").hidden), "the paper's geometry: no payload layer");
  check(errors.length === 0, `console errors: ${errors}`);
} finally {
  await browser.close();
  withLayer.kill("SIGTERM");
  plain.kill("SIGTERM");
  rmSync(profile, { recursive: true, force: true });
}
process.exit(tally.finish(``));
