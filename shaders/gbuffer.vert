#version 450 core
// Center-eye G-buffer, vertex stage (thesis §4.5.2). Positions arrive relative to `origin`
// (the mesh's bounding-box center, see lib/gbuffer/render_gbuffer.cpp) so float keeps digits.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_k;

uniform mat4 u_view;        // view matrix with the origin translation folded in
uniform mat4 u_projection;

out vec3 v_position;  // relative to origin
out vec3 v_normal;
out float v_k;
out float v_depth;    // linear view-space depth, -z_view

void main() {
  vec4 view_pos = u_view * vec4(a_position, 1.0);
  v_position = a_position;
  v_normal = a_normal;
  v_k = a_k;
  v_depth = -view_pos.z;
  gl_Position = u_projection * view_pos;
}
