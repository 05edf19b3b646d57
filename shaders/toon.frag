#version 450 core
// Reference renderer, toon pass, fragment stage. Back faces (open shells seen through an
// opening) are lit with the normal flipped toward the eye, as the G-buffer does, so analysis
// and rendering agree.

// --- toon rule (the GLSL port of lib/toon/toon_rule.h; web/src/materials.js holds the same
// function, tests/web checks the text, tests/toon/test_toon_gl.cpp the CPU image) ---
// Thesis §3.3 with the local edits of §4.3 (Eq. 4.3): bright ⇔ L·N + a·O > t, L from the
// surface point to the point light, N the unit normal facing the eye, a·O the aggressiveness
// times the interpolated shading offset, t the threshold.
bool toonBright(vec3 light, vec3 position, vec3 normal, float offsetTerm, float threshold) {
  return dot(normalize(light - position), normal) + offsetTerm > threshold;
}
// --- end toon rule ---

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
  bool bright = toonBright(u_light, v_position, n, u_aggressiveness * v_offset, u_threshold);
  o_color = vec4(bright ? u_bright : u_dark, 1.0);
  o_depth = v_depth;
}
