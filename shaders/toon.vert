#version 450 core
// Reference renderer, toon pass, vertex stage (thesis §3.3, §4.3 Eq. 4.3).
// Positions arrive relative to `origin` (the mesh's bounding-box center) so float keeps digits.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_offset;  // per-vertex shading offset at full strength
// Albedo (lib/toon/surface_albedo.h): uv with KHR_texture_transform applied, and
// baseColorFactor × COLOR_0; constant (0, 0) and (1, 1, 1) for an asset without albedo.
layout(location = 3) in vec2 a_uv;
layout(location = 4) in vec3 a_colour;

uniform mat4 u_view;  // view matrix with the origin translation folded in
uniform mat4 u_projection;

out vec3 v_position;
out vec3 v_normal;
out float v_offset;
out float v_depth;
out vec2 v_uv;
out vec3 v_colour;

void main() {
  vec4 view_pos = u_view * vec4(a_position, 1.0);
  v_position = a_position;
  v_normal = a_normal;
  v_offset = a_offset;
  v_uv = a_uv;
  v_colour = a_colour;
  v_depth = -view_pos.z;
  gl_Position = u_projection * view_pos;
}
