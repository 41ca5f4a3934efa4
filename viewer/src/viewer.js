// The viewer: owns the renderer and wires the scene, camera rig, playback, trails, forces, plots,
// iteration chart and readout together around one timeline (the Rerun idea: every view shows the
// same cursor). Geometry is built once; a frame only moves transforms and redraws.

import * as THREE from 'three';
import { buildScene, visualBounds, SUN_OFFSET } from './scene.js';
import { PlanarShadows } from './shadows.js';
import { CameraRig } from './camera.js';
import { Playback } from './playback.js';
import { Trails, trailCandidates, defaultTrails, resolveTrail } from './trails.js';
import { Forces } from './forces.js';
import { Plots } from './plots.js';
import { IterationChart } from './iterchart.js';
import { Readout } from './readout.js';

/**
 * Rendering settings by quality level (`?quality=high|fast`), each overridable for benchmarks:
 * `?antialias=0|1` (multisampling), `?shadows=0|1`, `?materials=standard|lambert`,
 * `?pixelratio=R` (drawing-buffer pixels per CSS pixel; default: the screen's, at most 2).
 */
export const QUALITY = {
  high: { antialias: true, shadows: true, materials: 'standard', pixelRatio: null },
  fast: { antialias: false, shadows: true, materials: 'lambert', pixelRatio: 1 },
};

/** The settings for the page's query parameters. */
export function qualityFrom(params) {
  const name = params.get('quality') || 'high';
  if (!QUALITY[name]) throw new Error(`unknown quality ${name} (high or fast)`);
  const q = { ...QUALITY[name], name };
  if (params.has('antialias')) q.antialias = params.get('antialias') === '1';
  if (params.has('shadows')) q.shadows = params.get('shadows') === '1';
  if (params.has('materials')) q.materials = params.get('materials');
  if (params.has('pixelratio')) q.pixelRatio = Number(params.get('pixelratio')) || 1;
  return q;
}

