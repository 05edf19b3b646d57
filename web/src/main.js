// stereotoon web viewer (issue 14, docs/viewer.md): opens a baked .glb (docs/format.md) with
// three.js's GLTFLoader + DRACOLoader and draws it as the reference renderer does
// (docs/rendering.md): toon rule, baked lines, off-axis stereo, keyframe interpolation.
//
// URL parameters (all optional): src=URL of a .glb; mode=mono|anaglyph|sbs|left|right;
// keyframe=K or time=T; size=N or WxH (fixed canvas size in CSS pixels, pixel ratio 1 — for
// tests); lines=on|off; offsets=on|off; light=baked|initial; bg=RRGGBB (background);
// play=on (animated bakes: start playing).
// State for tests and scripts: window.stereotoon (see docs/viewer.md).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { frameAtTime, frameAtKeyframe } from './frame_state.js';
import { frameRig, eyeView } from './stereo.js';
import { makeToonMaterial, makeLineMaterial, makeSegmentsGeometry, makeAnaglyphMaterial, applyAlbedo, setSkinSets } from './materials.js';
import { installSkinSetNormalization, skinSetCount, skinSet, MAX_SKIN_SETS } from './skin_sets.js';

// Before any file is parsed: GLTFLoader's weight normalisation over every influence set.
installSkinSetNormalization(THREE);

const SUPPORTED_FORMAT_VERSION = 1;
const MODES = ['mono', 'anaglyph', 'sbs', 'left', 'right'];
const params = new URLSearchParams(location.search);
const $ = (id) => document.getElementById(id);

// ---- state exposed for tests ------------------------------------------------------------
const api = {
  ready: false,       // true after the first frame of a loaded file was drawn
  frames: 0,          // frames drawn since the last load
  status: 'idle',     // idle | loading | ready | error
  error: null,        // message shown on the page, or null
  errors: [],         // every error seen (load errors, uncaught exceptions)
  file: null,         // { name, vertices, triangles, keyframes, root, attributes: [names] }
  attributes: {},     // glTF name -> { threeName, count, itemSize, min[], max[] }
  frame: null,        // the current frame (frame_state.js) without per-vertex arrays
  settings: null,     // mode, keyframe, time, lines, offsets, light, background
  sample,             // sample(glTFName, indices) -> [[components], ...] decoded values
  setMode: (m) => update({ mode: m }),
  setTime: (t) => update({ time: Number(t), keyframe: null }),
  setKeyframe: (k) => update({ keyframe: Number(k) }),
  setLines: (on) => update({ lines: !!on }),
  play: (on = true) => setPlaying(!!on),
  animation: null,    // animated bakes: { clips: [names], playing, bounds: posed min/max of the frame }
  set: (changes) => update(changes), // any of settings: mode, keyframe, time, lines, offsets, light

  loadUrl,
  loadBuffer,
};
window.stereotoon = api;
window.addEventListener('error', (e) => api.errors.push(String(e.message || e)));
window.addEventListener('unhandledrejection', (e) => api.errors.push(String(e.reason && e.reason.message || e.reason)));

// ---- renderer, scene, cameras -----------------------------------------------------------
const canvas = $('view');
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  // The toon material writes linear colours as they are, like the reference; the clear
  // colour too (no sRGB conversion anywhere).
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.toneMapping = THREE.NoToneMapping;
  renderer.autoClear = false;
} catch (e) {
  queueMicrotask(() => showError(`WebGL 2 is not available in this browser: ${describe(e)}`));
}

const fixedSize = parseSize(params.get('size'));
const scene = new THREE.Scene();
const eyeCamera = new THREE.Camera(); // matrices set from stereo.js every draw
eyeCamera.matrixAutoUpdate = false;
eyeCamera.matrixWorldAutoUpdate = false;
const orbitCamera = new THREE.PerspectiveCamera(); // what OrbitControls moves
const controls = new OrbitControls(orbitCamera, canvas);
controls.enableDamping = false;
let orbited = false; // the user moved away from the frame's camera
controls.addEventListener('start', () => { orbited = true; });
controls.addEventListener('change', () => {
  if (!orbited || !asset) return;
  fillFramePanel();
  draw();
});

const toonMaterial = makeToonMaterial();
const lineMaterial = makeLineMaterial();
const quadScene = new THREE.Scene();
const quadCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
let eyeTargets = null; // [left, right] render targets for the anaglyph
let anaglyphQuad = null;

