// Scene and geometry builder: lights, ground grid, terrain pieces and one group per body carrying
// its visuals. Built once from the header; afterwards only the body groups' transforms change.

import * as THREE from 'three';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { decodeBase64 } from './recording.js';

export const BACKGROUND = 0xf4f6f9;
/** The ground's colour as the lights (hemisphere and sun) show it. */
const GROUND = 0xdde3eb;
const GROUND_PLANE = new THREE.Plane(new THREE.Vector3(0, 0, 1), 0);

/** Body materials: 'standard' (physically based, the default look) or 'lambert' (diffuse only,
 *  cheaper per pixel for a software rasteriser). One material per colour, shared. */
function materialCache(kind) {
  const cache = new Map();
  return (color) => {
    const [r, g, b, a] = color || [0.7, 0.72, 0.76, 1];
    const key = [r, g, b, a].join(',');
    if (!cache.has(key)) {
      // Clipped at the ground: what is below z = 0 (a foot sinking into it) is hidden.
      const common = {
        color: new THREE.Color(r, g, b),
        transparent: a < 1,
        opacity: a,
        clippingPlanes: [GROUND_PLANE],
      };
      cache.set(
        key,
        kind === 'lambert'
          ? new THREE.MeshLambertMaterial(common)
          : new THREE.MeshStandardMaterial({ ...common, roughness: 0.55, metalness: 0.1 }),
      );
    }
    return cache.get(key);
  };
}

/** A geometry for one visual's `geometry` description, in the visual's own frame (z axis up).
 *  `coarse`: fewer segments (for its shadow; a mesh is itself). */
function buildGeometry(g, coarse = false) {
  switch (g.type) {
    case 'box':
      return new THREE.BoxGeometry(...g.size);
    case 'sphere':
      return new THREE.SphereGeometry(g.radius, coarse ? 12 : 32, coarse ? 6 : 16);
    case 'cylinder':
      return new THREE.CylinderGeometry(g.radius, g.radius, g.length, coarse ? 12 : 32).rotateX(Math.PI / 2);
    case 'capsule':
      return new THREE.CapsuleGeometry(g.radius, g.length, coarse ? 3 : 8, coarse ? 12 : 24).rotateX(
        Math.PI / 2,
      );
    case 'mesh': {
      const bytes = decodeBase64(g.data || '');
      let geometry;
      if ((g.format || '').toLowerCase() === 'obj') {
        const object = new OBJLoader().parse(new TextDecoder().decode(bytes));
        const parts = [];
        object.traverse((o) => o.isMesh && parts.push(o.geometry));
        geometry = parts[0] || new THREE.BufferGeometry();
      } else {
        geometry = new STLLoader().parse(bytes.buffer);
      }
      if (g.scale) geometry.scale(...g.scale);
      geometry.computeVertexNormals();
      return geometry;
    }
    default:
      return null;
  }
}

function terrainPiece(piece, mat) {
  // The polygon, lifted onto its plane, extruded down to z = 0.
  const pts = piece.polygon;
  const h = (x, y) =>
    piece.height_at_origin + (piece.gradient ? piece.gradient[0] * x + piece.gradient[1] * y : 0);
  const n = pts.length;
  const pos = [];
  const push = (x, y, z) => pos.push(x, y, z);
  for (let i = 1; i < n - 1; i++) {
    // top (fan), counter-clockwise seen from above
    push(pts[0][0], pts[0][1], h(...pts[0]));
    push(pts[i][0], pts[i][1], h(...pts[i]));
    push(pts[i + 1][0], pts[i + 1][1], h(...pts[i + 1]));
  }
  for (let i = 0; i < n; i++) {
    const a = pts[i];
    const b = pts[(i + 1) % n];
    const ha = Math.max(h(...a), 0);
    const hb = Math.max(h(...b), 0);
    push(a[0], a[1], 0);
    push(b[0], b[1], 0);
    push(b[0], b[1], hb);
    push(a[0], a[1], 0);
    push(b[0], b[1], hb);
    push(a[0], a[1], ha);
  }
  // Make the top face upward whatever the polygon's winding.
  let area = 0;
  for (let i = 0; i < n; i++) {
    const a = pts[i];
    const b = pts[(i + 1) % n];
    area += a[0] * b[1] - b[0] * a[1];
  }
  const geometry = new THREE.BufferGeometry();
  const array = new Float32Array(pos);
  if (area < 0) {
    for (let t = 0; t < array.length; t += 9) {
      for (let k = 0; k < 3; k++) {
        const tmp = array[t + 3 + k];
        array[t + 3 + k] = array[t + 6 + k];
        array[t + 6 + k] = tmp;
      }
    }
  }
  geometry.setAttribute('position', new THREE.BufferAttribute(array, 3));
  geometry.computeVertexNormals();
  const mesh = new THREE.Mesh(geometry, mat);
  mesh.name = piece.name || 'terrain';
  const edges = new THREE.LineSegments(
    new THREE.EdgesGeometry(geometry, 20),
    new THREE.LineBasicMaterial({ color: 0x8a94a3 }),
  );
  mesh.add(edges);
  return mesh;
}

/** The ground grid in the plane z = 0: 1 m lines out to `minorHalf` metres, and every 5th line,
 *  darker, out to `majorHalf`. The viewer keeps it centred on the robot, snapped to 5 m, so it
 *  looks endless. Lines are cut in 2 m segments, not drawn whole: some software rasterisers
 *  (SwiftShader) drop a whole line when one of its ends is behind the camera, and a 2 m segment
 *  that reaches behind a camera looking down from above 1.5 m cannot reach into its view. */
