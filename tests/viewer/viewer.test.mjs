// Browser tests of the viewer: headless Debian Chromium driven by playwright-core.
//
//   node --test tests/viewer/              (generates its own recordings)
//   DYSON_TEST_RECORDING=run.dysonrec DYSON_TEST_TRACE=run.csv node --test tests/viewer/
//   node tests/viewer/viewer.test.mjs --recording run.dysonrec --trace run.csv
// The recording should be a training run (several iterations) and the trace a CSV
// `iteration,time,<signals>` or `time,<signals>` written with the same signals, full precision.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, writeFileSync, mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import {
  buildViewer,
  serve,
  launch,
  openViewer,
  makeRecording,
  parseForTest,
  readTrace,
  viewerDir,
} from "./harness.mjs";

const argOf = (name) => {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : undefined;
};

let recordingPath = argOf("--recording") || process.env.DYSON_TEST_RECORDING;
let tracePath = argOf("--trace") || process.env.DYSON_TEST_TRACE;
if (!recordingPath) {
  recordingPath = makeRecording("pendulum.dysonrec", [
    "--iterations",
    "3",
    "--no-last-end",
  ]);
  tracePath = recordingPath.replace(/\.dysonrec$/, ".csv");
  makeRecording("again.dysonrec", [
    "--iterations",
    "3",
    "--no-last-end",
    "--out",
    recordingPath,
    "--trace",
    tracePath,
  ]);
}
const parsed = parseForTest(recordingPath);
const scratch = mkdtempSync(join(tmpdir(), "dyson-viewer-test-"));
const bytes = readFileSync(recordingPath);

// Variants of the recording: truncated in the middle of a frame, a future version, bad magic.
const frameRecord = 8 + parsed.header.frame_bytes;
const truncatedPath = join(scratch, "truncated.dysonrec");
writeFileSync(
  truncatedPath,
  bytes.subarray(0, bytes.length - Math.floor(frameRecord * 2.5)),
);
const futurePath = join(scratch, "future.dysonrec");
const future = Buffer.from(bytes);
future.writeUInt32LE(2, 8);
writeFileSync(futurePath, future);
const magicPath = join(scratch, "magic.dysonrec");
const magic = Buffer.from(bytes);
magic.write("NOTDYSON", 0, "latin1");
writeFileSync(magicPath, magic);

// A variant whose first real signal stays 0 and second stays 2.5 in every frame.
const realSignals = parsed.header.signals
  .map((s, i) => [s, i])
  .filter(([s]) => s.type === "real")
  .map(([s, i]) => ({ name: s.name, index: i }));
const constantSignals = realSignals
  .slice(0, 2)
  .map((s, k) => ({ ...s, value: [0, 2.5][k] }));
const constantPath = join(scratch, "constant.dysonrec");
const constant = Buffer.from(bytes);
{
  const signalOffset =
    Math.ceil((16 + 4 * (7 * parsed.B + 8 * parsed.C + parsed.Q)) / 8) * 8;
  let o = 16 + constant.readUInt32LE(12);
  while (o + 8 <= constant.length) {
    const tag = constant.readUInt32LE(o);
    const length = constant.readUInt32LE(o + 4);
    if (o + 8 + length > constant.length) break;
    if (tag === 1) {
      for (const s of constantSignals)
        constant.writeDoubleLE(s.value, o + 8 + signalOffset + 8 * s.index);
    }
    o += 8 + length;
  }
}
writeFileSync(constantPath, constant);

let dist;
let server;
let browser;
let page;

