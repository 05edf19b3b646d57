// node check_drc.mjs FILE.drc EXPECTED.json — the draco3d decoder (npm) decodes the .drc;
// every attribute is found by its "name" metadata with the right count and values within
// tolerance, and the "stereotoon" geometry metadata entry parses (docs/format.md ".drc").
import fs from 'node:fs';
import draco3d from 'draco3d';

const [file, expectedFile] = process.argv.slice(2);
const expected = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
const { compareAttribute, finish } = await import('./common.mjs');
const M = await draco3d.createDecoderModule({});
const bytes = new Int8Array(fs.readFileSync(file));
const decoder = new M.Decoder();
const mesh = new M.Mesh();
const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
const errors = [], notes = [];
if (!status.ok()) finish('draco3d', [`decode failed: ${status.error_msg()}`], []);
if (mesh.num_faces() !== expected.triangles)
  errors.push(`${mesh.num_faces()} faces, expected ${expected.triangles}`);
const q = new M.MetadataQuerier();
const gm = decoder.GetMetadata(mesh);
const root = JSON.parse(q.GetStringEntry(gm, 'stereotoon'));
if (root.keyframes.length !== expected.keyframes)
  errors.push(`${root.keyframes.length} keyframes, expected ${expected.keyframes}`);
const byName = new Map();
for (let i = 0; i < mesh.num_attributes(); i++) {
  const att = decoder.GetAttribute(mesh, i);
  const md = decoder.GetAttributeMetadata(mesh, i);
  byName.set(q.GetStringEntry(md, 'name'), att);
}
for (const want of expected.attributes) {
  const att = byName.get(want.name);
  if (!att) { errors.push(`attribute ${want.name} missing`); continue; }
  const arr = new M.DracoFloat32Array();
  decoder.GetAttributeFloatForAllPoints(mesh, att, arr);
  const got = new Float32Array(arr.size());
  for (let i = 0; i < got.length; i++) got[i] = arr.GetValue(i);
  M.destroy(arr);
  const r = compareAttribute('draco3d', want, got, att.num_components());
  errors.push(...r.errors);
  notes.push(`${want.name}: ${mesh.num_points()} x ${att.num_components()}, max |diff| ${r.worst}`);
}
finish('draco3d', errors, notes);
