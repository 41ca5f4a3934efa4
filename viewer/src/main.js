// Entry point: loads the recording, builds the viewer, and publishes the JavaScript API.
//
// Where the recording comes from, in order:
//   1. an inline element <script id="dyson-recording" type="application/octet-stream">BASE64</script>
//      (the self-contained page `dyson view --html` writes);
//   2. the URL in the query parameter ?recording=URL (default: recording.dysonrec next to the page).
// Another recording can be opened with the file picker or by dropping it on the page.
//
// Query parameters: camera=follow|fixed|top|course, iteration=K, t=SECONDS, movie=1 (no UI chrome, the
// canvas fills the window, no animation loop: frames are drawn only when the API asks),
// quality=high|fast and its overrides (viewer.js, QUALITY).
//
// window.dysonViewer, for movies and tests:
//   ready                 Promise, resolved when the recording is loaded and the first frame
//                         drawn; rejected with the error message otherwise
//   info()                {system, iterations: [{iteration, start_frame, end_frame (inclusive),
//                         duration, end}], signals: [names], bodies: [names], training, frames,
//                         truncated: null | {bytes}}
//   setIteration(k)       selects iteration k (as numbered in the file) and draws it at t = 0
//   seek(t)               time within the current iteration; draws the frame before returning
//   setCamera(mode)       'follow' | 'fixed' | 'top' | 'course'
//   setCaption(text)      text drawn over the canvas (e.g. "iteration 12"); '' removes it
//   setTrails(list)       trails to draw; items: 'top' (root body's top), 'feet', 'NAME.foot',
//                         'NAME' (a body's origin), or {body: NAME | index, point: [x, y, z]}
//   play(), pause()
//   projectBody(name)     {x, y}: the body origin's position in CSS pixels of the canvas
//   readout()             {time, body, position: [x, y, z], quaternion: [x, y, z, w],
//                         joints: {name: [values]}}: the frame at or before the current time
//   plotValueAt(signal)   the value the plot of that signal shows at the cursor
//   plotRange(signal)     Promise of [min, max]: the y range of that signal's plot
//   iterationChart()      [{iteration, duration}] as the iteration chart shows them
//   renderStats(n)        renders n frames advancing time by 1/60 s; {meanMs, medianMs, maxMs,
//                         updateMeanMs, submitMeanMs, cpuMeanMs, frames, ...} (viewer.js)
//   camera()              {projection: [16], view: [16], width, height}: the camera's matrices
//                         (column-major, as three.js stores them) and the canvas size (CSS px)
//   selectBody(name), setBodyVisible(name, visible), state()   (for tests)

import 'uplot/dist/uPlot.min.css';
import './style.css';
import { parseRecording, decodeBase64 } from './recording.js';
import { Viewer, qualityFrom } from './viewer.js';
import { bindUI } from './ui.js';

const params = new URLSearchParams(location.search);
const movie = params.get('movie') === '1';
if (movie) document.body.classList.add('movie');

let viewer = null;
let unbind = null;
let caption = '';

const $ = (id) => document.getElementById(id);

function showError(message) {
  $('loading').hidden = true;
  $('error').textContent = message;
  $('error').hidden = false;
}

function showNotice(message) {
  $('notice').textContent = message;
  $('notice').hidden = !message;
}

