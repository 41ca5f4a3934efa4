// Iteration-duration chart of a training run (as the thesis' figure 7.12): iteration on x,
// duration on y; each point coloured by how the iteration ended. Clicking a point selects that
// iteration. Durations come from the iteration-end records, or the last frame of an iteration
// without one.

import uPlot from 'uplot';

const END_COLOURS = { succeeded: '#2e9d57', failed: '#d1495b', 'time limit': '#6b7785' };

export class IterationChart {
  constructor(container, rec, onPick) {
    this.rec = rec;
    this.current = null;
    this.points = rec.iterations.map((it) => ({
      iteration: it.iteration,
      duration: it.duration,
      end: it.end,
    }));
    const xs = Float64Array.from(this.points, (p) => p.iteration);
    const ys = Float64Array.from(this.points, (p) => p.duration);
    const draw = (u) => {
      const { ctx } = u;
      const r = 4 * devicePixelRatio;
      ctx.save();
      for (let i = 0; i < xs.length; i++) {
        const x = u.valToPos(xs[i], 'x', true);
        const y = u.valToPos(ys[i], 'y', true);
        ctx.beginPath();
        ctx.arc(x, y, this.points[i].iteration === this.current ? r * 1.6 : r, 0, 2 * Math.PI);
        ctx.fillStyle = END_COLOURS[this.points[i].end] || '#30638e';
        ctx.fill();
        if (this.points[i].iteration === this.current) {
          ctx.lineWidth = 2 * devicePixelRatio;
          ctx.strokeStyle = '#1d2330';
          ctx.stroke();
        }
      }
      ctx.restore();
    };
    this.u = new uPlot(
      {
        width: Math.max(container.clientWidth - 4, 200),
        height: 150,
        legend: { show: false },
        cursor: { show: false, drag: { x: false, y: false } },
        select: { show: false },
        scales: {
          x: { time: false, range: (u, lo, hi) => [lo - 0.5, hi + 0.5] },
          y: { range: (u, lo, hi) => [0, hi * 1.1 || 1] },
        },
        axes: [
          {
            label: 'iteration',
            labelSize: 16,
            size: 34,
            font: '10px system-ui',
            labelFont: '11px system-ui',
            stroke: '#5b6472',
            grid: { stroke: '#e6e9ee' },
            incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000],
          },
          {
            label: 'duration (s)',
            labelSize: 16,
            size: 48,
            font: '10px system-ui',
            labelFont: '11px system-ui',
            stroke: '#5b6472',
            grid: { stroke: '#e6e9ee' },
          },
        ],
        series: [{}, { stroke: '#9aa6b6', width: 1, points: { show: false } }],
        hooks: { draw: [draw] },
      },
      [xs, ys],
      container,
    );
    this.u.over.style.cursor = 'pointer';
    this.u.over.addEventListener('click', (e) => {
      let best = -1;
      let bestD = Infinity;
      for (let i = 0; i < xs.length; i++) {
        const d = Math.hypot(
          this.u.valToPos(xs[i], 'x') - e.offsetX,
          this.u.valToPos(ys[i], 'y') - e.offsetY,
        );
        if (d < bestD) {
          bestD = d;
          best = i;
        }
      }
      if (best >= 0 && bestD < 30) onPick(this.points[best].iteration);
    });
    new ResizeObserver(() => {
      const width = Math.max(container.clientWidth - 4, 200);
      if (Math.abs(width - this.u.width) > 2) this.u.setSize({ width, height: 150 });
    }).observe(container);
  }

  setCurrent(iteration) {
    if (iteration === this.current) return;
    this.current = iteration;
    this.u.redraw(false);
  }

  list() {
    return this.points.map(({ iteration, duration }) => ({ iteration, duration }));
  }
}
