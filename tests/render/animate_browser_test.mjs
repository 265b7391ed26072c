// The `vam plan --animate` page in a headless Chromium (puppeteer-core), as a person sees
// it: a key of the eight modes in the pictures' colours with the one playing marked, a
// playback speed control from 0.1x to 2x that slows the playback by its factor, a marker
// of P on the path of P, a status line that never moves the view, obstacle numbers dark
// on light, axes named with their unit. A screenshot goes to $SCREENSHOT_DIR.
// Usage: node animate_browser_test.mjs PATH_TO_VAM. Exit 77 (skipped) without Chromium or puppeteer-core.
import { spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { browserTools, sleep, Tally } from "../browser_support.mjs";

const { puppeteer, chromium, shots } = browserTools();
const tally = new Tally();
const check = (ok, what) => tally.check(ok, what);

// By sources other than the page: the modes' colours (palette.hpp) and driven joints (Table 1).
const PALETTE = readFileSync(new URL("../../render/include/vam/render/palette.hpp", import.meta.url), "utf8")
  .match(/\{("#[0-9a-f]{6}",?\s*){8}\}/)[0].match(/#[0-9a-f]{6}/g);
const TABLE1 = ["ααα", "ααδ", "αδα", "δαα", "αδδ", "δδα", "δαδ", "δδδ"];
const rgb = (hex) => `rgb(${[1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16)).join(", ")})`;
const luminance = (css) => {
  const [r, g, b] = css.match(/[\d.]+/g).slice(0, 3).map((v) => Number(v) / 255);
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
};

const vam = process.argv[2];
const source = new URL("../../", import.meta.url).pathname;
const work = mkdtempSync(path.join(tmpdir(), "vam-animate-"));
const run = spawnSync(vam, ["plan", "--iterations", "3000", "--scene", path.join(source, "examples/scenes/wall_gap.json"),
  "--out", "p.json", "--trajectory", "t.csv", "--animate", "a.html"], { cwd: work, encoding: "utf8" });
if (run.status !== 0) {
  console.log("FAIL: vam plan:", run.stderr);
  process.exit(1);
}
const rows = readFileSync(path.join(work, "t.csv"), "utf8").trim().split("\n");
const header = rows[0].split(",");
const csv = rows.slice(1).map((r) => Object.fromEntries(r.split(",").map((v, i) => [header[i], Number(v)])));
const duration = csv[csv.length - 1].t;

const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run"] });
try {
  const pg = await browser.newPage();
  await pg.setViewport({ width: 1000, height: 1000 });
  const errors = [];
  pg.on("pageerror", (e) => errors.push(String(e)));
  pg.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  await pg.goto("file://" + path.join(work, "a.html"));
  await sleep(300);

  // The mode key: eight entries, each its mode's colour and driven joints.
  const key = await pg.evaluate(() => [...document.querySelectorAll("#mode-key .mode")].map((e) => ({
    mode: Number(e.dataset.mode), colour: getComputedStyle(e.querySelector(".swatch")).backgroundColor,
    text: e.textContent, on: e.classList.contains("on") })));
  check(key.length === 8, `the mode key has ${key.length} entries`);
  key.forEach((k, n) => {
    check(k.mode === n + 1 && k.colour === rgb(PALETTE[n]), `mode key ${n + 1}: ${k.colour}, not ${PALETTE[n]}`);
    check(k.text.replace(/[^αδ]/g, "") === TABLE1[n], `mode key ${n + 1} names ${k.text}, not ${TABLE1[n]}`);
  });
  check(key.filter((k) => k.on).length === 1, "exactly one mode is marked as playing");

  // The speed control: a range 0.1 .. 2; at 0.1x, one second of real time plays 0.1 s.
  const speed = await pg.evaluate(() => { const s = document.getElementById("speed"); return [s.type, s.min, s.max]; });
  check(speed[0] === "range" && Number(speed[1]) === 0.1 && Number(speed[2]) === 2, `speed control ${speed}`);
  const status = () => pg.evaluate(() => Number(document.getElementById("status").textContent.match(/t = ([0-9.]+) s/)[1]));
  await pg.evaluate(() => { const s = document.getElementById("speed"); s.value = "0.1"; s.dispatchEvent(new Event("input")); });
  // Start from the beginning: the slider seeks, play resumes.
  await pg.evaluate(() => { const s = document.getElementById("slider"); s.value = "0"; s.dispatchEvent(new Event("input")); });
  await pg.click("#play");
  const t0 = await status(), w0 = Date.now();
  const tops = [];
  for (let k = 0; k < 10; k++) {
    await sleep(150);
    tops.push(await pg.evaluate(() => document.getElementById("view").getBoundingClientRect().top));
  }
  const t1 = await status(), elapsed = (Date.now() - w0) / 1000;
  const played = t1 - t0;
  check(played > 0.05 * elapsed && played < 0.2 * elapsed, `at 0.1x, ${played.toFixed(3)} s played in ${elapsed.toFixed(2)} s`);
  check(await pg.evaluate(() => document.getElementById("speed-value").textContent) === "0.1×", "the speed is shown");
  check(new Set(tops).size === 1, `the view moved while playing: ${[...new Set(tops)]}`);

  // At full speed through the whole motion the view never moves either (status width fixed).
  await pg.evaluate(() => { const s = document.getElementById("speed"); s.value = "2"; s.dispatchEvent(new Event("input")); });
  const seen = new Set();
  for (let k = 0; k < 20; k++) {
    await sleep(Math.max(50, duration * 1000 / 2 / 20));
    seen.add(await pg.evaluate(() => document.getElementById("view").getBoundingClientRect().top));
  }
  check(seen.size === 1, `the view moved at 2x: ${[...seen]}`);

  // The marker of P: on the path of P (the CSV's x, y), at the time the status shows.
  await pg.click("#play");  // pause
  await sleep(100);
  const p = await pg.evaluate(() => { const c = document.querySelector(".pmark"); return [Number(c.getAttribute("cx")), Number(c.getAttribute("cy"))]; });
  const shown = await status();
  const near = csv.reduce((a, r) => Math.abs(r.t - shown) < Math.abs(a.t - shown) ? r : a);
  check(Math.hypot(p[0] - near.x, p[1] - near.y) < 0.05, `P marked at (${p}), the CSV at t = ${near.t}: (${near.x}, ${near.y})`);

  // Obstacle numbers: dark text with a light outline.
  const numbers = await pg.evaluate(() => [...document.querySelectorAll(".obstacle-number")].map((e) => {
    const s = getComputedStyle(e);
    return { text: e.textContent, fill: s.fill, stroke: s.stroke };
  }));
  check(numbers.length === 2 && numbers.map((n) => n.text).join() === "1,2", `obstacle numbers ${JSON.stringify(numbers)}`);
  for (const n of numbers) check(luminance(n.fill) < 0.2 && luminance(n.stroke) > 0.9, `obstacle ${n.text}: ${n.fill} on ${n.stroke}`);

  // Axes with their unit (the paper's geometry: its own units), ticks with numbers.
  const axes = await pg.evaluate(() => ({
    labels: [...document.querySelectorAll(".axis-label")].map((e) => e.textContent),
    x: document.querySelectorAll(".xtick").length, y: document.querySelectorAll(".ytick").length }));
  check(axes.labels.join() === "x (geometry units),y (geometry units)", `axis labels ${axes.labels}`);
  check(axes.x >= 3 && axes.y >= 3, `ticks ${axes.x}, ${axes.y}`);
  check(errors.length === 0, `console errors: ${errors}`);
  await pg.screenshot({ path: path.join(shots, "animate.png") });
} finally {
  await browser.close();
  rmSync(work, { recursive: true, force: true });
}
process.exit(tally.finish(``));
