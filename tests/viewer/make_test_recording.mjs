#!/usr/bin/env node
// Writes a valid Dyson recording (docs/recording.md, format version 1) of a synthetic robot, and
// optionally the matching trace CSV, for the viewer's tests and benchmark.
//
//   node make_test_recording.mjs --out FILE.dysonrec [--trace FILE.csv] [options]
//     --model pendulum|biped  pendulum (default): a floating box carrying a 2-link leg with two
//                             contact points and an STL mesh; biped: 19 bodies, 8 contact points,
//                             40 signals (the size of the biped, for the render-speed benchmark)
//     --iterations N          a training run of N iterations (default 3; 1 = not a training run)
//     --duration S            seconds of the first iteration (default 4; later ones vary)
//     --frames N              total frames instead of --duration (biped benchmark: 18000)
//     --no-last-end           omit the last iteration's iteration-end record
//     --truncate BYTES        cut BYTES off the end of the file
//     --version V             write format version V (to test refusal of newer versions)
//     --magic TEXT            write another magic (to test "not a Dyson recording")
// Frames are taken every 4th step of dt = 1/240 s (record rate 60 Hz); the trace has a row for
// every step, so every frame's time is also a trace row's time, with the same f64 values.

import { writeFileSync } from "node:fs";

const argv = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv[i + 1] : fallback;
};
const flag = (name) => argv.includes(name);

// ---- quaternions (x y z w) ----
const qmul = (a, b) => [
  a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
  a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
  a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
  a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
];
const qaxis = (axis, angle) => {
  const s = Math.sin(angle / 2);
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
};
const rotate = (q, v) => {
  const [x, y, z, w] = q;
  const cx = y * v[2] - z * v[1];
  const cy = z * v[0] - x * v[2];
  const cz = x * v[1] - y * v[0];
  return [
    v[0] + 2 * (w * cx + y * cz - z * cy),
    v[1] + 2 * (w * cy + z * cx - x * cz),
    v[2] + 2 * (w * cz + x * cy - y * cx),
  ];
};
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];

// ---- models ----
// A body: {name, parent, offset (joint origin in the parent's frame), type, axis, amp, phase, visuals}
function pendulum() {
  const bodies = [
    { name: "base", parent: -1, type: "floating" },
    {
      name: "upper",
      parent: 0,
      offset: [0, 0, -0.1],
      type: "revolute",
      axis: [0, 1, 0],
      amp: 0.5,
      phase: 0,
    },
    {
      name: "lower",
      parent: 1,
      offset: [0, 0, -0.4],
      type: "revolute",
      axis: [0, 1, 0],
      amp: 0.3,
      bias: 0.4,
      phase: 1,
    },
  ];
  // A tetrahedron as binary STL, to exercise the mesh loader.
  const tri = [
    [
      [0, 0, 0],
      [0.1, 0, 0],
      [0, 0.1, 0],
    ],
    [
      [0, 0, 0],
      [0, 0.1, 0],
      [0, 0, 0.1],
    ],
    [
      [0, 0, 0],
      [0, 0, 0.1],
      [0.1, 0, 0],
    ],
    [
      [0.1, 0, 0],
      [0, 0, 0.1],
      [0, 0.1, 0],
    ],
  ];
  const stl = Buffer.alloc(84 + 50 * tri.length);
  stl.writeUInt32LE(tri.length, 80);
  tri.forEach((t, i) =>
    t.flat().forEach((v, k) => stl.writeFloatLE(v, 84 + 50 * i + 12 + 4 * k)),
  );
  const visuals = [
    {
      body: 0,
      link: "base",
      origin: { xyz: [0, 0, 0], quat: [0, 0, 0, 1] },
      geometry: { type: "box", size: [0.4, 0.3, 0.2] },
      color: [0.3, 0.45, 0.7, 1],
      generated: false,
    },
    {
      body: 0,
      link: "base",
      origin: { xyz: [0.12, -0.05, 0.1], quat: [0, 0, 0, 1] },
      geometry: {
        type: "mesh",
        format: "stl",
        data: stl.toString("base64"),
        scale: [1, 1, 1],
      },
      color: [0.85, 0.5, 0.2, 1],
      generated: false,
    },
    {
      body: 1,
      link: "upper",
      origin: { xyz: [0, 0, -0.2], quat: [0, 0, 0, 1] },
      geometry: { type: "capsule", radius: 0.04, length: 0.32 },
      color: [0.8, 0.8, 0.82, 1],
      generated: false,
    },
    {
      body: 1,
      link: "upper",
      origin: { xyz: [0, 0, 0], quat: [0.7071068, 0, 0, 0.7071068] },
      geometry: { type: "cylinder", radius: 0.05, length: 0.12 },
      color: [0.25, 0.25, 0.3, 1],
      generated: false,
    },
    {
      body: 2,
      link: "lower",
      origin: { xyz: [0, 0, -0.22], quat: [0, 0, 0, 1] },
      geometry: { type: "capsule", radius: 0.035, length: 0.37 },
      color: [0.8, 0.8, 0.82, 1],
      generated: false,
    },
    {
      body: 2,
      link: "lower",
      origin: { xyz: [0, 0, -0.45], quat: [0, 0, 0, 1] },
      geometry: { type: "sphere", radius: 0.045 },
      color: [0.2, 0.2, 0.22, 1],
      generated: true,
    },
    {
      body: -1,
      link: "marker",
      origin: { xyz: [0, 1.0, 0.1], quat: [0, 0, 0, 1] },
      geometry: { type: "sphere", radius: 0.1 },
      color: [0.9, 0.3, 0.3, 1],
      generated: false,
    },
  ];
  const contacts = [
    { name: "toe", body: 2, point: [0.05, 0, -0.47] },
    { name: "heel", body: 2, point: [-0.05, 0, -0.47] },
  ];
  return {
    system: "Pendulum",
    bodies,
    visuals,
    contacts,
    height: 0.85,
    speed: 0.45,
  };
}