before(async () => {
  dist = buildViewer();
  server = await serve(dist, {
    "/recording.dysonrec": recordingPath,
    "/truncated.dysonrec": truncatedPath,
    "/future.dysonrec": futurePath,
    "/magic.dysonrec": magicPath,
    "/constant.dysonrec": constantPath,
  });
  browser = await launch();
  const opened = await openViewer(browser, `${server.url}/`);
  assert.equal(
    opened.error,
    null,
    `viewer failed to open the recording: ${opened.error}`,
  );
  page = opened.page;
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

/** Frames of iteration k in the independently parsed file. */
const framesOf = (k) => parsed.frames.filter((f) => f.iteration === k);
const iterationNumbers = [...new Set(parsed.frames.map((f) => f.iteration))];

/** RGBA of the canvas at CSS pixel (x, y), and the whole canvas' luminance variance. */
async function pixels(points) {
  return page.evaluate((pts) => {
    const c = document.getElementById("view");
    const t = document.createElement("canvas");
    t.width = c.width;
    t.height = c.height;
    const ctx = t.getContext("2d");
    ctx.drawImage(c, 0, 0);
    const sx = c.width / c.clientWidth;
    const sy = c.height / c.clientHeight;
    const img = ctx.getImageData(0, 0, t.width, t.height).data;
    let sum = 0;
    let sum2 = 0;
    const n = img.length / 4;
    for (let i = 0; i < img.length; i += 4) {
      const l = 0.299 * img[i] + 0.587 * img[i + 1] + 0.114 * img[i + 2];
      sum += l;
      sum2 += l * l;
    }
    const at = pts.map(([x, y]) => {
      const i = (Math.round(y * sy) * t.width + Math.round(x * sx)) * 4;
      return [img[i], img[i + 1], img[i + 2], img[i + 3]];
    });
    return { variance: sum2 / n - (sum / n) ** 2, at };
  }, points);
}

test("info lists the bodies, signals and iterations of the file", async () => {
  const info = await page.evaluate(() => window.dysonViewer.info());
  assert.deepEqual(
    info.bodies,
    parsed.header.bodies.map((b) => b.name),
  );
  assert.deepEqual(
    info.signals,
    parsed.header.signals.map((s) => s.name),
  );
  assert.equal(info.frames, parsed.frames.length);
  assert.deepEqual(
    info.iterations.map((it) => it.iteration),
    iterationNumbers,
  );
  assert.equal(info.truncated, null);
});

test("the canvas is not blank", async () => {
  await page.evaluate(() => window.dysonViewer.seek(0.5));
  const { variance } = await pixels([]);
  assert.ok(variance > 20, `canvas luminance variance ${variance}`);
});

test("a body is drawn where the recording puts it", async () => {
  const k = iterationNumbers[iterationNumbers.length > 1 ? 1 : 0];
  const frames = framesOf(k);
  const frame = frames[Math.floor(frames.length / 3)];
  const body = parsed.header.bodies[0].name;
  await page.evaluate(
    ([k, t]) => {
      window.dysonViewer.setIteration(k);
      window.dysonViewer.setCamera("follow");
      window.dysonViewer.seek(t);
    },
    [k, frame.time],
  );
  const { projection, view, width, height } = await page.evaluate(() =>
    window.dysonViewer.camera(),
  );
  const [x, y, z] = frame.pose(0);
  // clip = P V [x y z 1], matrices column-major.
  const mul = (m, v) =>
    [0, 1, 2, 3].map(
      (r) => m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3],
    );
  const clip = mul(projection, mul(view, [x, y, z, 1]));
  const mine = {
    x: ((clip[0] / clip[3] + 1) / 2) * width,
    y: ((1 - clip[1] / clip[3]) / 2) * height,
  };
  const theirs = await page.evaluate(
    (b) => window.dysonViewer.projectBody(b),
    body,
  );
  assert.ok(
    Math.abs(mine.x - theirs.x) < 0.5 && Math.abs(mine.y - theirs.y) < 0.5,
    `${JSON.stringify({ mine, theirs })}`,
  );
  assert.ok(
    mine.x > 0 && mine.x < width && mine.y > 0 && mine.y < height,
    "body is on screen",
  );
  // The pixel at the centre of the body's first visual changes when the body is hidden: it is
  // really drawn there. (Not at the origin: the pendulum's hinge hides the rod's origin.)
  const visual = parsed.header.visuals.find((v) => v.body === 0);
  const o = visual?.origin?.xyz || [0, 0, 0];
  const [qx, qy, qz, qw] = frame.pose(0).slice(3, 7);
  // v + 2 w (q x v) + 2 q x (q x v), q the quaternion's vector part.
  const cross = (a, b) => [
    a[1] * b[2] - a[2] * b[1],
    a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0],
  ];
  const u = cross([qx, qy, qz], o);
  const uu = cross([qx, qy, qz], u);
  const centre = [0, 1, 2].map(
    (i) => [x, y, z][i] + o[i] + 2 * qw * u[i] + 2 * uu[i],
  );
  const c = mul(projection, mul(view, [...centre, 1]));
  const at = [
    ((c[0] / c[3] + 1) / 2) * width,
    ((1 - c[1] / c[3]) / 2) * height,
  ];
  const shown = (await pixels([at])).at[0];
  await page.evaluate((b) => window.dysonViewer.setBodyVisible(b, false), body);
  const hidden = (await pixels([at])).at[0];
  await page.evaluate((b) => window.dysonViewer.setBodyVisible(b, true), body);
  const diff =
    Math.abs(shown[0] - hidden[0]) +
    Math.abs(shown[1] - hidden[1]) +
    Math.abs(shown[2] - hidden[2]);
  assert.ok(diff > 30, `pixel with body ${shown}, without ${hidden}`);
});

