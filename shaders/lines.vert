#version 450 core
// Reference renderer, line pass (thesis §4.2): polyline segments as GL_LINES, expanded to
// screen-space quads by lines.geom.
layout(location = 0) in vec3 a_position;  // relative to origin
uniform mat4 u_view;
uniform mat4 u_projection;
out float v_depth;
void main() {
  vec4 view_pos = u_view * vec4(a_position, 1.0);
  v_depth = -view_pos.z;
  gl_Position = u_projection * view_pos;
}
