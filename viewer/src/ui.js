// UI: the toolbar, transport bar, side panels, keyboard shortcuts and the help overlay.

import { SPEEDS } from './playback.js';
import { CAMERA_MODES } from './camera.js';

export const SHORTCUTS = [
  ['Space', 'play / pause'],
  ['← / →', 'previous / next frame'],
  ['Shift + ← / →', '10 frames back / forward'],
  ['Home / End', 'start / end of the iteration'],
  ['[ / ]', 'slower / faster (0.1× … 10×)'],
  ['\\', 'speed 1×'],
  ['f', 'camera follows the robot'],
  ['c', 'fixed camera'],
  ['t', 'top view'],
  ['v', 'course view (the whole iteration)'],
  ['r', 'reset the camera'],
  ['PageUp / PageDown', 'previous / next iteration'],
  ['g', 'contact forces on / off'],
  ['o', 'open another recording'],
  ['?', 'this help'],
  ['drag / right-drag', 'orbit / pan'],
  ['wheel', 'zoom'],
  ['click', 'select a body'],
];

const $ = (id) => document.getElementById(id);

function formatTime(t) {
  return `${t.toFixed(3)} s`;
}

/** Binds the page's controls to a viewer. Returns a function that unbinds them. */
export function bindUI(viewer, { onOpenFile }) {
  const { rec, playback: pb } = viewer;
  const cleanups = [];
  const on = (el, type, fn, opts) => {
    el.addEventListener(type, fn, opts);
    cleanups.push(() => el.removeEventListener(type, fn, opts));
  };

  $('system-name').textContent = `${rec.header.system || ''}  ·  ${rec.frameCount} frames${
    rec.header.training ? `  ·  ${rec.iterations.length} iterations` : ''
  }`;

  // Iteration selector.
  const itSelect = $('iteration-select');
  itSelect.replaceChildren(
    ...rec.iterations.map((it) => {
      const o = document.createElement('option');
      o.value = it.iteration;
      o.textContent = `${it.iteration}  (${it.duration.toFixed(2)} s${it.end ? `, ${it.end}` : ''})`;
      return o;
    }),
  );
  itSelect.parentElement.hidden = rec.iterations.length < 2 && !rec.header.training;
  on(itSelect, 'change', () => viewer.setIteration(Number(itSelect.value)));

  // Camera modes.
  const camButtons = [...document.querySelectorAll('#camera-modes button')];
  const showMode = (mode) =>
    camButtons.forEach((b) => b.classList.toggle('active', b.dataset.camera === mode));
  viewer.rig.onModeChange = (mode) => {
    showMode(mode);
    viewer.dirty = true;
  };
  showMode(viewer.rig.mode);
  for (const b of camButtons) on(b, 'click', () => viewer.setCamera(b.dataset.camera));

  // Transport.
  const speed = $('speed');
  speed.replaceChildren(
    ...SPEEDS.map((s) => {
      const o = document.createElement('option');
      o.value = s;
      o.textContent = `${s}×`;
      return o;
    }),
  );
  on(speed, 'change', () => pb.setSpeed(Number(speed.value)));
  on($('play'), 'click', () => pb.toggle());
  on($('back'), 'click', () => pb.step(-1));
  on($('forward'), 'click', () => pb.step(1));
  on($('first'), 'click', () => pb.seek(pb.start));
  on($('last'), 'click', () => pb.seek(pb.end));
  const timeline = $('timeline');
  on(timeline, 'input', () => {
    pb.pause();
    pb.seek(Number(timeline.value));
  });

  // Bodies.
  const bodySelect = $('body-select');
  bodySelect.replaceChildren(
    ...rec.header.bodies.map((b, i) => {
      const o = document.createElement('option');
      o.value = i;
      o.textContent = b.name;
      return o;
    }),
  );
  bodySelect.value = viewer.selected;
  on(bodySelect, 'change', () => viewer.select(Number(bodySelect.value)));
  viewer.onSelect = (i) => {
    bodySelect.value = i;
  };
  const canvas = viewer.dom.canvas;
  let down = null;
  on(canvas, 'pointerdown', (e) => {
    down = [e.offsetX, e.offsetY];
  });
  on(canvas, 'pointerup', (e) => {
    if (!down || Math.hypot(e.offsetX - down[0], e.offsetY - down[1]) > 4) return;
    const i = viewer.pick(e.offsetX, e.offsetY);
    if (i >= 0) viewer.select(i);
  });

  // Trails.
  const trailList = $('trail-list');
  const renderTrails = () => {
    trailList.replaceChildren(
      ...viewer.candidates.map((c) => {
        const label = document.createElement('label');
        const box = document.createElement('input');
        box.type = 'checkbox';
        const index = viewer.trailList.indexOf(c);
        box.checked = index >= 0;
        const swatch = document.createElement('span');
        swatch.className = 'swatch';
        if (index >= 0)
          swatch.style.background = `#${viewer.trails.trails[index].colour.toString(16).padStart(6, '0')}`;
        box.addEventListener('change', () => {
          const list = viewer.trailList.filter((t) => t !== c);
          if (box.checked) list.push(c);
          viewer.setTrails(list);
        });
        label.append(box, c.label, swatch);
        return label;
      }),
    );
  };
  renderTrails();
  viewer.onTrailsChange = renderTrails;
  on($('trails-clear'), 'click', () => viewer.setTrails([]));

  $('show-forces').checked = viewer.forces.enabled;
  const toggleForces = (value) => {
    viewer.forces.enabled = value;
    $('show-forces').checked = value;
    viewer.render();
  };
  on($('show-forces'), 'change', () => toggleForces($('show-forces').checked));
  on($('show-shadows'), 'change', () => {
    viewer.renderer.shadowMap.enabled = $('show-shadows').checked;
    viewer.scene.traverse((o) => o.material && (o.material.needsUpdate = true));
    viewer.render();
  });

  // Signals.
  const signalList = $('signal-list');
  const filter = $('signal-filter');
  const renderSignals = () => {
    const f = filter.value.toLowerCase();
    signalList.replaceChildren(
      ...rec.header.signals
        .map((s, i) => [s, i])
        .filter(([s]) => s.name.toLowerCase().includes(f))
        .map(([s, i]) => {
          const label = document.createElement('label');
          const box = document.createElement('input');
          box.type = 'checkbox';
          box.checked = viewer.plots.selected.includes(i);
          box.addEventListener('change', () => {
            const sel = viewer.plots.selected.filter((k) => k !== i);
            if (box.checked) sel.push(i);
            viewer.plots.setSignals(sel.sort((a, b) => a - b));
            viewer.render();
          });
          label.title = s.location || '';
          label.append(box, s.name);
          return label;
        }),
    );
  };
  renderSignals();
  on(filter, 'input', renderSignals);

  // Help overlay.
  const help = $('help');
  help.innerHTML =
    '<h3>Keyboard shortcuts</h3><table>' +
    SHORTCUTS.map(
      ([k, what]) => `<tr><td>${k.replace(/([^ /+]+)/g, '<kbd>$1</kbd>')}</td><td>${what}</td></tr>`,
    ).join('') +
    '</table>';
  const toggleHelp = () => {
    help.hidden = !help.hidden;
  };
  on($('help-button'), 'click', toggleHelp);
  on(help, 'click', toggleHelp);

  // Files: picker and drag-and-drop.
  const input = $('file-input');
  on(input, 'change', () => input.files[0] && onOpenFile(input.files[0]));
  on(document, 'dragover', (e) => {
    e.preventDefault();
    document.body.classList.add('dragging');
  });
  on(document, 'dragleave', (e) => {
    if (e.relatedTarget === null) document.body.classList.remove('dragging');
  });
  on(document, 'drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    const file = e.dataTransfer.files[0];
    if (file) onOpenFile(file);
  });

  // Keyboard.
  const stepIteration = (d) => {
    const i = Math.min(Math.max(pb.iterationIndex + d, 0), rec.iterations.length - 1);
    viewer.setIteration(rec.iterations[i].iteration);
  };
  on(window, 'keydown', (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox')
      return;
    if (e.target instanceof HTMLSelectElement) return;
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const k = e.key;
    let handled = true;
    if (k === ' ') pb.toggle();
    else if (k === 'ArrowLeft') pb.step(e.shiftKey ? -10 : -1);
    else if (k === 'ArrowRight') pb.step(e.shiftKey ? 10 : 1);
    else if (k === 'Home') pb.seek(pb.start);
    else if (k === 'End') pb.seek(pb.end);
    else if (k === '[') pb.faster(-1);
    else if (k === ']') pb.faster(1);
    else if (k === '\\') pb.setSpeed(1);
    else if (k === 'f') viewer.setCamera('follow');
    else if (k === 'c') viewer.setCamera('fixed');
    else if (k === 't') viewer.setCamera('top');
    else if (k === 'v') viewer.setCamera('course');
    else if (k === 'r') viewer.resetCamera();
    else if (k === 'PageUp') stepIteration(-1);
    else if (k === 'PageDown') stepIteration(1);
    else if (k === 'g') toggleForces(!viewer.forces.enabled);
    else if (k === 'o') input.click();
    else if (k === '?') toggleHelp();
    else if (k === 'Escape') help.hidden = true;
    else handled = false;
    if (handled) e.preventDefault();
  });

  // Keep the transport bar and HUD in step with the timeline.
  const timeLabel = $('time-label');
  const playIcon = $('play');
  const hud = $('hud');
  viewer.onFrame = (p, frame) => {
    timeline.min = p.start;
    timeline.max = p.end;
    timeline.value = p.time;
    timeLabel.textContent = `${formatTime(p.time)} / ${formatTime(p.end)}`;
    if (playIcon.dataset.playing !== String(p.playing)) {
      playIcon.dataset.playing = String(p.playing);
      playIcon
        .querySelector('path')
        .setAttribute('d', p.playing ? 'M3 2h4v12H3zM9 2h4v12H9z' : 'M4 2v12l10-6z');
    }
    if (Number(speed.value) !== p.speed) speed.value = p.speed;
    if (Number(itSelect.value) !== p.iterationInfo?.iteration) itSelect.value = p.iterationInfo?.iteration;
    hud.textContent = `frame ${frame}  ·  ${p.speed}×  ·  ${viewer.rig.mode} camera  ·  ? for help`;
  };

  return () => cleanups.forEach((f) => f());
}

export { CAMERA_MODES };
