// Readout: the selected body's world pose and every joint's values, as recorded in the frame at or
// before the current time (never interpolated). Joint values are the header's `joints` q slices.

const fmt = (v) => (Number.isFinite(v) ? v.toFixed(4) : String(v));

export class Readout {
  constructor(container, rec) {
    this.rec = rec;
    this.container = container;
    container.innerHTML = `
      <div class="readout-pose">
        <div class="readout-head"><span class="readout-body"></span><span class="readout-time"></span></div>
        <table class="kv"><tbody>
          <tr><th>position</th><td class="pos"></td></tr>
          <tr><th>quaternion</th><td class="quat"></td></tr>
        </tbody></table>
      </div>
      <table class="joints"><thead><tr><th>joint</th><th>type</th><th>q</th></tr></thead><tbody></tbody></table>`;
    this.el = {
      body: container.querySelector('.readout-body'),
      time: container.querySelector('.readout-time'),
      pos: container.querySelector('.pos'),
      quat: container.querySelector('.quat'),
    };
    const tbody = container.querySelector('.joints tbody');
    this.jointCells = rec.header.joints.map((j) => {
      const tr = document.createElement('tr');
      tr.innerHTML = `<td></td><td class="type"></td><td class="num"></td>`;
      tr.children[0].textContent = j.name;
      tr.children[1].textContent = j.type || '';
      tbody.append(tr);
      return tr.children[2];
    });
    this.last = { frame: -1, body: -1 };
  }

  /** The values shown for a frame and a body index. */
  values(frame, body) {
    const { rec } = this;
    const o = (frame * rec.B + body) * 7;
    const P = rec.poses;
    const joints = {};
    for (const j of rec.header.joints) {
      joints[j.name] = Array.from(
        rec.q.subarray(frame * rec.Q + j.q_index, frame * rec.Q + j.q_index + j.nq),
      );
    }
    return {
      time: rec.time[frame],
      iteration: rec.iteration[frame],
      body: rec.header.bodies[body]?.name ?? null,
      position: body >= 0 ? [P[o], P[o + 1], P[o + 2]] : null,
      quaternion: body >= 0 ? [P[o + 3], P[o + 4], P[o + 5], P[o + 6]] : null,
      joints,
    };
  }

  update(frame, body) {
    if (frame === this.last.frame && body === this.last.body) return;
    this.last = { frame, body };
    const { rec } = this;
    const v = this.values(frame, body);
    this.el.body.textContent = v.body ?? '(no body)';
    this.el.time.textContent = `frame ${frame}  t = ${v.time.toFixed(4)} s`;
    this.el.pos.textContent = v.position ? v.position.map(fmt).join('  ') : '';
    this.el.quat.textContent = v.quaternion ? v.quaternion.map(fmt).join('  ') : '';
    const base = frame * rec.Q;
    rec.header.joints.forEach((j, i) => {
      let text = '';
      for (let k = 0; k < j.nq; k++) text += (k ? '  ' : '') + fmt(rec.q[base + j.q_index + k]);
      this.jointCells[i].textContent = text;
    });
  }
}
