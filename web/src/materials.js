// The reference renderer's shaders (shaders/toon.*, shaders/lines.*) as three.js
// ShaderMaterials. The rule is the same, so the images agree pixel for pixel away from
// rasterization details at edges (tests/web measures it):
// - toon (thesis §3.3 with the local edits of §4.3, Eq. 4.3): bright where
//   L·N + a·O > t, L from the fragment to the point light in world space, N the baked vertex
//   normal, O the keyframe's per-vertex shading offset at full strength, a the
//   aggressiveness, t the baked threshold; back faces lit with the normal flipped toward
//   the eye. Colours are written as they are (linear values, no sRGB encoding), as the
//   reference writes them to its 8-bit buffer.
// - albedo (issue 21, lib/toon/surface_albedo.h): shown colour = tone × albedo, albedo =
//   baseColorFactor × COLOR_0 × the baseColorTexture sampled bilinearly (no mipmaps, no sRGB
//   decode) at its TEXCOORD_n with KHR_texture_transform; the bright/dark decision is the
//   toon rule's alone.
// - lines (thesis §4.2): every segment a screen-space quad of constant pixel width, extended
//   by half the width along the segment so consecutive segments join, pulled toward the eye
//   by a small NDC depth bias so the surface under it does not hide it. lines.geom emits the
//   quad from a geometry shader; WebGL has none, so here each segment is one instance of a
//   4-vertex quad whose corners the vertex shader places the same way.
import * as THREE from 'three';
import { MAX_SKIN_SETS } from './skin_sets.js';

// --- skin normal rule (the GLSL port of lib/anim/pose_vertices.cpp's normal transform:
// det(A)·A^{-T} by the cofactor matrix, the sign of det kept so a mirroring blend keeps the
// outward side; shaders/toon.vert holds the same function, tests/web checks the text) ---
export const SKIN_NORMAL_RULE = /* glsl */ `
vec3 skinNormal(mat3 a, vec3 n) {
  vec3 c0 = cross(a[1], a[2]);
  vec3 c1 = cross(a[2], a[0]);
  vec3 c2 = cross(a[0], a[1]);
  float s = dot(a[0], c0) < 0.0 ? -1.0 : 1.0;
  return s * (mat3(c0, c1, c2) * n);
}`;
// --- end skin normal rule ---

// Posing (issue 22, docs/animation.md "Web viewer"), as lib/anim/pose_vertices.h: morph
// deltas first (three's morph chunks: p + Σ w_k Δ_k), then linear-blend skinning in world
// space, p = Σ_j w_j · (joint global · inverse bind) · p — three's bone matrices, without its
// bindMatrix (the glTF spec ignores the skinned mesh node's transform, as the C++ does); an
// unskinned mesh is placed by its node (modelMatrix; identity for the rest pose).
// Influence sets 1 .. ST_SKIN_SETS - 1 (skin_sets.js: glTF JOINTS_n / WEIGHTS_n as three's
// joints_n / weights_n, normalised over all sets as lib/anim does) add to set 0's blend.
const setIndices = Array.from({ length: MAX_SKIN_SETS - 1 }, (_, i) => i + 1);
const SKIN_SET_ATTRIBUTES = setIndices.map((k) => `#if defined(USE_SKINNING) && ST_SKIN_SETS > ${k}
attribute vec4 joints_${k};
attribute vec4 weights_${k};
#endif`).join('\n');
const SKIN_SET_BLEND = setIndices.map((k) => `#if ST_SKIN_SETS > ${k}
  skin += weights_${k}.x * getBoneMatrix(joints_${k}.x) + weights_${k}.y * getBoneMatrix(joints_${k}.y) +
          weights_${k}.z * getBoneMatrix(joints_${k}.z) + weights_${k}.w * getBoneMatrix(joints_${k}.w);
#endif`).join('\n');
const TOON_VERTEX = /* glsl */ `
#include <morphtarget_pars_vertex>
#include <skinning_pars_vertex>
${SKIN_SET_ATTRIBUTES}
${SKIN_NORMAL_RULE}
attribute float a_offset;  // shading offset at full strength (frame's, interpolated)
attribute vec2 a_uv;       // the base colour texture's TEXCOORD_n (albedo)
attribute vec3 a_colour;   // COLOR_0 (albedo)
uniform mat3 u_uv_transform;        // KHR_texture_transform (identity without)
uniform bool u_has_vertex_colour;
varying vec3 v_position;   // world space
varying vec3 v_normal;
varying float v_offset;
varying vec2 v_uv;
varying vec3 v_colour;
void main() {
  vec3 objectNormal = vec3(normal);
  #include <morphnormal_vertex>
  vec3 transformed = vec3(position);
  #include <morphtarget_vertex>
#ifdef USE_SKINNING
  #include <skinbase_vertex>
  mat4 skin = skinWeight.x * boneMatX + skinWeight.y * boneMatY + skinWeight.z * boneMatZ +
              skinWeight.w * boneMatW;
${SKIN_SET_BLEND}
  vec3 world = (skin * vec4(transformed, 1.0)).xyz;
  v_normal = skinNormal(mat3(skin), objectNormal);
#else
  vec3 world = (modelMatrix * vec4(transformed, 1.0)).xyz;
  v_normal = skinNormal(mat3(modelMatrix), objectNormal);
#endif
  v_position = world;
  v_offset = a_offset;
  v_uv = (u_uv_transform * vec3(a_uv, 1.0)).xy;
  v_colour = u_has_vertex_colour ? a_colour : vec3(1.0);
  gl_Position = projectionMatrix * viewMatrix * vec4(world, 1.0);
}`;