function biped() {
  const bodies = [{ name: "pelvis", parent: -1, type: "floating" }];
  const visuals = [
    {
      body: 0,
      link: "pelvis",
      origin: { xyz: [0, 0, 0], quat: [0, 0, 0, 1] },
      geometry: { type: "box", size: [0.2, 0.3, 0.12] },
      color: [0.3, 0.45, 0.7, 1],
      generated: false,
    },
  ];
  const contacts = [];
  const link = (
    name,
    parent,
    offset,
    type,
    axis,
    amp,
    phase,
    length,
    radius,
  ) => {
    bodies.push({ name, parent, offset, type, axis, amp, phase });
    visuals.push({
      body: bodies.length - 1,
      link: name,
      origin: { xyz: [0, 0, -length / 2], quat: [0, 0, 0, 1] },
      geometry: {
        type: "capsule",
        radius,
        length: Math.max(Math.abs(length) - 2 * radius, 0.01),
      },
      color: [0.8, 0.8, 0.82, 1],
      generated: true,
    });
    return bodies.length - 1;
  };
  for (const [side, y, ph] of [
    ["l", 0.1, 0],
    ["r", -0.1, Math.PI],
  ]) {
    const hip = link(
      `${side}_hip`,
      0,
      [0, y, -0.08],
      "spherical",
      [1, 0, 0],
      0.4,
      ph,
      0.05,
      0.04,
    );
    const thigh = link(
      `${side}_thigh`,
      hip,
      [0, 0, -0.05],
      "revolute",
      [0, 1, 0],
      0.5,
      ph,
      0.38,
      0.05,
    );
    const shin = link(
      `${side}_shin`,
      thigh,
      [0, 0, -0.38],
      "revolute",
      [0, 1, 0],
      0.4,
      ph + 1,
      0.38,
      0.04,
    );
    const ankle = link(
      `${side}_ankle`,
      shin,
      [0, 0, -0.38],
      "revolute",
      [0, 1, 0],
      0.2,
      ph + 2,
      0.04,
      0.03,
    );
    const foot = link(
      `${side}_foot`,
      ankle,
      [0, 0, -0.04],
      "revolute",
      [1, 0, 0],
      0.05,
      ph,
      0.04,
      0.03,
    );
    for (const [dx, dy] of [
      [0.1, 0.04],
      [0.1, -0.04],
      [-0.05, 0.04],
      [-0.05, -0.04],
    ]) {
      contacts.push({
        name: `${side}_foot_${contacts.length}`,
        body: foot,
        point: [dx, dy, -0.05],
      });
    }
  }
  for (const [side, y, ph] of [
    ["l", 0.2, Math.PI],
    ["r", -0.2, 0],
  ]) {
    const sh = link(
      `${side}_shoulder`,
      0,
      [0, y, 0.4],
      "revolute",
      [0, 1, 0],
      0.4,
      ph,
      0.05,
      0.04,
    );
    const arm = link(
      `${side}_arm`,
      sh,
      [0, 0, -0.05],
      "revolute",
      [0, 1, 0],
      0.3,
      ph,
      0.28,
      0.035,
    );
    link(
      `${side}_forearm`,
      arm,
      [0, 0, -0.28],
      "revolute",
      [0, 1, 0],
      0.3,
      ph + 1,
      0.26,
      0.03,
    );
  }
  const torso = link(
    "torso",
    0,
    [0, 0, 0.06],
    "spherical",
    [0, 1, 0],
    0.05,
    0,
    -0.4,
    0.1,
  );
  link("neck", torso, [0, 0, 0.42], "revolute", [0, 0, 1], 0.2, 0, -0.08, 0.03);
  return {
    system: "Biped",
    bodies,
    visuals,
    contacts,
    height: 0.95,
    speed: 0.8,
  };
}

