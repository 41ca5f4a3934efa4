#!/usr/bin/env node
// Render-speed benchmark (not a pass/fail test): opens a biped-sized recording (default: a
// synthetic 18,000-frame one, 19 bodies, 8 contact points, 40 signals) in headless Chromium and
// prints the load time (navigation to `ready`) and renderStats(600).
//
//   node tests/viewer/render_speed.mjs [--recording FILE] [--width 1280 --height 800] [--movie]
//        [--frames 600] [--query 'quality=fast&shadows=0']   (more page query parameters)

import { statSync } from "node:fs";
import { buildViewer, serve, launch, makeRecording } from "./harness.mjs";

const argOf = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : fallback;
};
const recording =
  argOf("--recording") ||
  makeRecording("biped.dysonrec", [
    "--model",
    "biped",
    "--iterations",
    "1",
    "--frames",
    "18000",
  ]);
const width = Number(argOf("--width", 1280));
const height = Number(argOf("--height", 800));
const movie = process.argv.includes("--movie");
const frames = Number(argOf("--frames", 600));
const query = [movie ? "movie=1" : "", argOf("--query", "")]
  .filter(Boolean)
  .join("&");

const dist = buildViewer();
const server = await serve(dist, { "/recording.dysonrec": recording });
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width, height } });
  const t0 = Date.now();
  await page.goto(`${server.url}/${query ? `?${query}` : ""}`);
  await page.evaluate(() => window.dysonViewer.ready);
  const loadMs = Date.now() - t0;
  const info = await page.evaluate(() => window.dysonViewer.info());
  await page.evaluate(() => window.dysonViewer.pause());
  const stats = await page.evaluate(
    (n) => window.dysonViewer.renderStats(n),
    frames,
  );
  const renderer = await page.evaluate(() => {
    const gl = document.createElement("canvas").getContext("webgl2");
    const ext = gl.getExtension("WEBGL_debug_renderer_info");
    return ext
      ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL)
      : gl.getParameter(gl.RENDERER);
  });
  console.log(
    `recording    ${recording} (${(statSync(recording).size / 1e6).toFixed(1)} MB)`,
  );
  console.log(
    `frames       ${info.frames}, ${info.bodies.length} bodies, ${info.signals.length} signals`,
  );
  console.log(
    `viewport     ${width}x${height}${query ? ` ?${query}` : ""}; drawing buffer ${stats.drawingBuffer.join("x")}`,
  );
  console.log(`quality      ${JSON.stringify(stats.quality)}`);
  console.log(
    `scene        ${stats.drawCalls} draw calls, ${stats.triangles} triangles per frame`,
  );
  console.log(`WebGL        ${renderer}`);
  console.log(
    `load         ${loadMs} ms (navigation to ready: fetch, parse, build, first frame)`,
  );
  const raster = stats.meanMs - stats.cpuMeanMs;
  console.log(
    `render       mean ${stats.meanMs.toFixed(2)} ms, median ${stats.medianMs.toFixed(2)} ms, max ${stats.maxMs.toFixed(2)} ms per frame over ${stats.frames} frames (until the pixels are drawn)`,
  );
  console.log(
    `  page       ${stats.cpuMeanMs.toFixed(2)} ms: scene update ${stats.updateMeanMs.toFixed(2)} ms + three.js render call (WebGL submission) ${stats.submitMeanMs.toFixed(2)} ms`,
  );
  console.log(
    `  GPU        ${raster.toFixed(2)} ms: waiting for the GPU process to rasterise (the rest)`,
  );
} finally {
  await browser.close();
  await server.close();
}
