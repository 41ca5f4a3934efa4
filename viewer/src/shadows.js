// The robot's shadow on the ground: planar projected shadows. Every visual is drawn a second time,
// flattened along the sun's direction onto the plane under the robot (the ground z = 0, or the
// terrain piece under the root body), in translucent black. This costs only the shadow's own
// pixels, where a shadow map costs a depth pass and a filtered lookup on every pixel of every
// surface receiving it (most of the frame: the ground), which is what a software rasteriser
// (SwiftShader, in headless Chromium) spends its time on. Overlapping parts darken once: the
// shadows write depth and test it with "less", so a second fragment at the same place fails.

import * as THREE from 'three';

/** Brightness the sun's shadow takes away from the ground (sRGB): in the shadow only the
 *  hemisphere light is left. */
const SHADOW_OPACITY = 0.3;
/** Height of the shadow above its plane (m): above the grid lines, so that they darken too. */
const LIFT = 0.002;

function insideConvex(polygon, x, y) {
  let sign = 0;
  for (let i = 0; i < polygon.length; i++) {
    const [ax, ay] = polygon[i];
    const [bx, by] = polygon[(i + 1) % polygon.length];
    const c = (bx - ax) * (y - ay) - (by - ay) * (x - ax);
    if (c !== 0) {
      if (sign !== 0 && Math.sign(c) !== sign) return false;
      sign = Math.sign(c);
    }
  }
  return true;
}

export class PlanarShadows {
  /** `sources`: the groups whose meshes cast shadows; `sunOffset`: from the target to the sun. */
  constructor(scene, sources, terrain, sunOffset) {
    this.pieces = terrain.pieces || [];
    this.light = sunOffset.clone().normalize().negate();
    this.material = new THREE.MeshBasicMaterial({
      color: 0x000000,
      transparent: true,
      opacity: SHADOW_OPACITY,
      depthWrite: true,
      depthFunc: THREE.LessDepth,
      // Of a closed surface flattened along the light, the faces towards the light cover the
      // shadow once and keep their winding seen from above: the others need not be drawn.
      side: THREE.FrontSide,
    });
    this.group = new THREE.Group();
    this.group.name = 'shadows';
    this.pairs = [];
    for (const source of sources) {
      for (const mesh of source.children) {
        if (!mesh.isMesh) continue;
        const shadow = new THREE.Mesh(mesh.userData.shadowGeometry || mesh.geometry, this.material);
        shadow.matrixAutoUpdate = false;
        shadow.renderOrder = 1;
        this.group.add(shadow);
        this.pairs.push([mesh, shadow]);
      }
    }
    scene.add(this.group);
    this.projection = new THREE.Matrix4();
    this._n = new THREE.Vector3();
  }

  set visible(v) {
    this.group.visible = v;
  }

  get visible() {
    return this.group.visible;
  }

  /** The plane the shadow falls on under (x, y): {n (unit, up), c} with n . p = c. */
  planeAt(x, y) {
    let best = null;
    let height = 0;
    for (const piece of this.pieces) {
      if (!insideConvex(piece.polygon, x, y)) continue;
      const g = piece.gradient || [0, 0];
      const h = piece.height_at_origin + g[0] * x + g[1] * y;
      if (h > height) {
        height = h;
        best = { g, h0: piece.height_at_origin };
      }
    }
    if (!best) return { n: this._n.set(0, 0, 1), c: 0 };
    // z = h0 + gx x + gy y  <=>  (-gx, -gy, 1) . p = h0
    const len = Math.hypot(best.g[0], best.g[1], 1);
    return { n: this._n.set(-best.g[0] / len, -best.g[1] / len, 1 / len), c: best.h0 / len };
  }

  /** Moves the shadows to the bodies' current poses; `root` picks the plane. */
  update(root) {
    if (!this.group.visible) return;
    const { n, c } = this.planeAt(root ? root.x : 0, root ? root.y : 0);
    const d = this.light;
    const nd = n.dot(d);
    // p' = p - ((n . p - c) / (n . d)) d + LIFT n
    const k = 1 / nd;
    const t = d
      .clone()
      .multiplyScalar(c * k)
      .addScaledVector(n, LIFT);
    this.projection.set(
      1 - d.x * n.x * k, -d.x * n.y * k, -d.x * n.z * k, t.x,
      -d.y * n.x * k, 1 - d.y * n.y * k, -d.y * n.z * k, t.y,
      -d.z * n.x * k, -d.z * n.y * k, 1 - d.z * n.z * k, t.z,
      0, 0, 0, 1,
    ); // prettier-ignore
    for (const [mesh, shadow] of this.pairs) {
      shadow.visible = mesh.visible && mesh.parent.visible;
      mesh.updateWorldMatrix(true, false);
      shadow.matrix.multiplyMatrices(this.projection, mesh.matrixWorld);
      shadow.matrixWorldNeedsUpdate = true;
    }
  }
}