const settings = {
  mode: MODES.includes(params.get('mode')) ? params.get('mode') : 'anaglyph',
  keyframe: params.has('keyframe') ? Number(params.get('keyframe')) : params.has('time') ? null : 0,
  time: params.has('time') ? Number(params.get('time')) : 0,
  lines: params.get('lines') !== 'off',
  offsets: params.get('offsets') !== 'off',
  light: params.get('light') === 'initial' ? 'initial' : 'baked',
  background: parseColor(params.get('bg')) || [1, 1, 1],
  lineWidth: 2,
  playing: params.get('play') === 'on',
};

let asset = null; // { root, geometry, mesh, bounds, attr(name), lines: [per keyframe segments Float32Array], posed }
let frame = null;

function parseSize(s) {
  if (!s) return null;
  const m = /^(\d+)(?:x(\d+))?$/i.exec(s);
  if (!m) return null;
  const w = Math.min(Math.max(Number(m[1]), 16), 8192);
  return [w, m[2] ? Math.min(Math.max(Number(m[2]), 16), 8192) : w];
}

function parseColor(s) {
  if (!s || !/^[0-9a-f]{6}$/i.test(s)) return null;
  return [0, 2, 4].map((i) => parseInt(s.slice(i, i + 2), 16) / 255);
}

// ---- loading ----------------------------------------------------------------------------
const dracoLoader = new DRACOLoader();
// The decoder shipped in the three package (served next to the page; nothing from outside).
dracoLoader.setDecoderPath(new URL('../node_modules/three/examples/jsm/libs/draco/', import.meta.url).href);
const gltfLoader = new GLTFLoader();
gltfLoader.setDRACOLoader(dracoLoader);

function showError(message) {
  api.status = 'error';
  api.error = message;
  api.errors.push(message);
  api.ready = false;
  const box = $('error');
  box.textContent = message;
  box.hidden = false;
  $('hint').hidden = true;
  canvas.classList.add('failed');
  // The previous file is dropped too: the panel must not show data of another file.
  dropAsset();
  frame = null;
  api.file = null;
  api.attributes = {};
  api.frame = null;
  for (const id of ['frame-info', 'keyframe-info', 'file-info', 'attributes']) $(id).innerHTML = '';
}

function clearError() {
  api.error = null;
  $('error').hidden = true;
  canvas.classList.remove('failed');
}

// An error of any origin as text: Error objects, DRACOLoader's worker messages
// ({ type: 'error', error: '...' }), strings.
function describe(e) {
  if (!e) return 'unknown error';
  if (typeof e === 'string') return e;
  if (e.message) return e.message;
  if (typeof e.error === 'string') return e.error;
  try {
    return JSON.stringify(e);
  } catch {
    return String(e);
  }
}

const NO_WEBGL = 'WebGL 2 is not available in this browser: the viewer cannot draw';

