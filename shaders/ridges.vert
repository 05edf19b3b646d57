#version 450 core
// Runtime apparent ridges, vertex stage (Judd, Durand, Adelson 2007 §3-4; thesis §4.2):
// per vertex the view-dependent curvature q1 (the SQUARE of the largest view-dependent
// curvature, rtsc's convention) and its direction t1 from the baked curvature attributes.
// A float port of AtVertex in lib/lines/view_dependent_curvature.cpp (the CPU path of the
// bake) so both find the same lines; the runtime rule is in docs/rendering.md "Runtime
// apparent ridges". Run once per frame over the vertices (GL_POINTS) with transform feedback
// capturing the outputs (they depend on the center eye, not on the eye drawn);
// ridges_dq1.vert then adds rtsc's finite-difference Dt1q1 and ridges_pass.vert feeds the
// result to ridges.geom for each eye.
layout(location = 0) in vec3 a_position;   // relative to origin
layout(location = 1) in vec3 a_normal;     // the curvature stage's unit normal
layout(location = 3) in vec2 a_curvature;  // k1, k2 (1/length), |k1| >= |k2|
layout(location = 4) in vec3 a_d1;         // unit principal direction of k1; d2 = n × d1
layout(location = 6) in float a_threshold; // T of this frame (1/length², compared with q1)

uniform vec3 u_eye;         // the CENTER eye, relative to origin (both eyes: same lines)

out vec3 v_position;  // relative to origin
out float v_ndotv;
out float v_q1;
out vec3 v_t1;        // unit world tangent
out float v_dq1;      // 0 here; ridges_dq1.vert fills it
out float v_threshold;

// At the exact silhouette q1 is infinite (JDA07 §3); as on the CPU a finite stand-in.
const float kMinNdotV = 1e-6;

void main() {
  v_position = a_position;
  v_threshold = a_threshold;
  gl_Position = vec4(0.0);  // rasterizer discard: not drawn

  vec3 n = a_normal;
  vec3 e1 = a_d1;
  vec3 e2 = cross(n, e1);
  float k1 = a_curvature.x, k2 = a_curvature.y;
  vec3 wv = u_eye - a_position;
  float L = length(wv);
  v_ndotv = 0.0;
  v_q1 = 0.0;
  v_t1 = vec3(0.0);
  v_dq1 = 0.0;
  if (!(L > 0.0)) return;
  vec3 w = wv / L;
  float u = dot(w, e1), v = dot(w, e2), c = dot(w, n);
  v_ndotv = c;
  float rho = sqrt(u * u + v * v);
  // ŵ, the unit tangent part of the view vector (JDA07 eq. 2); any unit vector when looking
  // straight down the normal (P⁻¹ = I there).
  bool has_dir = rho > 1e-12;
  vec2 wh = has_dir ? vec2(u, v) / rho : vec2(1.0, 0.0);
  bool clamped = abs(c) < kMinNdotV;
  float ac = clamped ? kMinNdotV : abs(c);
  float sigma = 1.0 / ac - 1.0;
  // GLSL matrices are column-major: mat2(m00, m10, m01, m11). All of these are symmetric
  // except Q, which is built explicitly by columns.
  mat2 Pinv = mat2(1.0) + sigma * outerProduct(wh, wh);
  mat2 S = mat2(k1, 0.0, 0.0, k2);
  mat2 Q = S * Pinv;
  mat2 M = transpose(Q) * Q;
  // Largest eigenvalue of the symmetric M and its unit eigenvector (the better conditioned
  // of the two expressions, as MaxEigen on the CPU).
  float a = M[0][0], b = M[1][0], d = M[1][1];
  float mean = 0.5 * (a + d);
  float disc = sqrt(max(0.0, 0.25 * (a - d) * (a - d) + b * b));
  float q1 = mean + disc;
  vec2 x = vec2(b, q1 - a), y = vec2(q1 - d, b);
  vec2 t = dot(x, x) >= dot(y, y) ? x : y;
  float len = length(t);
  t = len > 0.0 ? t / len : (a >= d ? vec2(1.0, 0.0) : vec2(0.0, 1.0));
  v_q1 = q1;
  v_t1 = t.x * e1 + t.y * e2;
  // Dt1q1 needs the neighbours' q1: ridges_dq1.vert, the next pass (rtsc's finite difference).
}
