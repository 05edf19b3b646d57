// JS port of lib/render/frame_state.{h,cpp}: what one frame needs, at a keyframe or at any
// time in between (docs/rendering.md "Keyframe interpolation" — the reference renderer and
// this viewer both implement that rule; tests/web compares the two numerically).
// Plain data, no three.js, so node can import it for the port check.
//
// Interpolation between keyframes k and k+1 at w = (t - t_k) / (t_{k+1} - t_k):
// an orbit about the target: target lerp, orientation slerp of the two look-at rotations (Eigen's slerp, ported below so
// the two agree to rounding), eye–target distance lerp, eye = target − forward·distance; fov, ipd, convergence, threshold,
// colours, aggressiveness lerp; the light lerped in each keyframe's camera frame and taken
// back to world with the interpolated camera; per-vertex offsets and ridge thresholds
// lerped in float32 as the C++ does; lines and pose animation of the nearer keyframe (w < 0.5: k). Outside
// the range: clamped to the first/last keyframe. At a keyframe's time: that keyframe.

const f32 = Math.fround;

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.sqrt(dot(a, a));
const normalized = (a) => {
  const n2 = dot(a, a);
  return n2 > 0 ? scale(a, 1 / Math.sqrt(n2)) : a.slice();
};
const lerp = (a, b, w) => a + (b - a) * w;
const lerp3 = (a, b, w) => [lerp(a[0], b[0], w), lerp(a[1], b[1], w), lerp(a[2], b[2], w)];
// R (3x3, rows) times v, and R^T times v.
const mulRows = (R, v) => [dot(R[0], v), dot(R[1], v), dot(R[2], v)];
const mulCols = (R, v) => add(add(scale(R[0], v[0]), scale(R[1], v[1])), scale(R[2], v[2]));

export const vec = { sub, add, scale, dot, cross, norm, normalized };

// World -> camera rotation of a look-at camera: rows right, up, backward (-forward).
export function lookAtRotation(eye, target, up) {
  const f = normalized(sub(target, eye));
  const r = normalized(cross(f, up));
  const u = cross(r, f);
  return [r, u, scale(f, -1)];
}

// Eigen::Quaterniond(Matrix3d) (Shoemake): returns [x, y, z, w].
function quatFromMatrix(m) {
  const q = [0, 0, 0, 0];
  let t = m[0][0] + m[1][1] + m[2][2];
  if (t > 0) {
    t = Math.sqrt(t + 1.0);
    q[3] = 0.5 * t;
    t = 0.5 / t;
    q[0] = (m[2][1] - m[1][2]) * t;
    q[1] = (m[0][2] - m[2][0]) * t;
    q[2] = (m[1][0] - m[0][1]) * t;
  } else {
    let i = 0;
    if (m[1][1] > m[0][0]) i = 1;
    if (m[2][2] > m[i][i]) i = 2;
    const j = (i + 1) % 3;
    const k = (j + 1) % 3;
    t = Math.sqrt(m[i][i] - m[j][j] - m[k][k] + 1.0);
    q[i] = 0.5 * t;
    t = 0.5 / t;
    q[3] = (m[k][j] - m[j][k]) * t;
    q[j] = (m[j][i] + m[i][j]) * t;
    q[k] = (m[k][i] + m[i][k]) * t;
  }
  return q;
}

// Eigen's QuaternionBase::slerp.
function slerp(a, b, t) {
  const one = 1 - Number.EPSILON;
  const d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const absD = Math.abs(d);
  let s0, s1;
  if (absD >= one) {
    s0 = 1 - t;
    s1 = t;
  } else {
    const theta = Math.acos(absD);
    const sinTheta = Math.sin(theta);
    s0 = Math.sin((1 - t) * theta) / sinTheta;
    s1 = Math.sin(t * theta) / sinTheta;
  }
  if (d < 0) s1 = -s1;
  return [0, 1, 2, 3].map((c) => s0 * a[c] + s1 * b[c]);
}

// Eigen's QuaternionBase::toRotationMatrix (rows).
function quatToMatrix([x, y, z, w]) {
  const tx = 2 * x, ty = 2 * y, tz = 2 * z;
  const twx = tx * w, twy = ty * w, twz = tz * w;
  const txx = tx * x, txy = ty * x, txz = tz * x;
  const tyy = ty * y, tyz = tz * y, tzz = tz * z;
  return [
    [1 - (tyy + tzz), txy - twz, txz + twy],
    [txy + twz, 1 - (txx + tzz), tyz - twx],
    [txz - twy, tyz + twx, 1 - (txx + tyy)],
  ];
}

// Per-vertex arrays of a keyframe record: `attribute(name)` returns the decoded
// Float32Array of a custom attribute (its glTF name, e.g. "_SHADING_OFFSET_0") or null.
function keyframeArray(record, key, attribute) {
  const name = record[key];
  return name ? attribute(name) || null : null;
}