async function loadUrl(url) {
  if (!renderer) return showError(NO_WEBGL);
  beginLoad(url);
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText} for ${url}`);
    await openBuffer(await response.arrayBuffer(), url.split('/').pop());
  } catch (e) {
    showError(`Cannot open ${url}: ${describe(e)}`);
  }
}

async function loadBuffer(buffer, name) {
  if (!renderer) return showError(NO_WEBGL);
  beginLoad(name);
  try {
    await openBuffer(buffer, name);
  } catch (e) {
    showError(`Cannot open ${name}: ${describe(e)}`);
  }
}

function beginLoad(name) {
  clearError();
  api.status = 'loading';
  api.ready = false;
  api.frames = 0;
  $('hint').hidden = true;
  $('filename').textContent = name;
}

// GLTFLoader's names of the glTF attributes (custom ones lowercased: _CURVATURE -> _curvature).
function threeAttributeName(gltfName) {
  const fixed = { POSITION: 'position', NORMAL: 'normal', TANGENT: 'tangent', COLOR_0: 'color',
    TEXCOORD_0: 'uv', JOINTS_0: 'skinIndex', WEIGHTS_0: 'skinWeight' };
  if (fixed[gltfName]) return fixed[gltfName];
  const uv = /^TEXCOORD_([1-9][0-9]*)$/.exec(gltfName);
  return uv ? `uv${uv[1]}` : gltfName.toLowerCase();
}

function parseGltf(buffer) {
  return new Promise((resolve, reject) => gltfLoader.parse(buffer, './', resolve, reject));
}

// The GLB container (docs/format.md ".glb"): header length = file size, a JSON chunk and
// a BIN chunk inside the file; clearer messages than the loader's for a cut-off file.
function checkContainer(buffer) {
  if (buffer.byteLength < 20) throw new Error(`only ${buffer.byteLength} bytes: too short for a .glb`);
  const v = new DataView(buffer);
  const version = v.getUint32(4, true), length = v.getUint32(8, true);
  if (version !== 2) throw new Error(`glTF container version ${version}, expected 2`);
  if (length !== buffer.byteLength)
    throw new Error(`truncated or padded: the header says ${length} bytes, the file has ${buffer.byteLength}`);
  let off = 12;
  for (const kind of ['JSON', 'BIN']) {
    if (off + 8 > length) {
      if (kind === 'BIN') break; // a .glb without BIN is legal (not ours, then caught below)
      throw new Error('no JSON chunk');
    }
    const chunkLength = v.getUint32(off, true);
    if (off + 8 + chunkLength > length)
      throw new Error(`the ${kind} chunk (${chunkLength} bytes at ${off}) runs past the end of the file (${length} bytes)`);
    off += 8 + chunkLength;
  }
}

async function openBuffer(buffer, name) {
  const head = new Uint8Array(buffer, 0, Math.min(4, buffer.byteLength));
  if (String.fromCharCode(...head) !== 'glTF')
    throw new Error('not a binary glTF (.glb) file: it does not start with "glTF" (a .drc is not viewable here)');
  checkContainer(buffer);
  let gltf;
  try {
    gltf = await parseGltf(buffer);
  } catch (e) {
    throw new Error(`three.js GLTFLoader: ${describe(e)}`);
  }
  const json = gltf.parser.json;
  const root = json.scenes && json.scenes[0] && json.scenes[0].extras && json.scenes[0].extras.stereotoon;
  if (!root) throw new Error('not a stereotoon bake: scenes[0].extras.stereotoon is missing');
  if (root.format_version !== SUPPORTED_FORMAT_VERSION)
    throw new Error(`format_version ${root.format_version}; this viewer reads version ${SUPPORTED_FORMAT_VERSION}`);
  if (!Array.isArray(root.keyframes) || root.keyframes.length === 0) throw new Error('the file has no keyframes');
  for (let k = 1; k < root.keyframes.length; k++)
    if (!(root.keyframes[k].time > root.keyframes[k - 1].time))
      throw new Error(`keyframe ${k}: times must strictly increase`);
  const meshIndex = root.mesh ?? (root.primitives && root.primitives[0] ? root.primitives[0].mesh : 0);
  const meshObject = await gltf.parser.getDependency('mesh', meshIndex);
  const triangleMesh = meshObject.isMesh ? meshObject : meshObject.children.find((c) => c.isMesh);
  if (!triangleMesh) throw new Error(`meshes[${meshIndex}] has no triangle primitive`);
  const geometry = triangleMesh.geometry;
  const position = geometry.attributes.position;
  if (!position || !geometry.attributes.normal) throw new Error('the triangle mesh has no POSITION or NORMAL');
  const n = position.count;

  // Attributes as the file names them (three lowercases custom names: _CURVATURE -> _curvature).
  const prim = json.meshes[meshIndex].primitives[0];
  const attributes = {};
  for (const gltfName of Object.keys(prim.attributes)) {
    const threeName = threeAttributeName(gltfName);
    const a = geometry.attributes[threeName];
    if (!a) throw new Error(`attribute ${gltfName} was not decoded`);
    if (a.count !== n) throw new Error(`attribute ${gltfName}: ${a.count} values for ${n} vertices`);
    const min = new Array(a.itemSize).fill(Infinity), max = new Array(a.itemSize).fill(-Infinity);
    for (let i = 0; i < a.count; i++)
      for (let c = 0; c < a.itemSize; c++) {
        const v = a.array[i * a.itemSize + c];
        if (!Number.isFinite(v)) throw new Error(`attribute ${gltfName}: vertex ${i} is not finite`);
        if (v < min[c]) min[c] = v;
        if (v > max[c]) max[c] = v;
      }
    attributes[gltfName] = { threeName, count: a.count, itemSize: a.itemSize, min, max };
  }
  if (!geometry.index || geometry.index.count % 3 !== 0) throw new Error('the triangle mesh has no valid index');
  for (const i of geometry.index.array) if (i >= n) throw new Error(`triangle index ${i} >= ${n} vertices`);
  const attr = (gltfName) => {
    const info = attributes[gltfName];
    return info ? geometry.attributes[info.threeName].array : null;
  };
  for (const [k, kf] of root.keyframes.entries())
    for (const key of ['shading_offset', 'ridge_threshold'])
      if (kf[key] && !attributes[kf[key]]) throw new Error(`keyframe ${k}: ${key} names ${kf[key]}, which is not in the mesh`);

  const lines = [];
  for (const kf of root.keyframes) lines.push(await keyframeSegments(gltf.parser, json, kf));

  // Animations (issue 22): keyframes that name one are drawn on its pose.
  const clips = gltf.animations || [];
  for (const [k, kf] of root.keyframes.entries())
    if (kf.animation !== undefined && !(Number.isInteger(kf.animation) && kf.animation >= 0 && kf.animation < clips.length))
      throw new Error(`keyframe ${k}: animation ${kf.animation} does not exist (the file has ${clips.length} animations)`);
  const animated = root.keyframes.some((kf) => kf.animation !== undefined);

  if (geometry.attributes[`joints_${MAX_SKIN_SETS}`])
    throw new Error(`the mesh has more than ${MAX_SKIN_SETS} JOINTS_n/WEIGHTS_n sets (this viewer reads ${MAX_SKIN_SETS})`);

  // Replace the previous asset.
  dropAsset();
  geometry.setAttribute('a_offset', new THREE.BufferAttribute(new Float32Array(n), 1).setUsage(THREE.DynamicDrawUsage));
  // The model colour (issue 21): the primitive's material, texture and COLOR_0.
  const albedo = applyAlbedo(toonMaterial, triangleMesh, (json.materials || [])[prim.material]);
  // The rest pose: the file's positions placed by their node's world transform (no skin), as
  // the reference renderer's scene mesh (gltf_scene_mesh.h); its bounds give near/far.
  const object = findSceneObject(gltf, meshIndex, root);
  const mesh = new THREE.Mesh(geometry, toonMaterial);
  mesh.frustumCulled = false;
  mesh.matrixAutoUpdate = false;
  if (object) mesh.matrix.copy(object.matrixWorld);
  mesh.updateMatrixWorld(true);
  const bounds = posedBounds(mesh);
  scene.add(mesh);
  const sets = object && object.isSkinnedMesh ? skinSetCount(object.geometry) : 0;
  setSkinSets(toonMaterial, sets);
  const posed = animated ? makePosedScene(gltf, object, toonMaterial) : null;
  if (posed) scene.add(posed.root);
  asset = { root, geometry, mesh, bounds, attr, lines, lineMesh: null, lineKeyframe: -1, name, posed };
  api.animation = posed ? { clips: clips.map((c) => c.name), playing: settings.playing, bounds: null } : null;
  api.attributes = attributes;
  api.file = {
    name, vertices: n, triangles: geometry.index.count / 3, keyframes: root.keyframes.length,
    root, attributes: Object.keys(attributes), albedo, draco: !!(json.extensionsUsed || []).includes('KHR_draco_mesh_compression'),
  };
  orbited = false;
  buildControls();
  fillFilePanel();
  update({});
}

// Segments of a keyframe's strokes, contours and borders (world space), from the LINES
// primitives and the polyline tables of the keyframe record (docs/format.md).
async function keyframeSegments(parser, json, kf) {
  const out = [];
  const info = kf.lines;
  if (!info || info.mesh === null || info.mesh === undefined) return new Float32Array(0);
  for (const kind of ['strokes', 'contours', 'borders']) {
    const table = info[kind];
    if (!table) continue;
    const prim = json.meshes[info.mesh] && json.meshes[info.mesh].primitives[table.primitive];
    if (!prim) throw new Error(`lines of kind ${kind}: mesh ${info.mesh} primitive ${table.primitive} does not exist`);
    const accessor = await parser.getDependency('accessor', prim.attributes.POSITION);
    const p = accessor.array;
    const offsets = table.offsets;
    if (offsets[offsets.length - 1] !== accessor.count)
      throw new Error(`lines of kind ${kind}: the polyline table ends at ${offsets[offsets.length - 1]}, the primitive has ${accessor.count} points`);
    for (let i = 0; i + 1 < offsets.length; i++)
      for (let k = offsets[i]; k + 1 < offsets[i + 1]; k++)
        for (const e of [k, k + 1]) out.push(p[3 * e], p[3 * e + 1], p[3 * e + 2]);
  }
  return new Float32Array(out);
}

function dropAsset() {
  if (!asset) return;
  scene.remove(asset.mesh);
  if (asset.posed) {
    scene.remove(asset.posed.root);
    asset.posed.mixer.stopAllAction();
  }
  if (asset.lineMesh) scene.remove(asset.lineMesh);
  asset.geometry.dispose();
  if (asset.lineMesh) asset.lineMesh.geometry.dispose();
  asset = null;
  api.animation = null;
}

// ---- animation (issue 22, docs/animation.md "Web viewer") ---------------------------------
// The glTF scene with its skeleton, drawn only for frames on an animation's pose: the
// analysed primitive's object (a SkinnedMesh when skinned) gets the toon material, every
// other mesh is hidden (the reference draws the analysed object alone). One LoopOnce action
// per clip, driven by time (never by the mixer's own clock).
// The scene's object of the analysed primitive (the record's node when several instance it),
// world matrices at rest; null when the scene does not use the mesh.
function findSceneObject(gltf, meshIndex, root) {
  const wantNode = root.primitives && root.primitives[0] ? root.primitives[0].node : undefined;
  let object = null;
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => {
    const a = gltf.parser.associations.get(o);
    if (!o.isMesh || !a || a.meshes !== meshIndex || (a.primitives ?? 0) !== 0) return;
    if (!object || a.nodes === wantNode) object = o;
  });
  return object;
}

function makePosedScene(gltf, object, material) {
  if (!object) throw new Error('the analysed mesh is not in the scene: its animation cannot be played');
  gltf.scene.traverse((o) => { if (o.isMesh && o !== object) o.visible = false; });
  object.material = material;
  object.frustumCulled = false;
  // The authored state of every node (and morph weights), restored when the clip changes so a
  // property one clip animates and another does not is at rest, as lib/anim poses it.
  const authored = [];
  gltf.scene.traverse((o) => authored.push([o, o.position.clone(), o.quaternion.clone(), o.scale.clone(),
                                            o.morphTargetInfluences ? o.morphTargetInfluences.slice() : null]));
  const mixer = new THREE.AnimationMixer(gltf.scene);
  return { root: gltf.scene, object, mixer, clips: gltf.animations, authored, current: -1 };
}

// Poses the scene for frame f: animation f.animation at f.time clamped into the clip (each
// track holds its first/last key outside its own keys, as lib/anim's samplers), or the rest
// mesh for -1. Returns the bounds near/far are taken from (the posed mesh's, as the reference
// renderer's AssetBounds of the pose).
function applyPose(f) {
  const p = asset.posed;
  if (!p || f.animation < 0) {
    asset.mesh.visible = true;
    if (p) p.root.visible = false;
    return asset.bounds;
  }
  asset.mesh.visible = false;
  p.root.visible = true;
  const clip = p.clips[f.animation];
  if (p.current !== f.animation) {
    // The mixer skips writing values equal to those it wrote last: forget its bindings
    // before touching the nodes.
    p.mixer.stopAllAction();
    p.mixer.uncacheRoot(p.root);
    for (const [o, pos, q, sc, w] of p.authored) {
      o.position.copy(pos);
      o.quaternion.copy(q);
      o.scale.copy(sc);
      if (w) o.morphTargetInfluences.splice(0, w.length, ...w);
    }
    const action = p.mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    p.current = f.animation;
  }
  const action = p.mixer.clipAction(clip);
  action.time = Math.min(Math.max(f.time, 0), clip.duration);
  p.mixer.update(0);
  p.root.updateMatrixWorld(true);
  if (p.object.isSkinnedMesh) p.object.skeleton.update();
  return posedBounds(p.object);
}

// Bounds of an object in world space as the vertex shader places it (materials.js): skinned,
// or by its matrixWorld, with the morph deltas.
const _v = new THREE.Vector3(), _s = new THREE.Vector3(), _p = new THREE.Vector3();
function posedBounds(object) {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  const g = object.geometry;
  const n = g.attributes.position.count;
  const bones = object.isSkinnedMesh ? object.skeleton.bones.map((b, j) => new THREE.Matrix4().multiplyMatrices(b.matrixWorld, object.skeleton.boneInverses[j])) : null;
  const sets = bones ? Array.from({ length: skinSetCount(g) }, (_, k) => skinSet(g, k)) : [];
  for (let i = 0; i < n; i++) {
    THREE.Mesh.prototype.getVertexPosition.call(object, i, _v); // with the morph deltas
    if (bones) {
      _s.set(0, 0, 0);
      for (const [si, sw] of sets)
        for (let c = 0; c < 4; c++) {
          const w = sw.getComponent(i, c);
          if (w !== 0) _s.addScaledVector(_p.copy(_v).applyMatrix4(bones[si.getComponent(i, c)]), w);
        }
      _v.copy(_s);
    } else {
      _v.applyMatrix4(object.matrixWorld);
    }
    for (let c = 0; c < 3; c++) {
      const x = _v.getComponent(c);
      if (x < min[c]) min[c] = x;
      if (x > max[c]) max[c] = x;
    }
  }
  return { min, max };
}

// Playback: the time slider follows the animation clock (real time over the keyframe range,
// looping).
let lastTick = null;
function setPlaying(on) {
  settings.playing = on;
  if (api.animation) api.animation.playing = on;
  $('play').textContent = on ? 'pause' : 'play';
  lastTick = null;
  if (on) requestAnimationFrame(tick);
}
function tick(now) {
  if (!settings.playing || !asset) return;
  const ks = asset.root.keyframes;
  const t0 = ks[0].time, t1 = ks[ks.length - 1].time;
  if (lastTick !== null && t1 > t0) {
    let t = (settings.keyframe !== null ? ks[settings.keyframe].time : settings.time) + (now - lastTick) / 1000;
    if (t > t1) t = t0 + ((t - t0) % (t1 - t0));
    update({ time: t, keyframe: null });
  }
  lastTick = now;
  requestAnimationFrame(tick);
}

function sample(gltfName, indices) {
  const info = api.attributes[gltfName];
  if (!info || !asset) return null;
  const a = asset.geometry.attributes[info.threeName];
  return indices.map((i) => Array.from(a.array.subarray(i * a.itemSize, (i + 1) * a.itemSize)));
}

// ---- frame and drawing ------------------------------------------------------------------
function update(changes) {
  Object.assign(settings, changes);
  if (!asset) return;
  const ks = asset.root.keyframes;
  if (changes.time !== undefined || changes.keyframe !== undefined) orbited = false;
  if (!Number.isFinite(settings.time)) settings.time = ks[0].time;
  if (settings.keyframe !== null && settings.keyframe !== undefined) {
    const k = Number.isFinite(settings.keyframe) ? Math.min(Math.max(Math.round(settings.keyframe), 0), ks.length - 1) : 0;
    settings.keyframe = k;
    settings.time = ks[k].time;
    frame = frameAtKeyframe(asset.root, k, asset.attr);
  } else {
    frame = frameAtTime(asset.root, settings.time, asset.attr);
  }
  // Per-vertex offsets of the frame (zeros when absent or disabled).
  const offsets = asset.geometry.attributes.a_offset;
  const useOffsets = settings.offsets && frame.shading_offset && frame.shading_offset.length === offsets.count;
  if (useOffsets) offsets.array.set(frame.shading_offset);
  else offsets.array.fill(0);
  offsets.needsUpdate = true;
  const u = toonMaterial.uniforms;
  const light = settings.light === 'initial' ? frame.light_initial : frame.light;
  u.u_light.value.fromArray(light);
  u.u_threshold.value = frame.toon_threshold;
  u.u_aggressiveness.value = useOffsets ? frame.aggressiveness : 0;
  u.u_bright.value.fromArray(frame.bright_color);
  u.u_dark.value.fromArray(frame.dark_color);
  setLineKeyframe(frame.nearest_keyframe);
  asset.frameBounds = applyPose(frame);
  if (api.animation) api.animation.bounds = asset.frameBounds;
  if (!orbited) resetOrbit();
  api.frame = { ...frame, shading_offset: !!frame.shading_offset, ridge_threshold: !!frame.ridge_threshold };
  api.settings = { ...settings };
  syncControls();
  fillFramePanel();
  draw();
}

function setLineKeyframe(k) {
  if (asset.lineKeyframe === k) return;
  if (asset.lineMesh) {
    scene.remove(asset.lineMesh);
    asset.lineMesh.geometry.dispose();
    asset.lineMesh = null;
  }
  asset.lineKeyframe = k;
  const seg = asset.lines[k];
  if (seg.length === 0) return;
  asset.lineMesh = new THREE.Mesh(makeSegmentsGeometry(seg), lineMaterial);
  asset.lineMesh.frustumCulled = false;
  asset.lineMesh.renderOrder = 1; // after the surface, as the reference's second pass
  scene.add(asset.lineMesh);
}

function resetOrbit() {
  orbitCamera.position.fromArray(frame.camera.eye);
  orbitCamera.up.fromArray(frame.camera.up);
  controls.target.fromArray(frame.camera.target);
  orbitCamera.lookAt(controls.target);
}

// The center camera: the frame's, or where the user orbited to (same construction).
function centerCamera() {
  if (!orbited) return frame.camera;
  return {
    eye: orbitCamera.position.toArray(),
    target: controls.target.toArray(),
    up: orbitCamera.up.toArray(),
    fov_y_deg: frame.camera.fov_y_deg,
  };
}

function drawingSize() {
  if (fixedSize) return fixedSize;
  const r = canvas.parentElement.getBoundingClientRect();
  return [Math.max(16, Math.floor(r.width)), Math.max(16, Math.floor(r.height))];
}

function applySize() {
  const [w, h] = drawingSize();
  renderer.setPixelRatio(fixedSize ? 1 : window.devicePixelRatio || 1);
  renderer.setSize(w, h, true);
}

// Sizes in device pixels.
function setEye(view, viewportW, viewportH) {
  eyeCamera.matrixWorldInverse.fromArray(view.view);
  eyeCamera.matrixWorld.copy(eyeCamera.matrixWorldInverse).invert();
  eyeCamera.matrix.copy(eyeCamera.matrixWorld);
  eyeCamera.projectionMatrix.fromArray(view.projection);
  eyeCamera.projectionMatrixInverse.copy(eyeCamera.projectionMatrix).invert();
  lineMaterial.uniforms.u_viewport.value.set(viewportW, viewportH);
  lineMaterial.uniforms.u_width.value = settings.lineWidth * renderer.getPixelRatio();
}

// One eye into a render target (whole target) or into a rectangle of the canvas; x, y, w, h
// in device pixels.
function drawEye(which, target, x, y, w, h) {
  const rig = frameRig(centerCamera(), frame.ipd, frame.convergence, asset.frameBounds || asset.bounds);
  setEye(eyeView(rig, which, w / h), w, h);
  if (asset.lineMesh) asset.lineMesh.visible = settings.lines;
  renderer.setRenderTarget(target);
  if (target) {
    renderer.setScissorTest(false);
  } else {
    const pr = renderer.getPixelRatio();
    renderer.setViewport(x / pr, y / pr, w / pr, h / pr);
    renderer.setScissor(x / pr, y / pr, w / pr, h / pr);
    renderer.setScissorTest(true);
  }
  renderer.clear(true, true, true);
  renderer.render(scene, eyeCamera);
}

function ensureEyeTargets(w, h) {
  if (eyeTargets && eyeTargets[0].width === w && eyeTargets[0].height === h) return;
  if (eyeTargets) eyeTargets.forEach((t) => t.dispose());
  const options = { minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: true, samples: 0 };
  eyeTargets = [new THREE.WebGLRenderTarget(w, h, options), new THREE.WebGLRenderTarget(w, h, options)];
  if (anaglyphQuad) quadScene.remove(anaglyphQuad);
  anaglyphQuad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), makeAnaglyphMaterial(eyeTargets[0].texture, eyeTargets[1].texture));
  quadScene.add(anaglyphQuad);
}

function draw() {
  if (!renderer || !asset || !frame || (api.status === 'error' && api.error)) return;
  applySize();
  const pr = renderer.getPixelRatio();
  const [cw, ch] = drawingSize().map((v) => Math.floor(v * pr));
  renderer.setClearColor(new THREE.Color().setRGB(...settings.background, THREE.LinearSRGBColorSpace), 1);
  const mode = settings.mode;
  if (mode === 'anaglyph') {
    ensureEyeTargets(cw, ch);
    drawEye('left', eyeTargets[0], 0, 0, cw, ch);
    drawEye('right', eyeTargets[1], 0, 0, cw, ch);
    renderer.setRenderTarget(null);
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, cw / pr, ch / pr);
    renderer.clear(true, true, true);
    renderer.render(quadScene, quadCamera);
  } else if (mode === 'sbs') {
    const half = Math.floor(cw / 2);
    drawEye('left', null, 0, 0, half, ch);
    drawEye('right', null, half, 0, cw - half, ch);
  } else {
    drawEye(mode === 'mono' ? 'center' : mode, null, 0, 0, cw, ch);
  }
  renderer.setScissorTest(false);
  api.frames++;
  if (!api.ready) {
    api.status = 'ready';
    api.ready = true;
  }
}

// ---- panel ------------------------------------------------------------------------------
function buildControls() {
  const sel = $('keyframe');
  sel.innerHTML = '';
  const opt = document.createElement('option');
  opt.value = '';
  opt.textContent = '(time slider)';
  sel.appendChild(opt);
  asset.root.keyframes.forEach((kf, k) => {
    const o = document.createElement('option');
    o.value = String(k);
    o.textContent = `keyframe ${k} (t = ${kf.time})`;
    sel.appendChild(o);
  });
  const ks = asset.root.keyframes;
  const slider = $('time');
  slider.min = String(ks[0].time);
  slider.max = String(ks[ks.length - 1].time);
  slider.step = String(ks.length > 1 ? (ks[ks.length - 1].time - ks[0].time) / 1000 : 1);
  slider.disabled = ks.length < 2;
  $('play').disabled = ks.length < 2;
  setPlaying(settings.playing && ks.length > 1);
}

function syncControls() {
  $('mode').value = settings.mode;
  $('keyframe').value = settings.keyframe === null ? '' : String(settings.keyframe);
  $('time').value = String(settings.time);
  $('time-value').textContent = settings.time.toFixed(3);
  $('lines').checked = settings.lines;
  $('offsets').checked = settings.offsets;
  $('light').value = settings.light;
}

const fmt = (v) => Array.isArray(v) ? `[${v.map(fmt).join(', ')}]` : typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toPrecision(5)) : v === null ? '—' : typeof v === 'object' ? JSON.stringify(v) : String(v);

function table(el, rows) {
  el.innerHTML = '';
  for (const [k, v] of rows) {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.textContent = k;
    const td = document.createElement('td');
    td.textContent = fmt(v);
    tr.append(th, td);
    el.appendChild(tr);
  }
}

function fillFilePanel() {
  const r = asset.root;
  table($('file-info'), [
    ['file', asset.name], ['format_version', r.format_version], ['tool_version', r.tool_version],
    ['vertices', api.file.vertices], ['triangles', api.file.triangles], ['draco', api.file.draco],
    ['keyframes', r.keyframes.length],
  ]);
  table($('attributes'), Object.entries(api.attributes).map(([name, a]) => [
    `${name} → ${a.threeName}`, `${a.itemSize}× ${a.count}, bits ${r.quantization_bits ? r.quantization_bits[name] ?? '?' : '?'}, min ${fmt(a.min)}, max ${fmt(a.max)}`]));
}

function fillFramePanel() {
  const f = frame;
  const cam = centerCamera();
  table($('frame-info'), [
    ['time', f.time], ['nearest keyframe', f.nearest_keyframe], ['eye', cam.eye], ['target', cam.target],
    ['up', cam.up], ['fov_y_deg', cam.fov_y_deg], ['ipd', f.ipd], ['convergence', f.convergence],
    ['toon_threshold', f.toon_threshold], ['aggressiveness', f.aggressiveness], ['light', f.light],
    ['light_initial', f.light_initial], ['offsets', f.shading_offset ? 'yes' : 'none'], ['camera', orbited ? 'orbited' : 'frame'],
    ['pose', f.animation >= 0 ? `animation ${f.animation} '${asset.posed.clips[f.animation].name}' at ${f.time.toFixed(3)} s` : 'rest'],
  ]);
  // The nearest keyframe's record: what the bake measured (metrics) and its lines.
  const kf = asset.root.keyframes[f.nearest_keyframe];
  const rows = [];
  for (const [key, value] of Object.entries(kf)) {
    if (key === 'camera') continue;
    if (key === 'lines' && value) {
      for (const kind of ['strokes', 'contours', 'borders'])
        rows.push([`lines.${kind}`, value[kind] ? `${value[kind].offsets.length - 1} polylines, ${value[kind].offsets[value[kind].offsets.length - 1]} points` : '—']);
      continue;
    }
    rows.push([key, value]);
  }
  table($('keyframe-info'), rows);
}

// ---- UI wiring --------------------------------------------------------------------------
$('mode').addEventListener('change', (e) => update({ mode: e.target.value }));
$('keyframe').addEventListener('change', (e) => e.target.value === '' ? update({ keyframe: null }) : update({ keyframe: Number(e.target.value) }));
$('time').addEventListener('input', (e) => update({ time: Number(e.target.value), keyframe: null }));
$('lines').addEventListener('change', (e) => update({ lines: e.target.checked }));
$('offsets').addEventListener('change', (e) => update({ offsets: e.target.checked }));
$('light').addEventListener('change', (e) => update({ light: e.target.value }));
$('reset').addEventListener('click', () => { orbited = false; update({}); });
$('play').addEventListener('click', () => setPlaying(!settings.playing));
$('file').addEventListener('change', async (e) => {
  const f = e.target.files && e.target.files[0];
  if (f) await loadBuffer(await f.arrayBuffer(), f.name);
});
document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
document.addEventListener('drop', async (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  const f = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
  if (f) await loadBuffer(await f.arrayBuffer(), f.name);
});
if (fixedSize) canvas.parentElement.classList.add('fixed');
else new ResizeObserver(() => draw()).observe(canvas.parentElement);

syncControls();
if (params.get('src')) loadUrl(params.get('src'));
else $('hint').hidden = false;