// ---- kinematics of the synthetic motion ----
function jointAngle(b, t) {
  return (b.bias || 0) + b.amp * Math.sin(2.5 * t + b.phase);
}
function forward(model, t, iteration) {
  const poses = [];
  for (const b of model.bodies) {
    if (b.parent < 0) {
      const x = model.speed * t * (1 + 0.1 * (iteration - 1));
      const p = [
        x,
        0.05 * Math.sin(0.7 * t),
        model.height + 0.04 * Math.sin(5 * t),
      ];
      const q = qmul(
        qaxis([0, 0, 1], 0.25 * Math.sin(0.8 * t)),
        qaxis([1, 0, 0], 0.08 * Math.sin(1.3 * t)),
      );
      poses.push({ p, q });
    } else {
      const parent = poses[b.parent];
      const p = add(parent.p, rotate(parent.q, b.offset));
      const q = qmul(parent.q, qaxis(b.axis, jointAngle(b, t)));
      poses.push({ p, q });
    }
  }
  return poses;
}

// ---- the file ----
const model = opt("--model", "pendulum") === "biped" ? biped() : pendulum();
const nIterations = Number(opt("--iterations", 3));
const training = nIterations > 1;
const dt = 1 / 240;
const stepsPerFrame = 4;
const joints = [];
let nq = 0;
model.bodies.forEach((b, i) => {
  const size = { floating: 7, spherical: 4, revolute: 1, prismatic: 1 }[b.type];
  joints.push({ name: b.name, body: i, type: b.type, q_index: nq, nq: size });
  nq += size;
});
const B = model.bodies.length;
const C = model.contacts.length;
const signalNames =
  model.system === "Biped"
    ? Array.from({ length: 40 }, (_, i) => ({
        name: `sig${i}`,
        type: i % 10 === 9 ? "bool" : "real",
        location: `biped.dnd:${i + 1}`,
      }))
    : [
        { name: "base.x", type: "real", location: "test.dnd:1" },
        { name: "base.z", type: "real", location: "test.dnd:2" },
        { name: "upper.q", type: "real", location: "test.dnd:3" },
        { name: "lower.q", type: "real", location: "test.dnd:4" },
        { name: "in_contact", type: "bool", location: "test.dnd:5" },
        { name: "energy", type: "real", location: "test.dnd:6" },
      ];
const S = signalNames.length;
const sigOffset = Math.ceil((16 + 4 * (7 * B + 8 * C + nq)) / 8) * 8;
const frameBytes = sigOffset + 8 * S;
const header = {
  format: "dyson-recording",
  version: 1,
  system: model.system,
  record_rate: 60,
  training,
  frame_bytes: frameBytes,
  bodies: model.bodies.map((b, i) => ({
    name: b.name,
    parent: b.parent,
    joint: b.name,
    joint_type: b.type,
    index: i,
  })),
  joints,
  visuals: model.visuals,
  contacts: model.contacts,
  terrain: {
    pieces: [
      {
        name: "ramp.up",
        polygon: [
          [1.5, -1.2],
          [2.7, -1.2],
          [2.7, 1.2],
          [1.5, 1.2],
        ],
        height_at_origin: -0.075,
        gradient: [0.05, 0],
      },
      {
        name: "ramp.top",
        polygon: [
          [2.7, -1.2],
          [3.5, -1.2],
          [3.5, 1.2],
          [2.7, 1.2],
        ],
        height_at_origin: 0.06,
        gradient: [0, 0],
      },
      {
        name: "ramp.down",
        polygon: [
          [3.5, -1.2],
          [4.7, -1.2],
          [4.7, 1.2],
          [3.5, 1.2],
        ],
        height_at_origin: 0.235,
        gradient: [-0.05, 0],
      },
    ],
  },
  signals: signalNames,
};
for (const b of header.bodies) delete b.index;

function signalValues(poses, t, iteration, contactState) {
  if (model.system === "Biped") {
    return Array.from({ length: S }, (_, i) =>
      i % 10 === 9
        ? Number(Math.sin(t * (i + 1)) > 0)
        : Math.sin(t * (0.3 + i * 0.1)) * (i + 1) + iteration,
    );
  }
  const [, b1, b2] = model.bodies;
  return [
    poses[0].p[0],
    poses[0].p[2],
    jointAngle(b1, t),
    jointAngle(b2, t),
    contactState.some((s) => s !== 0) ? 1 : 0,
    9.81 * poses[0].p[2] +
      0.5 * (model.speed * (1 + 0.1 * (iteration - 1))) ** 2,
  ];
}

