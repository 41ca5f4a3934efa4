// Recording parser: reads a `.dysonrec` file (docs/recording.md, format version 1) into typed
// arrays, one per field, so that the rest of the viewer never touches the bytes again.
//
// The result (a `Recording`):
//   header        the parsed JSON header
//   frameCount    N, the number of complete frames
//   B, C, Q, S    bodies, contact points, joint coordinates, signals per frame
//   time          Float64Array(N)      simulated time since the iteration began
//   iteration     Uint32Array(N)
//   poses         Float32Array(N*7*B)  per frame, per body: x y z qx qy qz qw
//   contacts      Float32Array(N*8*C)  per frame, per contact: x y z state fn fx fy fz
//   q             Float32Array(N*Q)
//   signals       [Float64Array(N)] one column per signal (what uPlot wants)
//   iterations    [{iteration, start_frame, end_frame, duration, end}] end_frame inclusive;
//                 end is 'time limit' | 'failed' | 'succeeded' | null (no iteration-end record)
//   truncated     null, or {bytes} after the last complete record

export const READER_VERSION = 1;
const MAGIC = 'DYSONREC';
const TAG_FRAME = 1;
const TAG_ITERATION_END = 2;
const END_NAMES = ['time limit', 'failed', 'succeeded'];

export class RecordingError extends Error {}

/** Number of joint coordinates Q: the header's `nq` if present, else the end of the last joint's
 *  q slice. */
function jointCoordinates(header) {
  if (Number.isInteger(header.nq)) return header.nq;
  let q = 0;
  for (const j of header.joints || []) q = Math.max(q, (j.q_index || 0) + (j.nq || 0));
  return q;
}

export function signalOffset(B, C, Q) {
  const raw = 16 + 4 * (7 * B + 8 * C + Q);
  return Math.ceil(raw / 8) * 8;
}

/** Parses a recording from an ArrayBuffer (or a typed array view of one). */
export function parseRecording(input) {
  const bytes =
    input instanceof Uint8Array
      ? input
      : new Uint8Array(input.buffer ? input.buffer : input, input.byteOffset || 0, input.byteLength);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const size = bytes.byteLength;
  if (size < 16 || String.fromCharCode(...bytes.subarray(0, 8)) !== MAGIC) {
    throw new RecordingError('not a Dyson recording');
  }
  const version = view.getUint32(8, true);
  if (version > READER_VERSION) {
    throw new RecordingError(
      `recording version ${version} is newer than this viewer (reads version ${READER_VERSION})`,
    );
  }
  if (version < 1) throw new RecordingError(`recording version ${version} is not valid`);
  const headerLength = view.getUint32(12, true);
  if (16 + headerLength > size) throw new RecordingError('recording header is truncated');
  let header;
  try {
    header = JSON.parse(new TextDecoder('utf-8').decode(bytes.subarray(16, 16 + headerLength)));
  } catch (e) {
    throw new RecordingError(`recording header is not valid JSON: ${e.message}`);
  }
  header.bodies ||= [];
  header.joints ||= [];
  header.visuals ||= [];
  header.contacts ||= [];
  header.signals ||= [];
  header.terrain ||= { pieces: [] };
  header.terrain.pieces ||= [];

  const B = header.bodies.length;
  const C = header.contacts.length;
  const Q = jointCoordinates(header);
  const S = header.signals.length;
  const frameBytes = header.frame_bytes;
  const sigOff = signalOffset(B, C, Q);
  if (!Number.isInteger(frameBytes) || frameBytes < sigOff + 8 * S) {
    throw new RecordingError(
      `recording header: frame_bytes ${frameBytes} is too small for ${B} bodies, ${C} contacts, ` +
        `${Q} joint coordinates and ${S} signals (needs ${sigOff + 8 * S})`,
    );
  }

  // First pass: find the records (offsets of frames, iteration ends) and where the file stops.
  const frameOffsets = [];
  const iterationEnds = new Map();
  let pos = 16 + headerLength;
  let truncated = null;
  while (pos < size) {
    if (pos + 8 > size) {
      truncated = { bytes: size - pos };
      break;
    }
    const tag = view.getUint32(pos, true);
    const length = view.getUint32(pos + 4, true);
    if (pos + 8 + length > size) {
      truncated = { bytes: size - pos };
      break;
    }
    const payload = pos + 8;
    if (tag === TAG_FRAME) {
      if (length < frameBytes) {
        throw new RecordingError(`frame record at byte ${pos} is ${length} bytes, less than frame_bytes`);
      }
      frameOffsets.push(payload);
    } else if (tag === TAG_ITERATION_END && length >= 16) {
      const it = view.getUint32(payload, true);
      iterationEnds.set(it, {
        end: END_NAMES[view.getUint32(payload + 4, true)] ?? null,
        duration: view.getFloat64(payload + 8, true),
      });
    }
    pos = payload + length;
  }

  // Second pass: copy the fields into typed arrays.
  const N = frameOffsets.length;
  const time = new Float64Array(N);
  const iteration = new Uint32Array(N);
  const poses = new Float32Array(N * 7 * B);
  const contacts = new Float32Array(N * 8 * C);
  const q = new Float32Array(N * Q);
  const signals = header.signals.map(() => new Float64Array(N));
  const nPose = 7 * B;
  const nContact = 8 * C;
  for (let f = 0; f < N; f++) {
    const o = frameOffsets[f];
    time[f] = view.getFloat64(o, true);
    iteration[f] = view.getUint32(o + 8, true);
    let p = o + 16;
    const pb = f * nPose;
    for (let k = 0; k < nPose; k++, p += 4) poses[pb + k] = view.getFloat32(p, true);
    const cb = f * nContact;
    for (let k = 0; k < nContact; k++, p += 4) contacts[cb + k] = view.getFloat32(p, true);
    const qb = f * Q;
    for (let k = 0; k < Q; k++, p += 4) q[qb + k] = view.getFloat32(p, true);
    p = o + sigOff;
    for (let s = 0; s < S; s++, p += 8) signals[s][f] = view.getFloat64(p, true);
  }

  // Iterations: runs of frames carrying the same iteration number.
  const iterations = [];
  for (let f = 0; f < N; f++) {
    const k = iteration[f];
    const last = iterations[iterations.length - 1];
    if (last && last.iteration === k) last.end_frame = f;
    else iterations.push({ iteration: k, start_frame: f, end_frame: f, duration: 0, end: null });
  }
  for (const it of iterations) {
    const rec = iterationEnds.get(it.iteration);
    if (rec) {
      it.duration = rec.duration;
      it.end = rec.end;
    } else {
      it.duration = time[it.end_frame];
    }
  }

  return {
    header,
    version,
    frameCount: N,
    B,
    C,
    Q,
    S,
    time,
    iteration,
    poses,
    contacts,
    q,
    signals,
    iterations,
    truncated,
  };
}

/** Index of the last frame in [lo, hi] whose time is <= t (lo if t is before them all). */
export function frameAtOrBefore(time, lo, hi, t) {
  if (t <= time[lo]) return lo;
  if (t >= time[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

/** Decodes base64 text (whitespace allowed) into bytes. */
export function decodeBase64(text) {
  const clean = text.replace(/\s+/g, '');
  const binary = atob(clean);
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
  return out;
}
