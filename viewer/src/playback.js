// Animation loop and timeline state: the current iteration, the time within it, speed, play/pause,
// and the poses at that time (interpolated between frames: lerp position, slerp quaternion).

import { Quaternion } from 'three';
import { frameAtOrBefore } from './recording.js';

export const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 10];

export class Playback {
  constructor(recording) {
    this.rec = recording;
    this.iterationIndex = 0;
    this.time = 0;
    this.speed = 1;
    this.playing = false;
    this.listeners = new Set();
    this._q = new Float32Array(4);
    this.setIterationIndex(0);
  }

  /** Calls fn() whenever the time, iteration, speed or play state changes. */
  onChange(fn) {
    this.listeners.add(fn);
  }

  _changed() {
    for (const fn of this.listeners) fn(this);
  }

  get iterationInfo() {
    return this.rec.iterations[this.iterationIndex];
  }

  get start() {
    const it = this.iterationInfo;
    return it ? this.rec.time[it.start_frame] : 0;
  }

  get end() {
    const it = this.iterationInfo;
    return it ? this.rec.time[it.end_frame] : 0;
  }

  setIterationIndex(index) {
    const n = this.rec.iterations.length;
    this.iterationIndex = Math.min(Math.max(index, 0), Math.max(n - 1, 0));
    this.time = this.start;
    this._changed();
  }

  /** Selects the iteration numbered k (as in the file); returns false if there is none. */
  setIteration(k) {
    const index = this.rec.iterations.findIndex((it) => it.iteration === Number(k));
    if (index < 0) return false;
    this.setIterationIndex(index);
    return true;
  }

  seek(t) {
    this.time = Math.min(Math.max(Number(t) || 0, this.start), this.end);
    this._changed();
  }

  /** The frame at or before the current time (what the readout and plots show). */
  get frame() {
    const it = this.iterationInfo;
    if (!it) return 0;
    return frameAtOrBefore(this.rec.time, it.start_frame, it.end_frame, this.time);
  }

  step(frames) {
    const it = this.iterationInfo;
    if (!it) return;
    this.pause();
    const f = Math.min(Math.max(this.frame + frames, it.start_frame), it.end_frame);
    this.seek(this.rec.time[f]);
  }

  setSpeed(s) {
    this.speed = Math.min(Math.max(s, 0.1), 10);
    this._changed();
  }

  faster(direction) {
    const i = SPEEDS.findIndex((s) => s >= this.speed - 1e-9);
    const next = direction > 0 ? SPEEDS[Math.min(i + 1, SPEEDS.length - 1)] : SPEEDS[Math.max(i - 1, 0)];
    this.setSpeed(next);
  }

  play() {
    if (this.time >= this.end) this.time = this.start;
    this.playing = true;
    this._changed();
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this._changed();
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  /** Advances by dt seconds of wall time (times the speed); stops at the iteration's end. */
  advance(dt) {
    if (!this.playing) return;
    let t = this.time + dt * this.speed;
    if (t >= this.end) {
      t = this.end;
      this.playing = false;
    }
    this.time = t;
    this._changed();
  }

  /** Writes the pose of every body at the current time into the groups (interpolated). */
  applyPoses(groups) {
    const { rec } = this;
    const it = this.iterationInfo;
    if (!it) return;
    const f = this.frame;
    const g = f < it.end_frame ? f + 1 : f;
    const t0 = rec.time[f];
    const t1 = rec.time[g];
    const a = g > f && t1 > t0 ? Math.min(Math.max((this.time - t0) / (t1 - t0), 0), 1) : 0;
    const P = rec.poses;
    const B = rec.B;
    const q = this._q;
    for (let b = 0; b < B; b++) {
      const o0 = (f * B + b) * 7;
      const o1 = (g * B + b) * 7;
      const group = groups[b];
      group.position.set(
        P[o0] + (P[o1] - P[o0]) * a,
        P[o0 + 1] + (P[o1 + 1] - P[o0 + 1]) * a,
        P[o0 + 2] + (P[o1 + 2] - P[o0 + 2]) * a,
      );
      if (a === 0) {
        group.quaternion.set(P[o0 + 3], P[o0 + 4], P[o0 + 5], P[o0 + 6]);
      } else {
        Quaternion.slerpFlat(q, 0, P, o0 + 3, P, o1 + 3, a);
        group.quaternion.set(q[0], q[1], q[2], q[3]);
      }
    }
  }
}
