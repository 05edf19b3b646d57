#version 450 core
// Runtime lines, geometry stage: per triangle (with its three neighbours, drawn as
// GL_TRIANGLES_ADJACENCY) the apparent-ridge segment(s) and the contour edges for the
// current view, emitted as thick screen-space quads like lines.geom (thesis §4.2).
//
// Ridges: the rules of FindApparentRidges (lib/lines/apparent_ridges.h, rtsc 1.6's
// draw_face_app_ridges) on the per-vertex values of ridges.vert / ridges_dq1.vert (via
// ridges_pass.vert):
//   g = Dt1q1·t1 per corner; edge (a, b) has a zero crossing when g_a·g_b <= 0; the crossing
//   is at λ = |Dt1q1_a| / (|Dt1q1_a| + |Dt1q1_b|) from the LOWER vertex index (so both
//   triangles of an edge give the same point); two crossings: one segment, three: each to
//   the centroid; q1 and T interpolated like the point, a segment is kept when q1 > T at one
//   of its ends and it passes rtsc's maximum ("Trim AR") test; no back-face culling;
//   triangles where no corner passes T: nothing.
// Contours: the edge to a neighbour that faces the other way (face normals, as FindContours,
//   lib/lines/contours.h), emitted by the front-facing triangle only, so once. Boundary edges
//   (the neighbour slot repeats this triangle's own opposite corner) are skipped: the baked
//   border lines are view-independent and drawn by the baked-lines pass.
layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 24) out;

in vec3 v_position[];
in float v_ndotv[];
in float v_q1[];
in vec3 v_t1[];
in float v_dq1[];
in float v_threshold[];
flat in int v_id[];
out float g_depth;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_eye;          // center eye, relative to origin
uniform vec2 u_viewport;     // pixels
uniform float u_width;       // pixels
uniform float u_depth_bias;  // NDC z pulled toward the eye
uniform bool u_ridges;
uniform bool u_contours;

// Segment a-b (relative to origin) as a quad of u_width pixels: the expansion of lines.geom.
void EmitSegment(vec3 pa, vec3 pb) {
  vec4 va = u_view * vec4(pa, 1.0), vb = u_view * vec4(pb, 1.0);
  vec4 a = u_projection * va, b = u_projection * vb;
  if (a.w <= 0.0 || b.w <= 0.0) return;
  vec2 sa = a.xy / a.w * 0.5 * u_viewport;
  vec2 sb = b.xy / b.w * 0.5 * u_viewport;
  vec2 dir = sb - sa;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x) * (0.5 * u_width);
  vec2 ext = dir * (0.5 * u_width);
  vec2 off[4] = vec2[](-ext - nrm, -ext + nrm, ext - nrm, ext + nrm);
  for (int i = 0; i < 4; ++i) {
    vec4 p = i < 2 ? a : b;
    vec2 o = off[i] / (0.5 * u_viewport) * p.w;
    gl_Position = vec4(p.xy + o, p.z - u_depth_bias * p.w, p.w);
    g_depth = i < 2 ? -va.z : -vb.z;
    EmitVertex();
  }
  EndPrimitive();
}

struct Crossing {
  vec3 p;
  float q1;
  float T;
};

// Corner k of the triangle is gl_in[2k].
Crossing EdgeCrossing(int ka, int kb) {
  int a = 2 * ka, b = 2 * kb;
  if (v_id[b] < v_id[a]) {
    int s = a;
    a = b;
    b = s;
  }
  float ea = abs(v_dq1[a]), eb = abs(v_dq1[b]);
  float sum = ea + eb;
  float lb = sum > 0.0 ? ea / sum : 0.5;
  float la = 1.0 - lb;
  Crossing x;
  x.p = la * v_position[a] + lb * v_position[b];
  x.q1 = la * v_q1[a] + lb * v_q1[b];
  x.T = la * v_threshold[a] + lb * v_threshold[b];
  return x;
}

// rtsc's draw_segment_app_ridge: kept when q1 > T at one end and, the maximum test, when
// with perp = n_face × (x − y) the corner `mid` between the two crossed edges has g·perp < 0
// and the other two g·perp > 0.
void EmitRidge(vec3 g[3], int mid, Crossing x, Crossing y) {
  if (!(x.q1 > x.T || y.q1 > y.T)) return;
  vec3 n = cross(v_position[2] - v_position[0], v_position[4] - v_position[0]);
  vec3 perp = cross(n, x.p - y.p);
  for (int k = 0; k < 3; ++k) {
    float d = dot(g[k], perp);
    if (k == mid ? !(d < 0.0) : !(d > 0.0)) return;
  }
  EmitSegment(x.p, y.p);
}

void Ridges() {
  if (v_q1[0] <= v_threshold[0] && v_q1[2] <= v_threshold[2] && v_q1[4] <= v_threshold[4]) return;
  vec3 g[3];
  for (int k = 0; k < 3; ++k) g[k] = v_dq1[2 * k] * v_t1[2 * k];
  bool z[3];
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    z[k] = dot(g[k], g[(k + 1) % 3]) <= 0.0;
    count += z[k] ? 1 : 0;
  }
  if (count < 2) return;
  Crossing x[3];
  for (int k = 0; k < 3; ++k)
    if (z[k]) x[k] = EdgeCrossing(k, (k + 1) % 3);
  if (count == 2) {
    int m = !z[0] ? 0 : (!z[1] ? 1 : 2);  // the edge without a crossing
    EmitRidge(g, (m + 2) % 3, x[(m + 1) % 3], x[(m + 2) % 3]);
    return;
  }
  Crossing center;
  center.p = (v_position[0] + v_position[2] + v_position[4]) / 3.0;
  center.q1 = (v_q1[0] + v_q1[2] + v_q1[4]) / 3.0;
  center.T = (v_threshold[0] + v_threshold[2] + v_threshold[4]) / 3.0;
  for (int i = 0; i < 3; ++i) {
    int k = (i + 1) % 3;  // edges 1, 2, 0 as rtsc
    EmitRidge(g, (k + 1) % 3, x[k], center);
  }
}

bool FrontFacing(vec3 p0, vec3 p1, vec3 p2) {
  return dot(cross(p1 - p0, p2 - p0), p0 - u_eye) < 0.0;
}

void Contours() {
  vec3 p0 = v_position[0], p1 = v_position[2], p2 = v_position[4];
  if (!FrontFacing(p0, p1, p2)) return;
  // Edge k runs from corner k to corner k+1; its neighbour's apex is gl_in[2k+1] and the
  // neighbour, counter-clockwise like this triangle, is (corner k+1, corner k, apex).
  for (int k = 0; k < 3; ++k) {
    vec3 a = v_position[2 * k], b = v_position[(2 * k + 2) % 6];
    vec3 apex = v_position[2 * k + 1];
    if (v_id[2 * k + 1] == v_id[(2 * k + 4) % 6]) continue;  // boundary edge
    if (!FrontFacing(b, a, apex)) EmitSegment(a, b);
  }
}

void main() {
  if (u_ridges) Ridges();
  if (u_contours) Contours();
}
