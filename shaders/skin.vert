#version 450 core
// Reference renderer, GPU posing (issue 22, docs/animation.md "GPU posing";
// lib/anim/scene_skinning.h, lib/render/gpu_skinning.h): one vertex per invocation, outputs
// captured by transform feedback into a buffer laid out as the toon pass's vertex buffer.
// The rule of lib/anim/pose_vertices.cpp: morph deltas first, p' = p + Σ_k w_k Δp_k (normals
// too), then the blend of world matrices M = Σ_i w_i J_i (skin joints, or the node's global
// with weight 1), position M·p', normal skinNormal(M, n') renormalised (zero: +Z, as
// pose_baked_file.cpp). The matrices come with the renderer's origin folded in, so positions
// leave relative to it, as the toon pass expects.
layout(location = 0) in vec3 a_position;     // primitive space
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_pose;        // influence first, count; morph first, count
layout(location = 3) in uint a_weight_first; // first morph weight slot

struct Influence {
  int matrix;
  float weight;
};
layout(std430, binding = 0) readonly buffer Influences { Influence influences[]; };
layout(std430, binding = 1) readonly buffer Matrices { mat4 matrices[]; };
layout(std430, binding = 2) readonly buffer MorphDeltas { vec4 deltas[]; };  // position, normal
layout(std430, binding = 3) readonly buffer MorphWeights { float morph_weights[]; };

out vec3 v_position;
out vec3 v_normal;

// --- skin normal rule (lib/anim/pose_vertices.cpp; web/src/materials.js holds the same
// function, tests/web checks the text) ---
vec3 skinNormal(mat3 a, vec3 n) {
  vec3 c0 = cross(a[1], a[2]);
  vec3 c1 = cross(a[2], a[0]);
  vec3 c2 = cross(a[0], a[1]);
  float s = dot(a[0], c0) < 0.0 ? -1.0 : 1.0;
  return s * (mat3(c0, c1, c2) * n);
}
// --- end skin normal rule ---

void main() {
  vec3 p = a_position;
  vec3 n = a_normal;
  for (uint k = 0u; k < a_pose.w; ++k) {
    float w = morph_weights[a_weight_first + k];
    if (w != 0.0) {
      p += w * deltas[2u * (a_pose.z + k)].xyz;
      n += w * deltas[2u * (a_pose.z + k) + 1u].xyz;
    }
  }
  mat4 m = mat4(0.0);
  for (uint i = a_pose.x; i < a_pose.x + a_pose.y; ++i) {
    Influence f = influences[i];
    if (f.weight != 0.0) m += f.weight * matrices[f.matrix];
  }
  v_position = (m * vec4(p, 1.0)).xyz;
  vec3 t = skinNormal(mat3(m), n);
  float len = length(t);
  v_normal = len > 0.0 ? t / len : vec3(0.0, 0.0, 1.0);
}