// --- toon rule (the GLSL port of lib/toon/toon_rule.h; shaders/toon.frag holds the same
// function, tests/web checks the text, tests/toon/test_toon_gl.cpp the CPU image) ---
export const TOON_RULE = /* glsl */ `
bool toonBright(vec3 light, vec3 position, vec3 normal, float offsetTerm, float threshold) {
  return dot(normalize(light - position), normal) + offsetTerm > threshold;
}`;
// --- end toon rule ---

// --- albedo rule (the GLSL port of lib/toon/surface_albedo.h ToonShown; shaders/toon.frag
// holds the same function, tests/web checks the text) ---
export const ALBEDO_RULE = /* glsl */ `
vec3 toonShown(vec3 tone, vec3 albedo) {
  return tone * albedo;
}`;
// --- end albedo rule ---

const TOON_FRAGMENT = /* glsl */ `${TOON_RULE}
${ALBEDO_RULE}
uniform vec3 u_light;
uniform float u_threshold;
uniform float u_aggressiveness;
uniform vec3 u_bright;
uniform vec3 u_dark;
uniform vec3 u_base_colour;
uniform sampler2D u_albedo_map;
uniform bool u_has_albedo_map;
varying vec3 v_position;
varying vec3 v_normal;
varying float v_offset;
varying vec2 v_uv;
varying vec3 v_colour;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  bool bright = toonBright(u_light, v_position, n, u_aggressiveness * v_offset, u_threshold);
  vec3 albedo = u_base_colour * v_colour;
  if (u_has_albedo_map) albedo *= texture2D(u_albedo_map, v_uv).rgb;
  gl_FragColor = vec4(toonShown(bright ? u_bright : u_dark, albedo), 1.0);
}`;

export function makeToonMaterial() {
  return new THREE.ShaderMaterial({
    uniforms: {
      u_light: { value: new THREE.Vector3() },
      u_threshold: { value: 0.5 },
      u_aggressiveness: { value: 0.0 },
      u_bright: { value: new THREE.Vector3(1, 1, 1) },
      u_dark: { value: new THREE.Vector3(0.35, 0.35, 0.35) },
      u_base_colour: { value: new THREE.Vector3(1, 1, 1) },
      u_albedo_map: { value: null },
      u_has_albedo_map: { value: false },
      u_has_vertex_colour: { value: false },
      u_uv_transform: { value: new THREE.Matrix3() },
    },
    defines: { ST_SKIN_SETS: 1 }, // setSkinSets
    vertexShader: TOON_VERTEX,
    fragmentShader: TOON_FRAGMENT,
    side: THREE.DoubleSide, // no culling, as the reference
  });
}

// The toon material reads `sets` influence sets (skin_sets.js skinSetCount; at least 1).
export function setSkinSets(material, sets) {
  const k = Math.max(1, sets);
  if (material.defines.ST_SKIN_SETS === k) return;
  material.defines.ST_SKIN_SETS = k;
  material.needsUpdate = true;
}

const LINE_VERTEX = /* glsl */ `
attribute vec3 instanceStart;
attribute vec3 instanceEnd;
uniform vec2 u_viewport;     // pixels of the eye's image
uniform float u_width;       // pixels
uniform float u_depth_bias;  // NDC z pulled toward the eye
void main() {
  // position.x: 0 = start, 1 = end; position.y: side (-1, +1) along the normal;
  // position.z: -1 at the start, +1 at the end (extension along the segment).
  vec4 a = projectionMatrix * modelViewMatrix * vec4(instanceStart, 1.0);
  vec4 b = projectionMatrix * modelViewMatrix * vec4(instanceEnd, 1.0);
  if (a.w <= 0.0 || b.w <= 0.0) {  // crosses the eye plane: skipped, as lines.geom does
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  vec2 sa = a.xy / a.w * 0.5 * u_viewport;
  vec2 sb = b.xy / b.w * 0.5 * u_viewport;
  vec2 dir = sb - sa;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x) * (0.5 * u_width);
  vec2 ext = dir * (0.5 * u_width);
  vec2 off = position.z * ext + position.y * nrm;
  vec4 p = position.x < 0.5 ? a : b;
  vec2 o = off / (0.5 * u_viewport) * p.w;
  gl_Position = vec4(p.xy + o, p.z - u_depth_bias * p.w, p.w);
}`;