test("the camera frames the robot in the follow, fixed and top views", async () => {
  const k = iterationNumbers[0];
  for (const mode of ["follow", "fixed", "top"]) {
    const r = await page.evaluate(
      ([k, mode]) => {
        const api = window.dysonViewer;
        api.setIteration(k);
        api.setCamera(mode);
        const v = api._viewer();
        const f = v.playback.iterationInfo.start_frame;
        const xs = [];
        const ys = [];
        for (const p of v.robotPoints(f)) {
          const s = v.project(p);
          xs.push(s.x);
          ys.push(s.y);
        }
        const { width, height } = api.camera();
        return {
          left: Math.min(...xs) / width,
          right: Math.max(...xs) / width,
          top: Math.min(...ys) / height,
          bottom: Math.max(...ys) / height,
        };
      },
      [k, mode],
    );
    const msg = `${mode}: ${JSON.stringify(r)}`;
    // All of the robot on screen, and not a speck: at least a fifth of the frame's width or
    // height in the three-quarter views (the top view shows at least 3 m of ground).
    assert.ok(r.left >= 0 && r.right <= 1 && r.top >= 0 && r.bottom <= 1, msg);
    const fill = Math.max(r.right - r.left, r.bottom - r.top);
    assert.ok(fill > (mode === "top" ? 0.02 : 0.2), msg);
    assert.ok(fill < 0.9, msg);
  }
  await page.evaluate(() => window.dysonViewer.setCamera("follow"));
});

test("scrubbing to a time shows the recorded values in the readout", async () => {
  for (const k of iterationNumbers) {
    const frames = framesOf(k);
    for (const index of [0, Math.floor(frames.length / 2), frames.length - 1]) {
      const frame = frames[index];
      const next = frames[index + 1];
      // Exactly at the frame, and between it and the next one: both show this frame's values.
      const times = [
        frame.time,
        next ? (frame.time + next.time) / 2 : frame.time,
      ];
      for (const t of times) {
        for (const b of [0, parsed.B - 1]) {
          const r = await page.evaluate(
            ([k, t, body]) => {
              window.dysonViewer.setIteration(k);
              window.dysonViewer.selectBody(body);
              window.dysonViewer.seek(t);
              return window.dysonViewer.readout();
            },
            [k, t, parsed.header.bodies[b].name],
          );
          const pose = frame.pose(b);
          assert.equal(r.time, frame.time);
          assert.equal(r.body, parsed.header.bodies[b].name);
          assert.deepEqual(r.position, pose.slice(0, 3));
          assert.deepEqual(r.quaternion, pose.slice(3, 7));
          for (const j of parsed.header.joints) {
            const expected = Array.from({ length: j.nq }, (_, i) =>
              frame.q(j.q_index + i),
            );
            assert.deepEqual(
              r.joints[j.name],
              expected,
              `joint ${j.name} at t = ${t}`,
            );
          }
        }
      }
    }
  }
});

