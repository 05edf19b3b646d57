// JS port of lib/view/camera.{h,cpp} (thesis §3.1, Fig. 3.2-3.3): the center camera of a
// frame with near/far from the mesh bounds (MakeCamera) and the off-axis eyes of a
// StereoRig (StereoRig::View). OpenGL conventions, column-vector matrices returned in
// column-major order (three.js Matrix4.fromArray and WebGL take that order). No three.js.
import { vec } from './frame_state.js';

const { sub, add, scale, dot, cross, normalized } = vec;

// bounds: { min: [x,y,z], max: [x,y,z] } of the decoded positions.
export function makeCamera(eye, target, up, fovYDeg, bounds) {
  const forward = normalized(sub(target, eye));
  const right = normalized(cross(forward, up));
  const up2 = cross(right, forward);
  const center = scale(add(bounds.min, bounds.max), 0.5);
  const radius = Math.max(0.5 * Math.sqrt(dot(sub(bounds.max, bounds.min), sub(bounds.max, bounds.min))), 1e-12);
  const centerDepth = dot(sub(center, eye), forward);
  const far = Math.max(centerDepth + 1.05 * radius, 1e-9);
  const near = Math.max(centerDepth - 1.05 * radius, 1e-4 * far);
  return { eye: eye.slice(), forward, up: up2, right, fov_y_deg: fovYDeg, near, far };
}

// glFrustum, column-major.
function frustum(l, r, b, t, n, f) {
  const m = new Array(16).fill(0);
  m[0] = (2 * n) / (r - l);
  m[8] = (r + l) / (r - l);
  m[5] = (2 * n) / (t - b);
  m[9] = (t + b) / (t - b);
  m[10] = -(f + n) / (f - n);
  m[14] = (-2 * f * n) / (f - n);
  m[11] = -1;
  return m;
}

function viewMatrix(cam, eye) {
  const { right: r, up: u, forward: f } = cam;
  // Rows right, up, -forward; column-major storage.
  return [
    r[0], u[0], -f[0], 0,
    r[1], u[1], -f[1], 0,
    r[2], u[2], -f[2], 0,
    -dot(r, eye), -dot(u, eye), dot(f, eye), 1,
  ];
}

// which: 'left' | 'center' | 'right'. The eye moves by s = ∓ipd/2 along `right`; its
// frustum is sheared by -s·near/convergence so both eyes share the window on the
// convergence plane (parallel axes, not toe-in).
export function eyeView(rig, which, aspect) {
  const cam = rig.center;
  const s = which === 'left' ? -0.5 * rig.ipd : which === 'right' ? 0.5 * rig.ipd : 0.0;
  const position = add(cam.eye, scale(cam.right, s));
  const n = cam.near;
  const t = n * Math.tan((0.5 * cam.fov_y_deg * Math.PI) / 180);
  const shift = (-s * n) / rig.convergence;
  return {
    position,
    forward: cam.forward.slice(),
    view: viewMatrix(cam, position),
    projection: frustum(-aspect * t + shift, aspect * t + shift, -t, t, n, cam.far),
  };
}

// FrameRig of toon_renderer: the rig of a frame (frame_state.js) or of an orbited camera.
export function frameRig(camera, ipd, convergence, bounds) {
  return {
    center: makeCamera(camera.eye, camera.target, camera.up, camera.fov_y_deg, bounds),
    ipd,
    convergence,
  };
}
