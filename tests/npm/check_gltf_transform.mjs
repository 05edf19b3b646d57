// node check_gltf_transform.mjs FILE.glb EXPECTED.json — @gltf-transform/core with
// KHRDracoMeshCompression and draco3dgltf reads the Draco-compressed .glb; every attribute
// of the dump must be there with the right count and values within tolerance, and the
// keyframe records must be in the scene's extras (docs/format.md).
import fs from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { KHRDracoMeshCompression } from '@gltf-transform/extensions';
import draco3d from 'draco3dgltf';

const [file, expectedFile] = process.argv.slice(2);
const expected = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
const io = new NodeIO()
  .registerExtensions([KHRDracoMeshCompression])
  .registerDependencies({ 'draco3d.decoder': await draco3d.createDecoderModule() });
const doc = await io.read(file);
const { compareAttribute, finish } = await import('./common.mjs');
const errors = [], notes = [];
const root = doc.getRoot();
const extras = root.listScenes()[0].getExtras().stereotoon;
if (!extras) errors.push('scene extras.stereotoon missing');
else if (extras.keyframes.length !== expected.keyframes)
  errors.push(`${extras.keyframes.length} keyframes, expected ${expected.keyframes}`);
const prim = root.listMeshes()[0].listPrimitives()[0];
const indices = prim.getIndices();
if (!indices || indices.getCount() !== 3 * expected.triangles)
  errors.push(`index count ${indices?.getCount()}, expected ${3 * expected.triangles}`);
for (const want of expected.attributes) {
  const acc = prim.getAttribute(want.name);
  if (!acc) { errors.push(`attribute ${want.name} missing`); continue; }
  const r = compareAttribute('gltf-transform', want, acc.getArray(), acc.getElementSize());
  errors.push(...r.errors);
  notes.push(`${want.name}: ${acc.getCount()} x ${acc.getType()}, max |diff| ${r.worst}`);
}
finish('gltf-transform', errors, notes);