const records = [];
const traceRows = [];
const frameTotal = opt("--frames") ? Number(opt("--frames")) : null;
const durations = [];
for (let k = 1; k <= nIterations; k++) {
  if (frameTotal)
    durations.push(
      Math.ceil(frameTotal / nIterations) * stepsPerFrame * dt * (1 - 1e-9),
    );
  else
    durations.push(
      Number(opt("--duration", 4)) * [1, 1.5, 0.75, 1.25][(k - 1) % 4],
    );
}
const endCodes = [2, 1, 0];
let frames = 0;
for (let k = 1; k <= nIterations; k++) {
  const steps = Math.floor(durations[k - 1] / dt);
  let lastT = 0;
  for (let n = 0; n <= steps; n++) {
    const t = n * dt;
    lastT = t;
    const poses = forward(model, t, k);
    const cpos = model.contacts.map((c) =>
      add(poses[c.body].p, rotate(poses[c.body].q, c.point)),
    );
    const state = cpos.map((p, i) =>
      p[2] < 0.06 ? (Math.sin(7 * t + i) > 0.3 ? 2 : 1) : 0,
    );
    const sig = signalValues(poses, t, k, state);
    traceRows.push([k, t, ...sig]);
    if (n % stepsPerFrame !== 0) continue;
    if (frameTotal && frames >= frameTotal) break;
    frames++;
    const buf = Buffer.alloc(8 + frameBytes);
    buf.writeUInt32LE(1, 0);
    buf.writeUInt32LE(frameBytes, 4);
    let o = 8;
    buf.writeDoubleLE(t, o);
    buf.writeUInt32LE(k, o + 8);
    o += 16;
    for (const { p, q } of poses)
      for (const v of [...p, ...q]) (buf.writeFloatLE(v, o), (o += 4));
    cpos.forEach((p, i) => {
      const fn = state[i] ? 30 + 20 * Math.sin(3 * t + i) : 0;
      const fx = state[i] === 2 ? 0.4 * fn : state[i] ? 0.1 * fn : 0;
      for (const v of [...p, state[i], fn, fx, 0, fn])
        (buf.writeFloatLE(v, o), (o += 4));
    });
    const q = [];
    model.bodies.forEach((b) => {
      if (b.type === "floating") q.push(...poses[0].p, ...poses[0].q);
      else if (b.type === "spherical")
        q.push(...qaxis(b.axis, jointAngle(b, t)));
      else q.push(jointAngle(b, t));
    });
    for (const v of q) (buf.writeFloatLE(v, o), (o += 4));
    o = 8 + sigOffset;
    for (const v of sig) (buf.writeDoubleLE(v, o), (o += 8));
    records.push(buf);
  }
  if (training && !(k === nIterations && flag("--no-last-end"))) {
    const buf = Buffer.alloc(24);
    buf.writeUInt32LE(2, 0);
    buf.writeUInt32LE(16, 4);
    buf.writeUInt32LE(k, 8);
    buf.writeUInt32LE(endCodes[(k - 1) % 3], 12);
    buf.writeDoubleLE(lastT, 16);
    records.push(buf);
  }
}

// An unknown record (tag 99) that readers must skip.
const unknown = Buffer.alloc(16);
unknown.writeUInt32LE(99, 0);
unknown.writeUInt32LE(8, 4);
records.splice(1, 0, unknown);

let json = JSON.stringify(header);
json += " ".repeat((8 - (Buffer.byteLength(json) % 8)) % 8);
const pre = Buffer.alloc(16);
pre.write(opt("--magic", "DYSONREC").padEnd(8, " ").slice(0, 8), 0, "latin1");
pre.writeUInt32LE(Number(opt("--version", 1)), 8);
pre.writeUInt32LE(Buffer.byteLength(json), 12);
let file = Buffer.concat([pre, Buffer.from(json), ...records]);
if (opt("--truncate"))
  file = file.subarray(0, file.length - Number(opt("--truncate")));
writeFileSync(opt("--out", "test.dysonrec"), file);

const trace = opt("--trace");
if (trace) {
  const head = [
    ...(training ? ["iteration"] : []),
    "time",
    ...signalNames.map((s) => s.name),
  ].join(",");
  const lines = traceRows.map((r) =>
    (training ? r : r.slice(1)).map((v) => String(v)).join(","),
  );
  writeFileSync(trace, [head, ...lines].join("\n") + "\n");
}
console.log(
  `${opt("--out", "test.dysonrec")}: ${frames} frames, ${B} bodies, ${C} contacts, nq ${nq}, ${S} signals, ${file.length} bytes`,
);
