// Contact-force arrows: one arrow per contact point, from the point along its total force, scaled
// so the largest force in the recording is FORCE_LENGTH long; shown only while in contact;
// green while sticking, orange while sliding.

import * as THREE from 'three';

const FORCE_LENGTH = 0.6;
const STICKING = 0x2e9d57;
const SLIDING = 0xe8871e;

export class Forces {
  constructor(scene, rec) {
    this.rec = rec;
    this.group = new THREE.Group();
    this.group.name = 'contact forces';
    scene.add(this.group);
    const { contacts, C, frameCount } = rec;
    let max = 0;
    for (let f = 0; f < frameCount; f++) {
      for (let c = 0; c < C; c++) {
        const o = (f * C + c) * 8;
        if (contacts[o + 3] === 0) continue;
        max = Math.max(max, Math.hypot(contacts[o + 5], contacts[o + 6], contacts[o + 7]));
      }
    }
    this.metresPerNewton = max > 0 ? FORCE_LENGTH / max : 0;
    this.arrows = [];
    this._dir = new THREE.Vector3();
    for (let c = 0; c < C; c++) {
      const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, STICKING);
      arrow.visible = false;
      arrow.line.material.linewidth = 2;
      this.group.add(arrow);
      this.arrows.push(arrow);
    }
    this.enabled = true;
  }

  update(frame) {
    const { contacts, C } = this.rec;
    for (let c = 0; c < C; c++) {
      const arrow = this.arrows[c];
      const o = (frame * C + c) * 8;
      const state = contacts[o + 3];
      const fx = contacts[o + 5];
      const fy = contacts[o + 6];
      const fz = contacts[o + 7];
      const length = Math.hypot(fx, fy, fz) * this.metresPerNewton;
      if (!this.enabled || state === 0 || length < 1e-4) {
        arrow.visible = false;
        continue;
      }
      arrow.visible = true;
      arrow.position.set(contacts[o], contacts[o + 1], contacts[o + 2]);
      arrow.setDirection(this._dir.set(fx, fy, fz).normalize());
      const head = Math.min(0.08, length * 0.35);
      arrow.setLength(length, head, head * 0.5);
      arrow.setColor(state === 1 ? STICKING : SLIDING);
    }
  }
}