export function frameAtKeyframe(root, k, attribute = () => null) {
  const kf = root.keyframes[k];
  return {
    time: kf.time,
    camera: {
      eye: kf.camera.eye.slice(),
      target: kf.camera.target.slice(),
      up: kf.camera.up.slice(),
      fov_y_deg: kf.camera.fov_y_deg,
    },
    ipd: kf.ipd,
    convergence: kf.convergence,
    toon_threshold: kf.toon_threshold,
    bright_color: kf.bright_color.slice(),
    dark_color: kf.dark_color.slice(),
    light: kf.light.slice(),
    light_initial: kf.light_initial.slice(),
    aggressiveness: kf.aggressiveness,
    shading_offset: keyframeArray(kf, 'shading_offset', attribute),
    ridge_threshold: keyframeArray(kf, 'ridge_threshold', attribute),
    nearest_keyframe: k,
    weight: 0,
    // The animation whose pose the frame shows (issue 22): the nearest keyframe's, at `time`
    // (-1: the rest pose), as FrameState::animation.
    animation: Number.isInteger(kf.animation) ? kf.animation : -1,
  };
}

// LerpArray of frame_state.cpp, in float32 arithmetic: a + (b - a) * wf.
function lerpArray(a, b, w) {
  if (!a || !b || a.length !== b.length) return w < 0.5 ? a : b;
  const r = new Float32Array(a.length);
  const wf = f32(w);
  for (let i = 0; i < a.length; i++) r[i] = f32(a[i] + f32(f32(b[i] - a[i]) * wf));
  return r;
}

function lightAt(ka, kb, la, lb, eye, R, w) {
  const Ra = lookAtRotation(ka.camera.eye, ka.camera.target, ka.camera.up);
  const Rb = lookAtRotation(kb.camera.eye, kb.camera.target, kb.camera.up);
  const ca = mulRows(Ra, sub(la, ka.camera.eye));
  const cb = mulRows(Rb, sub(lb, kb.camera.eye));
  return add(eye, mulCols(R, lerp3(ca, cb, w)));
}

// Precondition: at least one keyframe, times strictly increasing (the bake guarantees it).
export function frameAtTime(root, time, attribute = () => null) {
  const ks = root.keyframes;
  if (ks.length === 1 || time <= ks[0].time) return frameAtKeyframe(root, 0, attribute);
  if (time >= ks[ks.length - 1].time) return frameAtKeyframe(root, ks.length - 1, attribute);
  let k = 0;
  while (k + 1 < ks.length && ks[k + 1].time <= time) ++k;
  if (ks[k].time === time) return frameAtKeyframe(root, k, attribute);
  const a = ks[k];
  const b = ks[k + 1];
  const w = (time - a.time) / (b.time - a.time);

  const f = frameAtKeyframe(root, w < 0.5 ? k : k + 1, attribute); // lines of the nearer one
  f.time = time;
  f.weight = w;
  const Ra = lookAtRotation(a.camera.eye, a.camera.target, a.camera.up);
  const Rb = lookAtRotation(b.camera.eye, b.camera.target, b.camera.up);
  const R = quatToMatrix(slerp(quatFromMatrix(Ra), quatFromMatrix(Rb), w));
  // An orbit about the target (docs/rendering.md): target lerp, distance lerp, eye behind it.
  const target = lerp3(a.camera.target, b.camera.target, w);
  const dist = lerp(norm(sub(a.camera.target, a.camera.eye)), norm(sub(b.camera.target, b.camera.eye)), w);
  const forward = scale(R[2], -1);
  const eye = sub(target, scale(forward, dist));
  f.camera.eye = eye;
  f.camera.target = target;
  f.camera.up = R[1].slice();
  f.camera.fov_y_deg = lerp(a.camera.fov_y_deg, b.camera.fov_y_deg, w);
  f.ipd = lerp(a.ipd, b.ipd, w);
  f.convergence = lerp(a.convergence, b.convergence, w);
  f.toon_threshold = lerp(a.toon_threshold, b.toon_threshold, w);
  f.bright_color = lerp3(a.bright_color, b.bright_color, w);
  f.dark_color = lerp3(a.dark_color, b.dark_color, w);
  f.aggressiveness = lerp(a.aggressiveness, b.aggressiveness, w);
  f.light = lightAt(a, b, a.light, b.light, eye, R, w);
  f.light_initial = lightAt(a, b, a.light_initial, b.light_initial, eye, R, w);
  f.shading_offset = lerpArray(keyframeArray(a, 'shading_offset', attribute),
                               keyframeArray(b, 'shading_offset', attribute), w);
  f.ridge_threshold = lerpArray(keyframeArray(a, 'ridge_threshold', attribute),
                                keyframeArray(b, 'ridge_threshold', attribute), w);
  return f;
}
