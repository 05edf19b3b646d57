#version 450 core
// Center-eye G-buffer, fragment stage (thesis §4.5.2): world position, interpolated vertex
// normal, K_smooth interpolated from the vertices, linear depth, triangle id.
// Back faces (seen through openings of open shells) keep the nearest surface via the depth
// test; their normal is flipped to face the eye and the flag in o_normal.w is set to 1.
in vec3 v_position;
in vec3 v_normal;
in float v_k;
in float v_depth;

layout(location = 0) out vec4 o_position;  // xyz relative to origin, w = 1
layout(location = 1) out vec4 o_normal;    // xyz unit normal, w = 1 for a back face
layout(location = 2) out vec2 o_k_depth;   // K_smooth, depth
layout(location = 3) out int o_triangle;   // the mesh's triangle index

// The mesh is drawn in chunks (lib/gbuffer/render_gbuffer.cpp): gl_PrimitiveID counts from 0
// in each draw call, u_first_triangle is the chunk's first triangle.
uniform int u_first_triangle;

void main() {
  vec3 n = normalize(v_normal);
  float back = 0.0;
  if (!gl_FrontFacing) {
    n = -n;
    back = 1.0;
  }
  o_position = vec4(v_position, 1.0);
  o_normal = vec4(n, back);
  o_k_depth = vec2(v_k, v_depth);
  o_triangle = u_first_triangle + gl_PrimitiveID;
}
