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

// --- albedo rule (the GLSL port of lib/toon/surface_albedo.h ToonShown; web/src/materials.js
// holds the same function, tests/web checks the text, tests/toon/test_albedo_gl.cpp the CPU
// image): shown colour = tone × albedo, albedo = colour × texel, all as stored (no sRGB). ---
vec3 toonShown(vec3 tone, vec3 albedo) {
  return tone * albedo;
}
// --- end albedo rule ---

in vec3 v_position;
in vec3 v_normal;
in float v_offset;
in float v_depth;
in vec2 v_uv;
in vec3 v_colour;

uniform vec3 u_light;  // relative to origin
uniform float u_threshold;
uniform float u_aggressiveness;
uniform vec3 u_bright;
uniform vec3 u_dark;
// baseColorTexture: bilinear, no mipmaps, the sampler's wrap modes (surface_albedo.h).
uniform sampler2D u_albedo_map;
uniform bool u_has_albedo_map;

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  bool bright = toonBright(u_light, v_position, n, u_aggressiveness * v_offset, u_threshold);
  vec3 albedo = v_colour;
  if (u_has_albedo_map) albedo *= texture(u_albedo_map, v_uv).rgb;
  o_color = vec4(toonShown(bright ? u_bright : u_dark, albedo), 1.0);
  o_depth = v_depth;
}
