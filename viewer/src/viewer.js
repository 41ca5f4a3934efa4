// The viewer: owns the renderer and wires the scene, camera rig, playback, trails, forces, plots,
// iteration chart and readout together around one timeline (the Rerun idea: every view shows the
// same cursor). Geometry is built once; a frame only moves transforms and redraws.

import * as THREE from 'three';
import { buildScene, visualBounds } from './scene.js';
import { CameraRig } from './camera.js';
import { Playback } from './playback.js';
import { Trails, trailCandidates, defaultTrails, resolveTrail } from './trails.js';
import { Forces } from './forces.js';
import { Plots } from './plots.js';
import { IterationChart } from './iterchart.js';
import { Readout } from './readout.js';

export class Viewer {
  constructor(rec, dom, { movie = false } = {}) {
    this.rec = rec;
    this.dom = dom;
    this.movie = movie;
    const canvas = dom.canvas;
    this.renderer =
      dom.renderer ||
      new THREE.WebGLRenderer({
        canvas,
        antialias: true,
        preserveDrawingBuffer: true,
        powerPreference: 'high-performance',
      });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;

    const built = buildScene(rec);
    this.scene = built.scene;
    this.bodies = built.bodies;
    this.sun = built.sun;
    this.grid = built.grid;
    this.ground = built.ground;
    this.world = built.world;
    // Each visual's bounds in its body's frame, for framing the camera.
    this._visualBounds = this.bodies.map((g) => visualBounds(g));
    this._worldBounds = visualBounds(this.world);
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

  /** Camera mode, framing the robot: at t = 0 of the iteration for `fixed`, now otherwise. */
  setCamera(mode) {
    const it = this.playback.iterationInfo;
    const f = mode === 'fixed' && it ? it.start_frame : this.playback.frame;
    this.playback.applyPoses(this.bodies);
    this.rig.setMode(mode, this.rootPosition(), this.robotPoints(f));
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
    // Keep the shadow camera over the robot.
    if (this.bodies.length) {
      const p = this.bodies[0].position;
      this.sun.target.position.set(p.x, p.y, 0);
      this.sun.position.set(p.x + 4, p.y - 6, 14);
      this.grid.position.set(Math.round(p.x / 5) * 5, Math.round(p.y / 5) * 5, 0);
      this.ground.position.set(this.grid.position.x, this.grid.position.y, 0);
    }
    this.renderer.render(this.scene, this.rig.camera);
    this.dirty = false;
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

  /** Renders n frames advancing time by 1/60 s each (wrapping at the iteration's end). */
  renderStats(n) {
    const pb = this.playback;
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const times = [];
    let cpu = 0;
    for (let i = 0; i < n; i++) {
      let t = pb.time + pb.speed / 60;
      if (t > pb.end) t = pb.start;
      pb.time = t;
      const t0 = performance.now();
      this.render();
      cpu += performance.now() - t0;
      // Reading a pixel waits until the GPU has really drawn the frame (gl.finish does not).
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      times.push(performance.now() - t0);
    }
    const meanMs = times.reduce((a, b) => a + b, 0) / Math.max(n, 1);
    return { meanMs, maxMs: Math.max(...times), cpuMeanMs: cpu / Math.max(n, 1), frames: n };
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
