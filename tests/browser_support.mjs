// What the browser tests share (puppeteer-core driving Debian's Chromium): finding the
// browser and puppeteer-core, or skipping (exit 77) where none is required; the
// screenshot folder; a tally of checks that records each failure and runs on.
import { createRequire } from "node:module";
import { existsSync, mkdirSync } from "node:fs";
import path from "node:path";

/// {puppeteer, chromium, shots}, or the process exits: 77 (skipped) without Chromium
/// (CHROMIUM) or puppeteer-core (NODE_PATH), 1 where a browser is required
/// (VAM_REQUIRE_BROWSER, as the README's test command sets): a missing one is a failure.
export function browserTools() {
  const skip = process.env.VAM_REQUIRE_BROWSER ? 1 : 77;
  const chromium = process.env.CHROMIUM;
  if (!chromium || !existsSync(chromium)) {
    console.log("SKIPPED: Chromium not found (set CHROMIUM)");
    process.exit(skip);
  }
  let puppeteer;
  try {
    puppeteer = createRequire(path.join(process.env.NODE_PATH || ".", "x.js"))("puppeteer-core");
  } catch (e) {
    console.log("SKIPPED: puppeteer-core not installed:", e.message);
    process.exit(skip);
  }
  const shots = process.env.SCREENSHOT_DIR || ".";
  mkdirSync(shots, { recursive: true });
  return { puppeteer, chromium, shots };
}

/// Checks that record a failure and go on, so that one run reports all of them.
export class Tally {
  constructor() { this.count = 0; this.failures = []; }
  check(ok, what) {
    this.count++;
    if (!ok) { this.failures.push(what); console.log("FAIL:", what); }
    return ok;
  }
  /// Prints the tally (and `extra`); the process's exit status.
  finish(extra = "") {
    console.log(`${this.count - this.failures.length} of ${this.count} checks passed${extra}`);
    return this.failures.length ? 1 : 0;
  }
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