test(
  "the plot at the cursor shows the trace value at that time",
  { skip: !tracePath },
  async () => {
    const trace = readTrace(tracePath);
    const hasIteration = trace.columns[0] === "iteration";
    const timeCol = hasIteration ? 1 : 0;
    const names = parsed.header.signals.map((s) => s.name);
    let compared = 0;
    for (const k of iterationNumbers) {
      const rows = trace.rows.filter((r) => !hasIteration || r[0] === k);
      const rowAt = new Map(rows.map((r) => [r[timeCol], r]));
      const frames = framesOf(k);
      // Frames are taken at step times, so a trace written every step (or every nth step, as
      // the hopper's training trace is) has rows at exactly some frames' times: compare at the
      // first, middle and last of those (and between each and the next frame).
      const matching = frames
        .map((f, index) => index)
        .filter((index) => rowAt.has(frames[index].time));
      const picks = [
        ...new Set([
          matching[0],
          matching[Math.floor(matching.length / 2)],
          matching[matching.length - 1],
        ]),
      ].filter((index) => index !== undefined);
      for (const index of picks) {
        const frame = frames[index];
        const row = rowAt.get(frame.time);
        const next = frames[index + 1];
        for (const t of [
          frame.time,
          next ? (frame.time + next.time) / 2 : frame.time,
        ]) {
          const columns = [...trace.columns.entries()].filter(
            ([c, name]) => c > timeCol && names.includes(name),
          );
          const values = await page.evaluate(
            ([k, t, list]) => {
              window.dysonViewer.setIteration(k);
              window.dysonViewer.seek(t);
              return list.map((name) => window.dysonViewer.plotValueAt(name));
            },
            [k, t, columns.map(([, name]) => name)],
          );
          for (const [i, [c, name]] of columns.entries()) {
            assert.equal(
              values[i],
              row[c],
              `${name} at iteration ${k}, t = ${t}`,
            );
            assert.equal(values[i], frame.signal(names.indexOf(name)));
            compared++;
          }
        }
      }
      assert.ok(picks.length > 0, `no frame of iteration ${k} is in the trace`);
    }
    assert.ok(compared > 0, "no frame time matched a trace row");
  },
);

test(
  "the iteration chart lists every iteration",
  { skip: !parsed.header.training },
  async () => {
    const chart = await page.evaluate(() =>
      window.dysonViewer.iterationChart(),
    );
    assert.deepEqual(
      chart.map((c) => c.iteration),
      iterationNumbers,
    );
    for (const c of chart)
      assert.ok(
        c.duration > 0,
        `iteration ${c.iteration} duration ${c.duration}`,
      );
    // The last iteration of the generated run has no iteration-end record: its last frame's time.
    const last = framesOf(iterationNumbers[iterationNumbers.length - 1]);
    const lastChart = chart[chart.length - 1];
    assert.ok(lastChart.duration >= last[last.length - 1].time - 1e-9);
  },
);

test("query parameters choose the iteration, time and camera", async () => {
  const k = iterationNumbers[iterationNumbers.length - 1];
  const t = framesOf(k)[5].time;
  const { page: p, error } = await openViewer(
    browser,
    `${server.url}/?iteration=${k}&t=${t}&camera=top`,
  );
  assert.equal(error, null);
  const state = await p.evaluate(() => window.dysonViewer.state());
  assert.equal(state.iteration, k);
  assert.equal(state.time, t);
  assert.equal(state.camera, "top");
  await p.close();
});

test("movie mode shows only the canvas, filling the window", async () => {
  const { page: p, error } = await openViewer(
    browser,
    `${server.url}/?movie=1`,
    { width: 640, height: 360 },
  );
  assert.equal(error, null);
  const box = await p.evaluate(() => {
    const r = document.getElementById("view").getBoundingClientRect();
    return {
      w: r.width,
      h: r.height,
      toolbar: getComputedStyle(document.getElementById("toolbar")).display,
    };
  });
  assert.deepEqual(box, { w: 640, h: 360, toolbar: "none" });
  await p.evaluate(() => window.dysonViewer.setCaption("iteration 2"));
  assert.equal(await p.textContent("#caption"), "iteration 2");
  await p.close();
});

