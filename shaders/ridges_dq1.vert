#version 450 core
// Runtime apparent ridges, second per-frame vertex stage: rtsc's finite-difference Dt1q1
// (compute_Dt1q1; the CPU rule is FiniteDifferenceDt1q1 in
// lib/lines/view_dependent_curvature.cpp, view_dependent_curvature.h states it). Reads what
// ridges.vert captured for every vertex (position, n·w, q1, t1, T) and the vertex's fan,
// writes the same record with Dt1q1 filled in, for ridges_pass.vert / ridges.geom.
// For each triangle around the vertex (increasing triangle index), the line through the
// vertex along t1 crosses the opposite edge at weight λ in [0, 1): the difference of q1 there
// (linear along the edge) and at the vertex over the distance along t1 times |n·w|; the mean
// of the first two estimates, the only one, or 0.
layout(location = 1) in vec3 a_normal;  // the curvature stage's unit normal

// ridges.vert's transform-feedback record, 10 floats per vertex:
// position (3), n·w, q1, t1 (3), Dt1q1 (unused here), T.
layout(std430, binding = 0) readonly buffer Pass1 { float pass1[]; };
// The fans: corners of vertex v are fan[fan_offset[v] .. fan_offset[v+1]), each the two
// other vertices of its triangle (next, previous), increasing triangle index.
layout(std430, binding = 1) readonly buffer FanOffset { uint fan_offset[]; };
layout(std430, binding = 2) readonly buffer Fan { uvec2 fan[]; };

out vec3 v_position;
out float v_ndotv;
out float v_q1;
out vec3 v_t1;
out float v_dq1;
out float v_threshold;

const float kMinNdotV = 1e-6;  // as ridges.vert and the CPU

vec3 Position(int v) { return vec3(pass1[10 * v], pass1[10 * v + 1], pass1[10 * v + 2]); }
float Q1(int v) { return pass1[10 * v + 4]; }

void main() {
  int i = gl_VertexID;
  gl_Position = vec4(0.0);  // rasterizer discard: not drawn
  v_position = Position(i);
  v_ndotv = pass1[10 * i + 3];
  v_q1 = Q1(i);
  v_t1 = vec3(pass1[10 * i + 5], pass1[10 * i + 6], pass1[10 * i + 7]);
  v_threshold = pass1[10 * i + 9];
  vec3 t2 = cross(a_normal, v_t1);
  float scale = max(abs(v_ndotv), kMinNdotV);
  float sum = 0.0;
  int count = 0;
  int end = int(fan_offset[i + 1]);
  for (int c = int(fan_offset[i]); c < end && count < 2; ++c) {
    int a = int(fan[c].x), b = int(fan[c].y);
    vec3 da = Position(a) - v_position, db = Position(b) - v_position;
    float sa = dot(da, t2), sb = dot(db, t2);
    float lambda = sb / (sb - sa);  // weight of a
    if (!(lambda >= 0.0 && lambda < 1.0)) continue;
    vec3 d = lambda * da + (1.0 - lambda) * db;
    float dist = dot(d, v_t1) * scale;
    if (!(dist != 0.0) || isinf(dist)) continue;
    float q = lambda * Q1(a) + (1.0 - lambda) * Q1(b);
    sum += (q - v_q1) / dist;
    ++count;
  }
  v_dq1 = count == 2 ? 0.5 * sum : sum;
}
