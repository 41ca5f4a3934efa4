// Time plots of chosen signals (uPlot, typed arrays): one strip chart per signal over the current
// iteration, with a cursor locked to the 3-D view's time. Clicking or dragging a plot scrubs.

import uPlot from 'uplot';

const COLORS = ['#30638e', '#d1495b', '#00798c', '#edae49', '#6a4c93', '#3c9d5d', '#e07a5f', '#003d5b'];

function format(v) {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(4);
  return v.toFixed(4);
}

/**
 * The y range of a signal's plot: uPlot's own (the data, padded) for a signal that varies; for
 * one that stays constant, where uPlot would span 0 to 100 for 0 (and 0 to 2v for v), a small
 * range centred on it: -1 to 1 around 0, v -+ 10 % of |v| otherwise, so that the line sits in
 * the middle and the tics read its value.
 */
export function signalRange(min, max) {
  if (min == null || max == null) return [-1, 1]; // no finite value to show
  const size = Math.max(Math.abs(min), Math.abs(max));
  if (!(max - min <= 1e-12 * size)) return uPlot.rangeNum(min, max, 0.1, true);
  const centre = (min + max) / 2;
  const half = centre === 0 ? 1 : 0.1 * Math.abs(centre);
  return [centre - half, centre + half];
}

export class Plots {
  constructor(container, rec, onScrub) {
    this.container = container;
    this.rec = rec;
    this.onScrub = onScrub;
    this.charts = [];
    this.selected = [];
    this.range = null;
    this.frame = 0;
    this.time = 0;
    this.width = 400;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
  }

  setSignals(indices) {
    this.selected = indices.filter((i) => i >= 0 && i < this.rec.S);
    this.rebuild();
  }

  setRange(range) {
    this.range = range;
    this.rebuild();
  }

  rebuild() {
    this.width = Math.max((this.container.clientWidth || this.width + 4) - 4, 200);
    for (const c of this.charts) c.u.destroy();
    this.container.replaceChildren();
    this.charts = [];
    if (!this.range) return;
    const [first, last] = this.range;
    const xs = this.rec.time.subarray(first, last + 1);
    for (const [n, s] of this.selected.entries()) {
      const colour = COLORS[n % COLORS.length];
      const box = document.createElement('div');
      box.className = 'plot';
      const title = document.createElement('div');
      title.className = 'plot-title';
      const name = document.createElement('span');
      name.textContent = this.rec.header.signals[s].name;
      name.style.color = colour;
      const value = document.createElement('span');
      value.className = 'plot-value';
      title.append(name, value);
      box.append(title);
      this.container.append(box);
      const ys = this.rec.signals[s].subarray(first, last + 1);
      const u = new uPlot(
        {
          width: this.width,
          height: 96,
          legend: { show: false },
          cursor: { show: false, drag: { x: false, y: false } },
          select: { show: false },
          scales: { x: { time: false }, y: { range: (self, min, max) => signalRange(min, max) } },
          axes: [
            {
              size: 22,
              font: '10px system-ui',
              stroke: '#5b6472',
              grid: { stroke: '#e6e9ee' },
              ticks: { show: false },
            },
            {
              size: 52,
              font: '10px system-ui',
              stroke: '#5b6472',
              grid: { stroke: '#e6e9ee' },
              ticks: { show: false },
            },
          ],
          series: [{}, { stroke: colour, width: 1.5, points: { show: false } }],
        },
        [xs, ys],
        box,
      );
      const line = document.createElement('div');
      line.className = 'plot-cursor';
      u.over.append(line);
      const scrub = (e) => this.onScrub(u.posToVal(e.offsetX, 'x'));
      u.over.addEventListener('pointerdown', (e) => {
        u.over.setPointerCapture(e.pointerId);
        scrub(e);
        const move = (ev) => scrub(ev);
        const up = () => {
          u.over.removeEventListener('pointermove', move);
          u.over.removeEventListener('pointerup', up);
        };
        u.over.addEventListener('pointermove', move);
        u.over.addEventListener('pointerup', up);
      });
      this.charts.push({ u, line, value, signal: s });
    }
    this.setCursor(this.time, this.frame);
  }

  resize() {
    if (!this.container.clientWidth) return;
    const width = Math.max(this.container.clientWidth - 4, 200);
    if (Math.abs(width - this.width) < 2) return;
    this.width = width;
    for (const c of this.charts) c.u.setSize({ width, height: 96 });
    this.setCursor(this.time, this.frame);
  }

  /** Moves the cursor to time t; values shown are those of frame (at or before t). */
  setCursor(t, frame) {
    this.time = t;
    this.frame = frame;
    for (const c of this.charts) {
      const x = c.u.valToPos(t, 'x');
      c.line.style.transform = `translateX(${x}px)`;
      c.value.textContent = format(this.rec.signals[c.signal][frame]);
    }
  }

  /** The y range the plot of a signal shows ([min, max]), or null if it is not plotted. */
  yRangeOf(signal) {
    const chart = this.charts.find((c) => c.signal === signal);
    return chart ? [chart.u.scales.y.min, chart.u.scales.y.max] : null;
  }

  /** The value the plot of a signal shows at the cursor. */
  valueAt(signal) {
    return this.rec.signals[signal][this.frame];
  }
}