test(
  "the plot of a constant signal spans a small range around it",
  { skip: constantSignals.length === 0 },
  async () => {
    const check = parseForTest(constantPath);
    for (const s of constantSignals) {
      assert.ok(check.frames.every((f) => f.signal(s.index) === s.value));
    }
    const { page: p, error } = await openViewer(
      browser,
      `${server.url}/?recording=constant.dysonrec`,
    );
    assert.equal(error, null);
    for (const s of constantSignals) {
      const range = await p.evaluate(
        (name) => window.dysonViewer.plotRange(name),
        s.name,
      );
      // Not uPlot's 0 to 100 for a signal at 0 (nor 0 to 5 for one at 2.5): -1 to 1 around
      // 0, the value -+ 10 % otherwise.
      const expected = s.value === 0 ? [-1, 1] : [2.25, 2.75];
      assert.equal(range.length, 2, `${s.name}: ${range}`);
      for (const k of [0, 1]) {
        assert.ok(
          Math.abs(range[k] - expected[k]) < 1e-9,
          `${s.name} = ${s.value}: range ${range}, expected ${expected}`,
        );
      }
    }
    // A signal that varies keeps uPlot's own range: its values, padded.
    const varying = realSignals.find((s) => {
      const values = check.frames
        .filter((f) => f.iteration === check.frames[0].iteration)
        .map((f) => f.signal(s.index));
      return Math.max(...values) - Math.min(...values) > 1e-6;
    });
    if (varying) {
      const values = check.frames
        .filter((f) => f.iteration === check.frames[0].iteration)
        .map((f) => f.signal(varying.index));
      const range = await p.evaluate(
        ([k, name]) => {
          window.dysonViewer.setIteration(k);
          return window.dysonViewer.plotRange(name);
        },
        [check.frames[0].iteration, varying.name],
      );
      assert.ok(
        range[0] <= Math.min(...values) && range[1] >= Math.max(...values),
        `${varying.name}: range ${range}`,
      );
    }
    await p.close();
  },
);

test("a truncated file opens up to its last complete frame, with a notice", async () => {
  const expected = parseForTest(truncatedPath).frames.length;
  assert.ok(expected < parsed.frames.length);
  const { page: p, error } = await openViewer(
    browser,
    `${server.url}/?recording=truncated.dysonrec`,
  );
  assert.equal(error, null);
  const info = await p.evaluate(() => window.dysonViewer.info());
  assert.equal(info.frames, expected);
  assert.ok(info.truncated && info.truncated.bytes > 0);
  assert.match(await p.textContent("#notice"), /truncated/);
  assert.equal(await p.isVisible("#notice"), true);
  await p.close();
});

test("a file of a future version shows a clear error", async () => {
  const { page: p, error } = await openViewer(
    browser,
    `${server.url}/?recording=future.dysonrec`,
  );
  const message =
    "recording version 2 is newer than this viewer (reads version 1)";
  assert.equal(error, message);
  assert.equal(await p.textContent("#error"), message);
  assert.equal(await p.isVisible("#error"), true);
  await p.close();
});

test("a file with another magic is not a Dyson recording", async () => {
  const { page: p, error } = await openViewer(
    browser,
    `${server.url}/?recording=magic.dysonrec`,
  );
  assert.equal(error, "not a Dyson recording");
  assert.equal(await p.textContent("#error"), "not a Dyson recording");
  await p.close();
});

test("the self-contained page (everything inlined) works from a file:// URL", async () => {
  const { inlinePage } = await import(
    pathToFileURL(join(viewerDir, "build.mjs")).href
  );
  const html = inlinePage(
    readFileSync(join(dist, "index.html"), "utf8"),
    readFileSync(join(dist, "viewer.js"), "utf8"),
    readFileSync(join(dist, "viewer.css"), "utf8"),
    bytes,
  );
  const file = join(scratch, "view.html");
  writeFileSync(file, html);
  const {
    page: p,
    error,
    errors,
  } = await openViewer(browser, pathToFileURL(file).href);
  assert.equal(error, null);
  assert.deepEqual(errors, []);
  const info = await p.evaluate(() => window.dysonViewer.info());
  assert.equal(info.frames, parsed.frames.length);
  await p.close();
});
