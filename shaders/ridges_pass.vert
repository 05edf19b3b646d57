#version 450 core
// Runtime lines, per-eye vertex stage: hands the per-vertex view-dependent curvature that
// ridges.vert computed for this frame (captured by transform feedback, 10 floats per
// vertex) to ridges.geom, with the vertex index.
layout(location = 0) in vec3 a_position;  // relative to origin
layout(location = 1) in float a_ndotv;
layout(location = 2) in float a_q1;
layout(location = 3) in vec3 a_t1;
layout(location = 4) in float a_dq1;
layout(location = 5) in float a_threshold;

out vec3 v_position;
out float v_ndotv;
out float v_q1;
out vec3 v_t1;
out float v_dq1;
out float v_threshold;
flat out int v_id;  // vertex index: edge crossings are computed lower index first

void main() {
  v_position = a_position;
  v_ndotv = a_ndotv;
  v_q1 = a_q1;
  v_t1 = a_t1;
  v_dq1 = a_dq1;
  v_threshold = a_threshold;
  v_id = gl_VertexID;
  gl_Position = vec4(a_position, 1.0);  // ridges.geom projects the points it emits
}
