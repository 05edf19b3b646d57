// node check_port.mjs FILE.glb EXPECTED.json — the viewer's JS port of the keyframe
// interpolation (web/src/frame_state.js) and of the off-axis rig (web/src/stereo.js) against
// the C++ reference's values (lib/render/frame_state, lib/view/camera) dumped by
// tests/web/test_web.cpp for the same uncompressed .glb. Prints the largest differences.
import fs from 'node:fs';
import { frameAtTime } from '../../web/src/frame_state.js';
import { frameRig, eyeView } from '../../web/src/stereo.js';

const [file, expectedFile] = process.argv.slice(2);
const bytes = fs.readFileSync(file);
const jsonLen = bytes.readUInt32LE(12);
const json = JSON.parse(bytes.toString('utf8', 20, 20 + jsonLen));
const binStart = 20 + jsonLen + 8;
const root = json.scenes[0].extras.stereotoon;
const prim = json.meshes[root.mesh].primitives[0];
const accessorArray = (index) => {
  const acc = json.accessors[index];
  const bv = json.bufferViews[acc.bufferView];
  const comps = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 }[acc.type];
  const start = binStart + (bv.byteOffset || 0) + (acc.byteOffset || 0);
  return new Float32Array(bytes.buffer.slice(bytes.byteOffset + start, bytes.byteOffset + start + 4 * comps * acc.count));
};
const attribute = (name) => (prim.attributes[name] === undefined ? null : accessorArray(prim.attributes[name]));
const pos = attribute('POSITION');
const bounds = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
for (let i = 0; i < pos.length; i++) {
  bounds.min[i % 3] = Math.min(bounds.min[i % 3], pos[i]);
  bounds.max[i % 3] = Math.max(bounds.max[i % 3], pos[i]);
}

const cases = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
const errors = [];
let worstScalar = 0, worstMatrix = 0, worstArray = 0;
const rel = (a, b) => Math.abs(a - b) / Math.max(1, Math.abs(b));
function same(label, got, want, tol, kind) {
  const g = Array.isArray(got) || ArrayBuffer.isView(got) ? Array.from(got) : [got];
  const w = Array.isArray(want) ? want : [want];
  if (g.length !== w.length) { errors.push(`${label}: ${g.length} values, expected ${w.length}`); return; }
  for (let i = 0; i < w.length; i++) {
    const d = rel(g[i], w[i]);
    if (kind === 'm') worstMatrix = Math.max(worstMatrix, d);
    else if (kind === 'a') worstArray = Math.max(worstArray, d);
    else worstScalar = Math.max(worstScalar, d);
    if (!(d <= tol)) { errors.push(`${label}[${i}]: ${g[i]} vs ${w[i]}`); return; }
  }
}
for (const c of cases) {
  const f = frameAtTime(root, c.time, attribute);
  const t = `t=${c.time}`;
  same(`${t} eye`, f.camera.eye, c.eye, 1e-12);
  same(`${t} target`, f.camera.target, c.target, 1e-12);
  same(`${t} up`, f.camera.up, c.up, 1e-12);
  same(`${t} fov_y_deg`, f.camera.fov_y_deg, c.fov_y_deg, 1e-12);
  for (const k of ['ipd', 'convergence', 'toon_threshold', 'aggressiveness'])
    same(`${t} ${k}`, f[k], c[k], 1e-12);
  for (const k of ['bright_color', 'dark_color', 'light', 'light_initial']) same(`${t} ${k}`, f[k], c[k], 1e-12);
  if (f.nearest_keyframe !== c.nearest_keyframe) errors.push(`${t}: nearest keyframe ${f.nearest_keyframe}, expected ${c.nearest_keyframe}`);
  if (f.animation !== c.animation) errors.push(`${t}: pose animation ${f.animation}, expected ${c.animation}`);
  // float32 lerp, as the C++: bit-identical.
  same(`${t} shading_offset`, f.shading_offset || [], c.shading_offset, 0, 'a');
  same(`${t} ridge_threshold`, f.ridge_threshold || [], c.ridge_threshold, 0, 'a');
  const rig = frameRig(f.camera, f.ipd, f.convergence, bounds);
  for (const { aspect, views } of c.eyes)
    for (const which of ['left', 'center', 'right']) {
      const v = eyeView(rig, which, aspect);
      same(`${t} ${which} ${aspect} position`, v.position, views[which].position, 1e-12, 'm');
      same(`${t} ${which} ${aspect} view`, v.view, views[which].view, 1e-12, 'm');
      same(`${t} ${which} ${aspect} projection`, v.projection, views[which].projection, 1e-12, 'm');
    }
}
console.log(`js port: ${cases.length} times; worst relative difference: frame values ${worstScalar.toExponential(2)}, eye matrices ${worstMatrix.toExponential(2)}, per-vertex arrays ${worstArray}`);
for (const e of errors.slice(0, 20)) console.error(`js port: FAIL ${e}`);
console.log(`js port: ${errors.length === 0 ? 'ok' : errors.length + ' failures'}`);
process.exit(errors.length === 0 ? 0 : 1);
