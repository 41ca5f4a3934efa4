// Test harness: builds the viewer, serves it (and recordings) from a small static server on
// 127.0.0.1, and drives Debian's Chromium (/usr/bin/chromium) headless with playwright-core.
// Never downloads a browser.

import { createServer } from "node:http";
import { mkdtempSync, readFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname, resolve, extname } from "node:path";
import { fileURLToPath } from "node:url";
import { execFileSync } from "node:child_process";
import { createRequire } from "node:module";

const here = dirname(fileURLToPath(import.meta.url));
export const repo = resolve(here, "..", "..");
export const viewerDir = join(repo, "viewer");
const require = createRequire(join(viewerDir, "package.json"));
const { chromium } = require("playwright-core");

export const CHROMIUM = process.env.DYSON_CHROMIUM || "/usr/bin/chromium";
// Flags that give headless Chromium a working WebGL (SwiftShader, software) on this machine.
export const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
  "--ignore-gpu-blocklist",
];

/** Builds the viewer into a temporary folder (or uses DYSON_VIEWER_DIST) and returns it. */
export function buildViewer() {
  if (process.env.DYSON_VIEWER_DIST) return process.env.DYSON_VIEWER_DIST;
  const out = mkdtempSync(join(tmpdir(), "dyson-viewer-"));
  execFileSync(process.execPath, [join(viewerDir, "build.mjs"), "--out", out], {
    stdio: "inherit",
  });
  return out;
}

/** Makes a recording with make_test_recording.mjs; returns its path. */
export function makeRecording(name, args = []) {
  const dir = mkdtempSync(join(tmpdir(), "dyson-rec-"));
  const out = join(dir, name);
  execFileSync(
    process.execPath,
    [join(here, "make_test_recording.mjs"), "--out", out, ...args],
    { stdio: "ignore" },
  );
  return out;
}

const TYPES = {
  ".html": "text/html",
  ".js": "text/javascript",
  ".css": "text/css",
  ".csv": "text/csv",
};

/** Serves `root` plus named extra files ({'/x.dysonrec': path}); resolves to {url, close()}. */
export function serve(root, files = {}) {
  const server = createServer((req, res) => {
    const path = decodeURIComponent(
      new URL(req.url, "http://localhost").pathname,
    );
    const file = files[path] || join(root, path === "/" ? "index.html" : path);
    if (!file.startsWith(root) && !Object.values(files).includes(file)) {
      res.writeHead(403).end();
      return;
    }
    if (!existsSync(file)) {
      res.writeHead(404).end("not found");
      return;
    }
    res.writeHead(200, {
      "content-type": TYPES[extname(file)] || "application/octet-stream",
    });
    res.end(readFileSync(file));
  });
  return new Promise((ok) =>
    server.listen(0, "127.0.0.1", () =>
      ok({
        url: `http://127.0.0.1:${server.address().port}`,
        close: () => new Promise((c) => server.close(c)),
      }),
    ),
  );
}

export async function launch() {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: CHROMIUM_ARGS,
    headless: true,
  });
}

/** Opens the viewer page; waits for window.dysonViewer.ready (returns its error message if any). */
export async function openViewer(
  browser,
  url,
  { width = 1280, height = 800 } = {},
) {
  const page = await browser.newPage({ viewport: { width, height } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url);
  const error = await page.evaluate(() =>
    window.dysonViewer.ready.then(
      () => null,
      (e) => String(e),
    ),
  );
  return { page, error, errors };
}

/** A tiny independent parser of the recording format (docs/recording.md), for checking the page. */
export function parseForTest(path) {
  const buf = readFileSync(path);
  if (buf.toString("latin1", 0, 8) !== "DYSONREC") throw new Error("bad magic");
  const h = buf.readUInt32LE(12);
  const header = JSON.parse(buf.toString("utf8", 16, 16 + h));
  const B = header.bodies.length;
  const C = header.contacts.length;
  const Q = Math.max(0, ...header.joints.map((j) => j.q_index + j.nq));
  const sig = Math.ceil((16 + 4 * (7 * B + 8 * C + Q)) / 8) * 8;
  const frames = [];
  let o = 16 + h;
  while (o + 8 <= buf.length) {
    const tag = buf.readUInt32LE(o);
    const len = buf.readUInt32LE(o + 4);
    if (o + 8 + len > buf.length) break;
    if (tag === 1) {
      const p = o + 8;
      const f32 = (i) => buf.readFloatLE(p + 16 + 4 * i);
      frames.push({
        time: buf.readDoubleLE(p),
        iteration: buf.readUInt32LE(p + 8),
        pose: (b) => Array.from({ length: 7 }, (_, k) => f32(7 * b + k)),
        q: (i) => f32(7 * B + 8 * C + i),
        signal: (s) => buf.readDoubleLE(p + sig + 8 * s),
      });
    }
    o += 8 + len;
  }
  return { header, frames, B, C, Q };
}

/** Reads a trace CSV: {columns, rows: [[numbers]]}. */
export function readTrace(path) {
  const [head, ...lines] = readFileSync(path, "utf8").trim().split("\n");
  return {
    columns: head.split(","),
    rows: lines.map((l) => l.split(",").map(Number)),
  };
}