async function fetchRecording() {
  const inline = document.getElementById('dyson-recording');
  if (inline && inline.textContent.trim()) return decodeBase64(inline.textContent);
  const url = params.get('recording') || 'recording.dysonrec';
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`cannot load ${url}: ${e.message}`, { cause: e });
  }
  if (!response.ok) throw new Error(`cannot load ${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

function open(bytes, name, initial = {}) {
  const rec = parseRecording(bytes);
  if (unbind) unbind();
  let renderer = null;
  if (viewer) {
    renderer = viewer.renderer;
    viewer.dispose();
  }
  const dom = {
    canvas: $('view'),
    renderer,
    readout: $('readout'),
    plots: $('plots'),
    iterationsPanel: $('iterations-panel'),
    iterationChart: $('iteration-chart'),
  };
  dom.iterationChart.replaceChildren();
  viewer = new Viewer(rec, dom, { movie, quality: qualityFrom(params) });
  unbind = bindUI(viewer, { onOpenFile: openFile });
  $('error').hidden = true;
  $('loading').hidden = true;
  showNotice(
    rec.truncated
      ? `${name}: the file is truncated: ${rec.truncated.bytes} bytes after the last complete record were ignored (${rec.frameCount} frames).`
      : '',
  );
  if (initial.iteration !== undefined && initial.iteration !== null)
    viewer.setIteration(Number(initial.iteration));
  if (initial.camera) viewer.setCamera(initial.camera);
  if (initial.t !== undefined && initial.t !== null) viewer.playback.seek(Number(initial.t));
  document.title = `${rec.header.system || 'recording'} — Dyson viewer`;
  viewer.render();
  if (!movie) viewer.start();
  return viewer;
}

async function openFile(file) {
  try {
    open(new Uint8Array(await file.arrayBuffer()), file.name);
  } catch (e) {
    showError(e.message);
  }
}

function need() {
  if (!viewer) throw new Error('no recording is open');
  return viewer;
}

function bodyIndex(name) {
  const v = need();
  const i = typeof name === 'number' ? name : v.rec.header.bodies.findIndex((b) => b.name === name);
  if (!(i >= 0 && i < v.rec.B)) throw new Error(`unknown body ${name}`);
  return i;
}

/** The index of a signal (by name or index), plotted (added to the plots if it was not). */
function plotted(signal) {
  const v = need();
  const i = typeof signal === 'number' ? signal : v.rec.header.signals.findIndex((s) => s.name === signal);
  if (i < 0) throw new Error(`unknown signal ${signal}`);
  if (!v.plots.selected.includes(i)) {
    v.plots.setSignals([...v.plots.selected, i].sort((a, b) => a - b));
    v.render();
  }
  return i;
}

const api = {
  ready: null,
  info() {
    const { rec } = need();
    return {
      system: rec.header.system,
      iterations: rec.iterations.map((it) => ({ ...it })),
      signals: rec.header.signals.map((s) => s.name),
      bodies: rec.header.bodies.map((b) => b.name),
      training: Boolean(rec.header.training),
      frames: rec.frameCount,
      truncated: rec.truncated,
    };
  },
  setIteration(k) {
    need().setIteration(Number(k));
  },
  seek(t) {
    need().seek(Number(t));
  },
  setCamera(mode) {
    const v = need();
    v.setCamera(mode);
    v.render();
  },
  setCaption(text) {
    caption = String(text ?? '');
    $('caption').textContent = caption;
  },
  setTrails(list) {
    need().setTrails(list);
    if (viewer.onTrailsChange) viewer.onTrailsChange();
  },
  play() {
    need().playback.play();
  },
  pause() {
    need().playback.pause();
  },
  projectBody(name) {
    const v = need();
    return v.project(v.bodies[bodyIndex(name)].position.clone());
  },
  readout() {
    const v = need();
    const r = v.readout.values(v.playback.frame, v.selected);
    return { time: r.time, body: r.body, position: r.position, quaternion: r.quaternion, joints: r.joints };
  },
  plotValueAt(signal) {
    return need().plots.valueAt(plotted(signal));
  },
  async plotRange(signal) {
    const i = plotted(signal);
    // uPlot sets its scales in a microtask after it is built: read them once that ran.
    await new Promise((resolve) => setTimeout(resolve, 0));
    return need().plots.yRangeOf(i);
  },
  iterationChart() {
    const v = need();
    return v.chart ? v.chart.list() : [];
  },
  renderStats(n = 600) {
    return need().renderStats(n);
  },
  camera() {
    const v = need();
    const cam = v.rig.camera;
    cam.updateMatrixWorld();
    return {
      projection: cam.projectionMatrix.toArray(),
      view: cam.matrixWorldInverse.toArray(),
      width: v.dom.canvas.clientWidth,
      height: v.dom.canvas.clientHeight,
    };
  },
  selectBody(name) {
    need().select(bodyIndex(name));
    viewer.render();
  },
  setBodyVisible(name, visible) {
    need().bodies[bodyIndex(name)].visible = Boolean(visible);
    viewer.render();
  },
  /** The Viewer object itself (for debugging and benchmarks; not a stable API). */
  _viewer() {
    return need();
  },
  state() {
    const v = need();
    const p = v.playback;
    return {
      time: p.time,
      iteration: p.iterationInfo?.iteration,
      playing: p.playing,
      speed: p.speed,
      camera: v.rig.mode,
      frame: p.frame,
    };
  },
};
window.dysonViewer = api;

api.ready = (async () => {
  try {
    const bytes = await fetchRecording();
    open(bytes, params.get('recording') || 'recording', {
      iteration: params.get('iteration'),
      camera: params.get('camera'),
      t: params.get('t'),
    });
  } catch (e) {
    showError(e.message);
    throw e.message;
  }
})();
// Keep an unhandled rejection out of the console; callers still see it through `ready`.
api.ready.catch(() => {});
