#version 450 core
// Reference renderer, GPU posing of a document without NORMAL (issue 22; gpu_skinning.h):
// the posed positions of skin.vert's pass (6 floats per vertex) get area-weighted normals,
// as the CPU pose's ComputeAreaWeightedNormals (gltf/read_enriched_gltf.h): the sum over the
// vertex's triangles of (p_next − p) × (p_prev − p) — twice the area times the face normal,
// the same for each corner of a triangle — normalised (zero: +Z). The fans are
// BuildVertexFans' (render/runtime_lines.h), as for ridges_dq1.vert.
layout(std430, binding = 0) readonly buffer Posed { float posed[]; };
layout(std430, binding = 1) readonly buffer FanOffsets { uint fan_offset[]; };
layout(std430, binding = 2) readonly buffer Fans { uint fan[]; };

out vec3 v_position;
out vec3 v_normal;

vec3 PosedPosition(uint v) {
  return vec3(posed[6u * v], posed[6u * v + 1u], posed[6u * v + 2u]);
}

void main() {
  uint v = uint(gl_VertexID);
  vec3 p = PosedPosition(v);
  vec3 n = vec3(0.0);
  for (uint c = fan_offset[v]; c < fan_offset[v + 1u]; ++c)
    n += cross(PosedPosition(fan[2u * c]) - p, PosedPosition(fan[2u * c + 1u]) - p);
  float len = length(n);
  v_position = p;
  v_normal = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
}
