// Camera controls: orbit/pan/zoom (OrbitControls) and three modes:
//   follow  the camera keeps its offset from the root body and moves with it;
//   fixed   the camera stays where the user puts it;
//   top     looking straight down on the root body, following it in x-y.
// The world is z-up.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const CAMERA_MODES = ['follow', 'fixed', 'top'];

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
  }

  /** Places the camera at the default three-quarter view of a point. */
  home(focus, size = 1.5) {
    const d = Math.max(size, 0.8) * 1.5;
    this.controls.target.copy(focus);
    this.camera.position.copy(focus).add(new THREE.Vector3(d * 0.75, -d, d * 0.55));
    this.camera.up.set(0, 0, 1);
    this.controls.update();
    this.last = focus.clone();
  }

  setMode(mode, root) {
    if (!CAMERA_MODES.includes(mode)) throw new Error(`unknown camera mode ${mode}`);
    const previous = this.mode;
    this.mode = mode;
    if (mode === 'top') {
      const focus = root ? root.clone().setZ(0) : this.controls.target.clone();
      const height = Math.max(this.camera.position.distanceTo(this.controls.target), 4);
      this.controls.target.copy(focus);
      // A tiny y offset keeps OrbitControls' spherical coordinates defined.
      this.camera.position.set(focus.x, focus.y - 1e-3, focus.z + height);
      this.controls.update();
    } else if (previous === 'top' && root) {
      this.home(root);
    }
    this.last = root ? root.clone() : null;
    if (this.onModeChange) this.onModeChange(mode);
  }

  /** Called every frame with the root body's position. */
  update(root) {
    if (!root) return;
    if (this.mode === 'fixed' || !this.last) {
      this.last = root.clone();
      return;
    }
    const delta = root.clone().sub(this.last);
    if (this.mode === 'top') delta.z = 0;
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
