// Camera controls: orbit/pan/zoom (OrbitControls) and three modes:
//   follow  framed on the robot, then moves with the root body in x-y (not in z: a hopping or
//           bobbing robot does not shake the ground in the picture);
//   fixed   framed on the robot at t = 0 of the iteration, then stays where the user puts it;
//   top     looking straight down on the root body, following it in x-y;
//   course  the whole iteration at once, from high up at an angle: the root body's path over the
//           iteration, the robot and the terrain's pieces framed together (the thesis' stills of
//           a run), then fixed.
// Framing fits the robot (the corners of its visuals' boxes) in a three-quarter view (from the front right, about 24°
// above the horizon), filling FILL of the frame. The world is z-up.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const CAMERA_MODES = ['follow', 'fixed', 'top', 'course'];

/** Direction from the target to the camera in the three-quarter view. */
const VIEW_DIRECTION = new THREE.Vector3(0.75, -1, 0.55).normalize();
/** The course view's: from the front right, about 50° above the horizon. */
const COURSE_DIRECTION = new THREE.Vector3(0.5, -0.8, 1.1).normalize();
/** Fraction of the frame (height or width, whichever binds) the robot's box fills. */
const FILL = 0.62;
/** Smallest box framed (m): a tiny robot still shows some ground around it. */
const MIN_SIZE = 0.5;
/** Side of the smallest square of ground the top view shows (m). */
const TOP_MIN_SIDE = 3;

export class CameraRig {
  constructor(canvas, extent) {
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.02, 500);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.screenSpacePanning = true;
    this.controls.zoomToCursor = true;
    this.extent = extent;
    this.mode = 'follow';
    this.last = null;
    this.onModeChange = null;
    // True once the user has orbited, panned or zoomed since the last automatic framing.
    this.userMoved = false;
    this.controls.addEventListener('start', () => {
      this.userMoved = true;
    });
  }

  /**
   * Distance from `centre` along `direction` at which every point (the corners of the robot's
   * visuals) lies within FILL of the frame.
   */
  fitDistance(points, centre, direction) {
    const forward = direction.clone().negate();
    const right = new THREE.Vector3().crossVectors(forward, new THREE.Vector3(0, 0, 1));
    if (right.lengthSq() < 1e-12) right.set(1, 0, 0);
    right.normalize();
    const camUp = new THREE.Vector3().crossVectors(right, forward).normalize();
    const tanV = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2) * FILL;
    const tanH = tanV * this.camera.aspect;
    const h = MIN_SIZE / 2;
    const all = [...points];
    for (let i = 0; i < 8; i++)
      all.push(centre.clone().add(new THREE.Vector3(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h)));
    let d = 0;
    const v = new THREE.Vector3();
    for (const point of all) {
      v.subVectors(point, centre);
      // The point's depth in front of the camera is d + v.forward; it fits when its offsets
      // across are within that depth times the (shrunk) half-angles' tangents.
      const depth = v.dot(forward);
      d = Math.max(d, Math.abs(v.dot(right)) / tanH - depth, Math.abs(v.dot(camUp)) / tanV - depth);
    }
    return Math.max(d, this.camera.near * 10);
  }

  /** Frames points (the robot's) in the three-quarter view, looking at their box's centre. */
  frame(points, direction = VIEW_DIRECTION) {
    const box = new THREE.Box3().setFromPoints(points);
    const centre = box.getCenter(new THREE.Vector3());
    const d = this.fitDistance(points, centre, direction);
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).addScaledVector(direction, d);
    this.camera.up.set(0, 0, 1);
    this.controls.update();
    this.userMoved = false;
  }

  /** Looks straight down on points, showing at least TOP_MIN_SIDE metres of ground. */
  frameTop(points) {
    const box = new THREE.Box3().setFromPoints(points);
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const side = Math.max(size.x / FILL, size.y / FILL, TOP_MIN_SIDE);
    const tan = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    const height = side / 2 / (tan * Math.min(this.camera.aspect, 1)) + Math.max(box.max.z, 0);
    this.controls.target.set(centre.x, centre.y, 0);
    // A tiny y offset keeps OrbitControls' spherical coordinates defined.
    this.camera.position.set(centre.x, centre.y - 1e-3, height);
    this.camera.up.set(0, 0, 1);
    this.controls.update();
    this.userMoved = false;
  }

  /**
   * Switches mode. `root` is the root body's position now; `points` the robot's to frame
   * (fixed: at t = 0 of the iteration; follow and top: now). Without points the camera stays.
   */
  setMode(mode, root, points) {
    if (!CAMERA_MODES.includes(mode)) throw new Error(`unknown camera mode ${mode}`);
    this.mode = mode;
    if (points && points.length) {
      if (mode === 'top') this.frameTop(points);
      else if (mode === 'course') this.frame(points, COURSE_DIRECTION);
      else this.frame(points);
    }
    this.last = root ? root.clone() : null;
    if (this.onModeChange) this.onModeChange(mode);
  }

  /** Called every frame with the root body's position. */
  update(root) {
    if (!root) return;
    if (this.mode === 'fixed' || this.mode === 'course' || !this.last) {
      this.last = root.clone();
      return;
    }
    const delta = root.clone().sub(this.last);
    delta.z = 0;
    this.camera.position.add(delta);
    this.controls.target.add(delta);
    this.last.copy(root);
    this.controls.update();
  }

  resize(width, height) {
    this.camera.aspect = width / Math.max(height, 1);
    this.camera.updateProjectionMatrix();
  }
}