const LINE_FRAGMENT = /* glsl */ `
uniform vec3 u_color;
void main() { gl_FragColor = vec4(u_color, 1.0); }`;

export function makeLineMaterial() {
  return new THREE.ShaderMaterial({
    uniforms: {
      u_viewport: { value: new THREE.Vector2(1, 1) },
      u_width: { value: 2.0 },
      u_depth_bias: { value: 2e-4 },
      u_color: { value: new THREE.Vector3(0, 0, 0) },
    },
    vertexShader: LINE_VERTEX,
    fragmentShader: LINE_FRAGMENT,
    side: THREE.DoubleSide,
  });
}

// segments: Float32Array of (x0,y0,z0, x1,y1,z1) per segment, world space.
export function makeSegmentsGeometry(segments) {
  const g = new THREE.InstancedBufferGeometry();
  // Corners in lines.geom's order: (a, -nrm), (a, +nrm), (b, -nrm), (b, +nrm).
  g.setAttribute('position', new THREE.Float32BufferAttribute(
    [0, -1, -1, 0, 1, -1, 1, -1, 1, 1, 1, 1], 3));
  g.setIndex([0, 1, 2, 2, 1, 3]);
  const buffer = new THREE.InstancedInterleavedBuffer(segments, 6, 1);
  g.setAttribute('instanceStart', new THREE.InterleavedBufferAttribute(buffer, 3, 0));
  g.setAttribute('instanceEnd', new THREE.InterleavedBufferAttribute(buffer, 3, 3));
  g.instanceCount = segments.length / 6;
  return g;
}

// Anaglyph (thesis §4.5.2): red from the left eye, green and blue from the right, as
// ComposeAnaglyph of lib/render does with the two eye images.
export function makeAnaglyphMaterial(left, right) {
  return new THREE.ShaderMaterial({
    uniforms: { t_left: { value: left }, t_right: { value: right } },
    vertexShader: /* glsl */ `
varying vec2 v_uv;
void main() { v_uv = uv; gl_Position = vec4(position.xy, 0.0, 1.0); }`,
    fragmentShader: /* glsl */ `
uniform sampler2D t_left;
uniform sampler2D t_right;
varying vec2 v_uv;
void main() {
  gl_FragColor = vec4(texture2D(t_left, v_uv).r, texture2D(t_right, v_uv).gb, 1.0);
}`,
    depthTest: false,
    depthWrite: false,
  });
}

// The albedo of a loaded glTF triangle mesh for the toon material (surface_albedo.h): the
// material's baseColorFactor, its baseColorTexture (bilinear, no mipmaps, raw values: no sRGB
// decode, as the reference) at the TEXCOORD_n the JSON names, KHR_texture_transform as the
// extension defines it (uv' = T·R·S·uv), COLOR_0. `materialJson` is the glTF JSON of the
// material (or undefined), `mesh` the THREE.Mesh GLTFLoader built for the primitive.
// Sets the uniforms and the a_uv / a_colour attributes; returns a summary for the file panel.
export function applyAlbedo(material, mesh, materialJson) {
  const u = material.uniforms;
  const geometry = mesh.geometry;
  const pbr = (materialJson && materialJson.pbrMetallicRoughness) || {};
  const f = pbr.baseColorFactor || [1, 1, 1, 1];
  u.u_base_colour.value.set(f[0], f[1], f[2]);
  const colour = geometry.attributes.color;
  u.u_has_vertex_colour.value = !!colour;
  if (colour) geometry.setAttribute('a_colour', colour);
  const info = pbr.baseColorTexture;
  const map = mesh.material && mesh.material.map;
  u.u_has_albedo_map.value = false;
  u.u_albedo_map.value = null;
  u.u_uv_transform.value.identity();
  if (!info || !map) return { texture: false, vertex_colour: !!colour, factor: f.slice(0, 3) };
  const tt = (info.extensions || {}).KHR_texture_transform || {};
  const set = tt.texCoord ?? info.texCoord ?? 0;
  const uv = geometry.attributes[set === 0 ? 'uv' : `uv${set}`];
  if (!uv) throw new Error(`the material's baseColorTexture uses TEXCOORD_${set}, which the mesh does not have`);
  geometry.setAttribute('a_uv', uv);
  const [ox, oy] = tt.offset || [0, 0];
  const [sx, sy] = tt.scale || [1, 1];
  const r = tt.rotation || 0, c = Math.cos(r), s = Math.sin(r);
  u.u_uv_transform.value.set(c * sx, s * sy, ox, -s * sx, c * sy, oy, 0, 0, 1);
  const tex = map.clone();
  tex.colorSpace = THREE.NoColorSpace;
  tex.generateMipmaps = false;
  tex.minFilter = THREE.LinearFilter;
  tex.magFilter = THREE.LinearFilter;
  tex.matrixAutoUpdate = false; // our own transform above
  tex.needsUpdate = true;
  u.u_albedo_map.value = tex;
  u.u_has_albedo_map.value = true;
  return { texture: true, tex_coord: set, vertex_colour: !!colour, factor: f.slice(0, 3) };
}
