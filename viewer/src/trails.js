// Trails: the paths of chosen points on bodies over the current iteration, drawn up to the current
// frame. A trail is {body: index, point: [x, y, z] in the body's frame, label}.
// Defaults: the root body's top (the top of its visuals' bounding box above its origin) and the
// "feet": for each body carrying contact points, the centroid of its contact points.

import * as THREE from 'three';
import { localBounds } from './scene.js';

/** Trail points closer than this to the previous one are dropped (m). */
const MIN_STEP = 0.004;
const COLORS = [0xd1495b, 0x00798c, 0xedae49, 0x30638e, 0x6a4c93, 0x3c9d5d, 0xe07a5f, 0x003d5b];

/** Every trail the UI offers: root top, each foot, and each body's origin. */
export function trailCandidates(rec, groups) {
  const out = [];
  if (rec.B > 0) {
    const box = localBounds(groups[0]);
    out.push({
      body: 0,
      point: [0, 0, box ? box.max.z : 0],
      label: `${rec.header.bodies[0].name} top`,
      key: 'top',
    });
  }
  const byBody = new Map();
  for (const c of rec.header.contacts) {
    if (!byBody.has(c.body)) byBody.set(c.body, []);
    byBody.get(c.body).push(c.point);
  }
  for (const [body, points] of byBody) {
    const centroid = [0, 1, 2].map((k) => points.reduce((s, p) => s + p[k], 0) / points.length);
    const name = rec.header.bodies[body]?.name ?? `body ${body}`;
    out.push({ body, point: centroid, label: `${name} foot`, key: `${name}.foot` });
  }
  rec.header.bodies.forEach((b, i) =>
    out.push({ body: i, point: [0, 0, 0], label: `${b.name} origin`, key: b.name }),
  );
  return out;
}

export function defaultTrails(candidates) {
  return candidates.filter((c) => c.key === 'top' || c.key.endsWith('.foot'));
}

/** Resolves a trail spec: a candidate key ('top', 'NAME.foot', 'NAME'), or {body, point}. */
export function resolveTrail(spec, rec, candidates) {
  if (typeof spec === 'string') {
    if (spec === 'feet') return candidates.filter((c) => c.key.endsWith('.foot'));
    const found = candidates.find((c) => c.key === spec || c.label === spec);
    if (!found) throw new Error(`unknown trail ${spec}`);
    return [found];
  }
  const body =
    typeof spec.body === 'string' ? rec.header.bodies.findIndex((b) => b.name === spec.body) : spec.body;
  if (!(body >= 0 && body < rec.B)) throw new Error(`unknown body ${spec.body}`);
  const point = spec.point || [0, 0, 0];
  return [
    {
      body,
      point,
      label: spec.label || `${rec.header.bodies[body].name} [${point.join(', ')}]`,
      key: spec.label || '',
    },
  ];
}

export class Trails {
  constructor(scene, rec) {
    this.rec = rec;
    this.group = new THREE.Group();
    this.group.name = 'trails';
    scene.add(this.group);
    this.trails = [];
    this.range = null;
  }

  set(list) {
    for (const t of this.trails) {
      this.group.remove(t.line);
      t.line.geometry.dispose();
      t.line.material.dispose();
    }
    this.trails = list.map((spec, i) => {
      const geometry = new THREE.BufferGeometry();
      const material = new THREE.LineBasicMaterial({ color: COLORS[i % COLORS.length] });
      const line = new THREE.Line(geometry, material);
      line.frustumCulled = false;
      this.group.add(line);
      return { spec, line, colour: COLORS[i % COLORS.length] };
    });
    if (this.range) this.setRange(this.range);
  }

  /** Computes every trail's points over frames [first, last] (an iteration). */
  setRange(range) {
    this.range = range;
    const { rec } = this;
    const [first, last] = range;
    const n = last - first + 1;
    const P = rec.poses;
    const B = rec.B;
    for (const t of this.trails) {
      const [px, py, pz] = t.spec.point;
      const out = new Float32Array(n * 3);
      for (let f = first, k = 0; f <= last; f++, k += 3) {
        const o = (f * B + t.spec.body) * 7;
        const x = P[o + 3];
        const y = P[o + 4];
        const z = P[o + 5];
        const w = P[o + 6];
        // v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z)
        const cx = y * pz - z * py;
        const cy = z * px - x * pz;
        const cz = x * py - y * px;
        out[k] = P[o] + px + 2 * (w * cx + y * cz - z * cy);
        out[k + 1] = P[o + 1] + py + 2 * (w * cy + z * cx - x * cz);
        out[k + 2] = P[o + 2] + pz + 2 * (w * cz + x * cy - y * cx);
      }
      // Drop points closer than MIN_STEP to the last one kept (a robot standing still, or a
      // recording at a high rate): t.count[k] is the number of points kept up to frame first + k.
      t.count = new Uint32Array(n);
      let kept = 0;
      for (let k = 0; k < n; k++) {
        const i = 3 * k;
        const j = 3 * (kept - 1);
        if (
          kept === 0 ||
          Math.hypot(out[i] - out[j], out[i + 1] - out[j + 1], out[i + 2] - out[j + 2]) >= MIN_STEP
        ) {
          out.copyWithin(3 * kept, i, i + 3);
          kept++;
        }
        t.count[k] = kept;
      }
      t.line.geometry.setAttribute('position', new THREE.BufferAttribute(out.slice(0, 3 * kept), 3));
      t.line.geometry.setDrawRange(0, 1);
    }
  }

  update(frame) {
    if (!this.range) return;
    const k = Math.min(Math.max(frame - this.range[0], 0), this.range[1] - this.range[0]);
    for (const t of this.trails) t.line.geometry.setDrawRange(0, t.count[k]);
  }
}
