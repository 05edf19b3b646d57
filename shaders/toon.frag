#version 450 core
// Reference renderer, toon pass, fragment stage: bright where L·N + a·O > t (thesis §3.3
// with the local edits of §4.3, Eq. 4.3), L from the fragment to the point light. Back faces
// (open shells seen through an opening) are lit with the normal flipped toward the eye, as
// the G-buffer does, so analysis and rendering agree.
in vec3 v_position;
in vec3 v_normal;
in float v_offset;
in float v_depth;

uniform vec3 u_light;  // relative to origin
uniform float u_threshold;
uniform float u_aggressiveness;
uniform vec3 u_bright;
uniform vec3 u_dark;

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(u_light - v_position);
  float d = dot(l, n) + u_aggressiveness * v_offset;
  o_color = vec4(d > u_threshold ? u_bright : u_dark, 1.0);
  o_depth = v_depth;
}
