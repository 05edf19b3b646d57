// node check_gltf_enriched.mjs OUTPUT.glb EXPECTED.json — @gltf-transform/core with every
// Khronos extension (Draco through draco3dgltf) reads our enriched glTF output (issue 21):
// every primitive named in EXPECTED has every attribute listed there (the input's own and
// ours) with POSITION's count, our attributes hold finite numbers, and the keyframes are in
// the scene's extras. EXPECTED: { keyframes, primitives: [{mesh, primitive, attributes: [..]}] }.
import fs from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import draco3d from 'draco3dgltf';
import { finish } from './common.mjs';

const [file, expectedFile] = process.argv.slice(2);
const expected = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
const io = new NodeIO()
  .registerExtensions(ALL_EXTENSIONS)
  .registerDependencies({ 'draco3d.decoder': await draco3d.createDecoderModule() });
const doc = await io.read(file);
const root = doc.getRoot();
const errors = [], notes = [];
const scene = root.getDefaultScene() ?? root.listScenes()[0];
const extras = scene?.getExtras()?.stereotoon;
if (!extras) errors.push('scene extras.stereotoon missing');
else if (extras.keyframes.length !== expected.keyframes)
  errors.push(`${extras.keyframes.length} keyframes, expected ${expected.keyframes}`);
const meshes = root.listMeshes();
for (const want of expected.primitives) {
  const prim = meshes[want.mesh]?.listPrimitives()[want.primitive];
  if (!prim) { errors.push(`mesh ${want.mesh} primitive ${want.primitive} missing`); continue; }
  const n = prim.getAttribute('POSITION').getCount();
  for (const name of want.attributes) {
    const acc = prim.getAttribute(name);
    if (!acc) { errors.push(`${want.mesh}/${want.primitive}: attribute ${name} missing`); continue; }
    if (acc.getCount() !== n) errors.push(`${name}: ${acc.getCount()} values, POSITION has ${n}`);
    if (name.startsWith('_') && !acc.getArray().every(Number.isFinite))
      errors.push(`${name}: non-finite values`);
  }
  notes.push(`mesh ${want.mesh} primitive ${want.primitive}: ${n} vertices, ` +
             `${prim.listSemantics().length} attributes`);
}
if (root.listTextures().length !== expected.textures)
  errors.push(`${root.listTextures().length} textures, expected ${expected.textures}`);
finish('gltf-transform', errors, notes);
