#version 450 core
in float g_depth;
uniform vec3 u_color;
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;
void main() {
  o_color = vec4(u_color, 1.0);
  o_depth = g_depth;
}