function makeGrid(minorHalf = 10, majorHalf = 30) {
  const minor = [];
  const major = [];
  const lines = (target, half, every, skip) => {
    for (let i = -half; i <= half; i += every) {
      if (skip && i % skip === 0) continue;
      for (let j = -half; j < half; j += SEGMENT)
        target.push(i, j, 0, i, j + SEGMENT, 0, j, i, 0, j + SEGMENT, i, 0);
    }
  };
  lines(minor, minorHalf, 1, 5);
  lines(major, majorHalf, 5, 0);
  const group = new THREE.Group();
  group.name = 'grid';
  for (const [points, colour] of [
    [minor, 0xb4bcc7],
    [major, 0x8d97a5],
  ]) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: colour }));
    lines.position.z = 0.001;
    group.add(lines);
  }
  return group;
}
const SEGMENT = 2;

/** From the sun's target to the sun (the sun follows the root body). */
export const SUN_OFFSET = new THREE.Vector3(4, -6, 14);

/**
 * Builds the whole scene. Returns {scene, bodies: [Group], world, sky, grid, extent}. Options:
 * `materials` ('standard' or 'lambert'). The robot's shadow is shadows.js's.
 */
export function buildScene(recording, { materials = 'standard' } = {}) {
  const material = materialCache(materials);
  const { header } = recording;
  const scene = new THREE.Scene();
  // The ground plane z = 0 is flat and evenly lit, so it is the clear colour (in the colour the
  // lights give it) rather than a lit plane over most of the frame: that is what a software
  // rasteriser spends its time on. Above the horizon the sky: the inside of a wide open cylinder
  // standing on the ground around the camera (within the far plane).
  scene.background = new THREE.Color(GROUND);
  const sky = new THREE.Mesh(
    new THREE.CylinderGeometry(300, 300, 300, 16, 1, true).rotateX(Math.PI / 2).translate(0, 0, 150),
    new THREE.MeshBasicMaterial({
      color: BACKGROUND,
      side: THREE.BackSide,
      depthTest: false,
      depthWrite: false,
    }),
  );
  sky.renderOrder = -1;
  sky.name = 'sky';
  scene.add(sky);

  scene.add(new THREE.HemisphereLight(0xffffff, 0xb9c0ca, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.copy(SUN_OFFSET);
  scene.add(sun);

  // Extent of what the recording covers (root path plus terrain).
  const extent = new THREE.Box3();
  const { poses, frameCount: N, B } = recording;
  const stride = Math.max(1, Math.floor(N / 2000));
  for (let f = 0; f < N; f += stride) {
    for (let b = 0; b < B; b++) {
      const o = (f * B + b) * 7;
      extent.expandByPoint(new THREE.Vector3(poses[o], poses[o + 1], poses[o + 2]));
    }
  }
  for (const piece of header.terrain.pieces) {
    for (const [x, y] of piece.polygon) extent.expandByPoint(new THREE.Vector3(x, y, 0));
  }
  if (extent.isEmpty()) extent.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));

  const grid = makeGrid();
  scene.add(grid);
  const axes = new THREE.AxesHelper(0.3);
  axes.position.z = 0.001;
  scene.add(axes);

  const terrainMat =
    materials === 'lambert'
      ? new THREE.MeshLambertMaterial({ color: 0xc9b99a, side: THREE.DoubleSide })
      : new THREE.MeshStandardMaterial({ color: 0xc9b99a, roughness: 0.85, side: THREE.DoubleSide });
  for (const piece of header.terrain.pieces) scene.add(terrainPiece(piece, terrainMat));

  const bodies = header.bodies.map((b, i) => {
    const group = new THREE.Group();
    group.name = b.name;
    group.userData.bodyIndex = i;
    scene.add(group);
    return group;
  });
  const world = new THREE.Group();
  world.name = '(world)';
  scene.add(world);
  for (const v of header.visuals) {
    const geometry = buildGeometry(v.geometry || {});
    if (!geometry) continue;
    const mesh = new THREE.Mesh(geometry, material(v.color));
    mesh.userData.shadowGeometry = v.geometry.type === 'mesh' ? geometry : buildGeometry(v.geometry, true);
    const o = v.origin || {};
    if (o.xyz) mesh.position.set(...o.xyz);
    if (o.quat) mesh.quaternion.set(...o.quat);
    const parent = v.body >= 0 ? bodies[v.body] : world;
    if (!parent) continue;
    mesh.userData.bodyIndex = v.body;
    parent.add(mesh);
  }

  return { scene, bodies, world, sky, grid, extent };
}

/** Bounding box of a body's visuals in its own frame (null if it has none). */
export function localBounds(group) {
  const box = new THREE.Box3();
  for (const child of group.children) {
    if (!child.isMesh) continue;
    child.updateMatrix();
    child.geometry.computeBoundingBox();
    const b = child.geometry.boundingBox.clone();
    b.applyMatrix4(child.matrix);
    box.union(b);
  }
  return box.isEmpty() ? null : box;
}

/** Bounding boxes of a group's visuals, each in the group's frame. */
export function visualBounds(group) {
  const boxes = [];
  for (const child of group.children) {
    if (!child.isMesh) continue;
    child.updateMatrix();
    child.geometry.computeBoundingBox();
    boxes.push(child.geometry.boundingBox.clone().applyMatrix4(child.matrix));
  }
  return boxes;
}
