#version 450 core
// Thick lines (thesis §4.2: "rendered as thick lines using a geometry shader that renders
// each segment as two triangles forming a quad", with "a depth offset in the z-buffer to make
// them less occluded by the geometry that they rest on"). Width in pixels, constant on screen.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

in float v_depth[];
out float g_depth;

uniform vec2 u_viewport;     // pixels
uniform float u_width;       // pixels
uniform float u_depth_bias;  // NDC z pulled toward the eye

void main() {
  vec4 a = gl_in[0].gl_Position;
  vec4 b = gl_in[1].gl_Position;
  // Segments crossing the eye plane are skipped rather than clipped (lines lie on the
  // object, which is in front of the near plane).
  if (a.w <= 0.0 || b.w <= 0.0) return;
  vec2 sa = a.xy / a.w * 0.5 * u_viewport;
  vec2 sb = b.xy / b.w * 0.5 * u_viewport;
  vec2 dir = sb - sa;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x) * (0.5 * u_width);
  // Extend by half the width along the segment so consecutive segments join without gaps.
  vec2 ext = dir * (0.5 * u_width);
  vec2 off[4] = vec2[](-ext - nrm, -ext + nrm, ext - nrm, ext + nrm);
  for (int i = 0; i < 4; ++i) {
    vec4 p = i < 2 ? a : b;
    vec2 o = off[i] / (0.5 * u_viewport) * p.w;
    gl_Position = vec4(p.xy + o, p.z - u_depth_bias * p.w, p.w);
    g_depth = i < 2 ? v_depth[0] : v_depth[1];
    EmitVertex();
  }
  EndPrimitive();
}