export class Viewer {
  constructor(rec, dom, { movie = false, quality = QUALITY.high } = {}) {
    this.rec = rec;
    this.dom = dom;
    this.movie = movie;
    this.quality = quality;
    const canvas = dom.canvas;
    this.renderer =
      dom.renderer ||
      new THREE.WebGLRenderer({
        canvas,
        antialias: quality.antialias,
        preserveDrawingBuffer: true,
        powerPreference: 'high-performance',
      });
    this.renderer.setPixelRatio(quality.pixelRatio || Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.shadowMap.enabled = false;
    this.renderer.localClippingEnabled = true;
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;

    const built = buildScene(rec, quality);
    this.scene = built.scene;
    this.bodies = built.bodies;
    this.grid = built.grid;
    this.sky = built.sky;
    this.world = built.world;
    // Each visual's bounds in its body's frame, for framing the camera.
    this._visualBounds = this.bodies.map((g) => visualBounds(g));
    this._worldBounds = visualBounds(this.world);
    this.shadows = new PlanarShadows(
      this.scene,
      [...this.bodies, this.world],
      rec.header.terrain,
      SUN_OFFSET,
    );
    this.shadows.visible = quality.shadows;
    this.rig = new CameraRig(canvas, built.extent);
    this.playback = new Playback(rec);
    this.trails = new Trails(this.scene, rec);
    this.forces = new Forces(this.scene, rec);
    this.selected = rec.B > 0 ? 0 : -1;
    this.selectionBox = new THREE.BoxHelper(undefined, 0x30638e);
    this.selectionBox.visible = false;
    this.scene.add(this.selectionBox);
    this.readout = new Readout(dom.readout, rec);
    this.plots = new Plots(dom.plots, rec, (t) => this.seek(t));
    this.chart = null;
    if (rec.header.training && rec.iterations.length > 0) {
      dom.iterationsPanel.hidden = false;
      this.chart = new IterationChart(dom.iterationChart, rec, (k) => this.setIteration(k));
    } else {
      dom.iterationsPanel.hidden = true;
    }
    this.candidates = trailCandidates(rec, this.bodies);
    this.trailList = defaultTrails(this.candidates);
    this.trails.set(this.trailList);
    this.plots.setSignals(rec.header.signals.map((_, i) => i).slice(0, 2));
    this.onIterationChange = [];
    this.dirty = true;
    this._root = new THREE.Vector3();
    this._lastIteration = -1;

    this.playback.onChange(() => {
      this.dirty = true;
    });
    this.rig.controls.addEventListener('change', () => {
      this.dirty = true;
    });
    this._iterationChanged();
    this.resize();
    this.playback.applyPoses(this.bodies);
    this.setCamera('follow');
  }

  rootPosition() {
    return this.bodies.length ? this._root.copy(this.bodies[0].position) : null;
  }

  /** The robot at frame f as world points: the corners of each visual's bounding box (the
   *  origin of a body without visuals), and of what is welded to the world (the pendulum's
   *  base); not the terrain. */
  robotPoints(f) {
    const points = [];
    const P = this.rec.poses;
    const B = this.rec.B;
    const m = new THREE.Matrix4();
    const p = new THREE.Vector3();
    const q = new THREE.Quaternion();
    const one = new THREE.Vector3(1, 1, 1);
    const corners = (boxes, matrix) => {
      for (const box of boxes)
        for (let i = 0; i < 8; i++)
          points.push(
            new THREE.Vector3(
              i & 1 ? box.max.x : box.min.x,
              i & 2 ? box.max.y : box.min.y,
              i & 4 ? box.max.z : box.min.z,
            ).applyMatrix4(matrix),
          );
    };
    if (f >= 0 && f < this.rec.frameCount) {
      for (let b = 0; b < B; b++) {
        const o = (f * B + b) * 7;
        p.set(P[o], P[o + 1], P[o + 2]);
        q.set(P[o + 3], P[o + 4], P[o + 5], P[o + 6]);
        if (!this._visualBounds[b].length) points.push(p.clone());
        else corners(this._visualBounds[b], m.compose(p, q, one));
      }
    }
    corners(this._worldBounds, m.identity());
    if (!points.length) points.push(new THREE.Vector3(0, 0, 0.5));
    return points;
  }

  /** The course view's points: the robot at the iteration's start, the root body's path over the
   *  whole iteration (its height range included) and the terrain's pieces. */
  coursePoints(it) {
    const points = this.robotPoints(it.start_frame);
    const P = this.rec.poses;
    const B = this.rec.B;
    if (B > 0) {
      const step = Math.max(1, Math.floor((it.end_frame - it.start_frame) / 2000));
      for (let f = it.start_frame; f <= it.end_frame; f += step) {
        const o = f * B * 7;
        points.push(new THREE.Vector3(P[o], P[o + 1], P[o + 2]));
      }
    }
    for (const piece of this.rec.header.terrain.pieces) {
      for (const [x, y] of piece.polygon) {
        const z = piece.height_at_origin + piece.gradient[0] * x + piece.gradient[1] * y;
        points.push(new THREE.Vector3(x, y, z));
      }
    }
    return points;
  }

  /** Camera mode, framing the robot: at t = 0 of the iteration for `fixed`, now for `follow` and
   *  `top`; the whole iteration for `course`. */
  setCamera(mode) {
    const it = this.playback.iterationInfo;
    const f = mode === 'fixed' && it ? it.start_frame : this.playback.frame;
    this.playback.applyPoses(this.bodies);
    const points = mode === 'course' && it ? this.coursePoints(it) : this.robotPoints(f);
    this.rig.setMode(mode, this.rootPosition(), points);
    this.dirty = true;
  }

  /** Frames the robot again in the current mode (the `r` key). */
  resetCamera() {
    this.setCamera(this.rig.mode);
  }

  _iterationChanged() {
    const it = this.playback.iterationInfo;
    if (!it || it.iteration === this._lastIteration) return;
    this._lastIteration = it.iteration;
    const range = [it.start_frame, it.end_frame];
    this.trails.setRange(range);
    this.plots.setRange(range);
    if (this.chart) this.chart.setCurrent(it.iteration);
    for (const fn of this.onIterationChange) fn(it);
  }

  setIteration(k) {
    if (!this.playback.setIteration(k)) throw new Error(`no iteration ${k}`);
    this._iterationChanged();
    // A camera the user has not moved frames the new iteration's start, so that what a movie or
    // a still shows does not depend on the iterations looked at before.
    if (!this.rig.userMoved) this.setCamera(this.rig.mode);
    this.render();
  }

  seek(t) {
    this.playback.seek(t);
    this.render();
  }

  setTrails(list) {
    this.trailList = list.flatMap((spec) => resolveTrail(spec, this.rec, this.candidates));
    this.trails.set(this.trailList);
    this.render();
  }

  select(index) {
    this.selected = index;
    this.readout.last.body = -2;
    this.dirty = true;
    if (this.onSelect) this.onSelect(index);
  }

  resize() {
    const canvas = this.dom.canvas;
    const width = canvas.clientWidth || 1;
    const height = canvas.clientHeight || 1;
    if (this._size && this._size[0] === width && this._size[1] === height) return;
    this._size = [width, height];
    this.renderer.setSize(width, height, false);
    this.rig.resize(width, height);
    this.dirty = true;
  }

  /** Moves everything to the playback's time and draws the frame. */
  render() {
    const t0 = performance.now();
    this.resize();
    this._iterationChanged();
    const pb = this.playback;
    pb.applyPoses(this.bodies);
    const frame = pb.frame;
    this.rig.update(this.rootPosition());
    this.trails.update(frame);
    this.forces.update(frame);
    if (this.selected >= 0) {
      this.selectionBox.setFromObject(this.bodies[this.selected]);
      this.selectionBox.visible = !this.movie && this.bodies[this.selected].visible;
    }
    if (!this.movie) {
      this.readout.update(frame, this.selected);
      this.plots.setCursor(pb.time, frame);
      if (this.onFrame) this.onFrame(pb, frame);
    }
    // The grid follows the robot (snapped to 5 m, so it looks endless), the sky the camera.
    if (this.bodies.length) {
      const p = this.bodies[0].position;
      this.grid.position.set(Math.round(p.x / 5) * 5, Math.round(p.y / 5) * 5, 0);
    }
    const eye = this.rig.camera.position;
    this.sky.position.set(eye.x, eye.y, 0);
    this.shadows.update(this.bodies.length ? this.bodies[0].position : null);
    const t1 = performance.now();
    this.renderer.render(this.scene, this.rig.camera);
    this.dirty = false;
    // The page's own work: moving the scene to the frame, and three.js issuing the WebGL calls
    // (which Chromium queues for the GPU process: the rasterisation is not in these).
    this.lastUpdateMs = t1 - t0;
    this.lastSubmitMs = performance.now() - t1;
  }

  /** Starts the animation loop (not in movie mode). */
  start() {
    let last = performance.now();
    const tick = (now) => {
      const dt = Math.min((now - last) / 1000, 0.1);
      last = now;
      if (this.stopped) return;
      this.playback.advance(dt);
      this.resize();
      if (this.dirty) this.render();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  stop() {
    this.stopped = true;
  }

  /** Body index under a canvas point (CSS pixels), or -1. */
  pick(x, y) {
    const canvas = this.dom.canvas;
    const ndc = new THREE.Vector2((x / canvas.clientWidth) * 2 - 1, -(y / canvas.clientHeight) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.rig.camera);
    const hits = ray.intersectObjects(this.bodies, true);
    for (const h of hits) {
      let o = h.object;
      while (o && o.userData.bodyIndex === undefined) o = o.parent;
      if (o && o.userData.bodyIndex >= 0) return o.userData.bodyIndex;
    }
    return -1;
  }

  /** Screen position (CSS pixels of the canvas) of a world point. */
  project(point) {
    const v = point.clone().project(this.rig.camera);
    const canvas = this.dom.canvas;
    return { x: ((v.x + 1) / 2) * canvas.clientWidth, y: ((1 - v.y) / 2) * canvas.clientHeight };
  }

  /**
   * Renders n frames advancing time by 1/60 s each (wrapping at the iteration's end). Returns
   * {meanMs, medianMs, maxMs} per frame until its pixels are drawn, and the page's own share of it:
   * updateMeanMs (poses, trails, forces, camera, readout and plot cursor) and submitMeanMs (the
   * three.js render call); cpuMeanMs is their sum. The rest of meanMs is the GPU process
   * rasterising (SwiftShader, in headless Chromium).
   */
  renderStats(n) {
    const pb = this.playback;
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const times = [];
    let update = 0;
    let submit = 0;
    for (let i = 0; i < n; i++) {
      let t = pb.time + pb.speed / 60;
      if (t > pb.end) t = pb.start;
      pb.time = t;
      const t0 = performance.now();
      this.render();
      update += this.lastUpdateMs;
      submit += this.lastSubmitMs;
      // Reading a pixel waits until the GPU has really drawn the frame (gl.finish does not).
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      times.push(performance.now() - t0);
    }
    const m = Math.max(n, 1);
    const meanMs = times.reduce((a, b) => a + b, 0) / m;
    const size = new THREE.Vector2();
    this.renderer.getDrawingBufferSize(size);
    const sorted = [...times].sort((a, b) => a - b);
    return {
      meanMs,
      medianMs: sorted[Math.floor(sorted.length / 2)] ?? 0,
      maxMs: Math.max(...times),
      updateMeanMs: update / m,
      submitMeanMs: submit / m,
      cpuMeanMs: (update + submit) / m,
      frames: n,
      drawingBuffer: [size.x, size.y],
      quality: { ...this.quality },
      drawCalls: this.renderer.info.render.calls,
      triangles: this.renderer.info.render.triangles,
    };
  }

  dispose() {
    this.stop();
    this.rig.controls.dispose();
    this.scene.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    });
  }
}
