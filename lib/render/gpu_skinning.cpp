// GPU posing for the reference renderer (gpu_skinning.h).
#include "render/gpu_skinning.h"

#include <vector>

#include "gl/context.h"
#include "gl/program.h"
#include "render/runtime_lines.h"

namespace st {

struct GpuSkinning::Impl {
  gl::Program program;
  GLuint vao = 0, vertex_vbo = 0, pose_vbo = 0;
  GLuint influence_ssbo = 0, matrix_ssbo = 0, delta_ssbo = 0, weight_ssbo = 0;
  int matrix_slots = 0, weight_slots = 0;
  // recompute_normals: skin.vert writes scratch_vbo, skin_normals.vert reads it with the fans.
  gl::Program normals;
  GLuint scratch_vbo = 0, fan_offset_ssbo = 0, fan_ssbo = 0;
  std::vector<float> matrices, weights, readback;  // per-frame staging, reused
  ~Impl() {
    program = gl::Program();
    normals = gl::Program();
    for (GLuint b : {vertex_vbo, pose_vbo, influence_ssbo, matrix_ssbo, delta_ssbo, weight_ssbo,
                     scratch_vbo, fan_offset_ssbo, fan_ssbo})
      if (b) glDeleteBuffers(1, &b);
    if (vao) glDeleteVertexArrays(1, &vao);
  }
};

GpuSkinning::~GpuSkinning() = default;

namespace {

// A storage buffer of `bytes` (at least 16: GL refuses empty ones) holding `data`.
GLuint StorageBuffer(const void* data, std::size_t bytes, GLenum usage) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, b);
  std::vector<std::uint8_t> pad;
  if (bytes < 16) {
    pad.assign(16, 0);
    if (data) std::copy_n(static_cast<const std::uint8_t*>(data), bytes, pad.begin());
    data = pad.data();
    bytes = 16;
  }
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(bytes), data, usage);
  return b;
}

}  // namespace

Result<std::unique_ptr<GpuSkinning>> GpuSkinning::Create(const anim::SceneSkinning& s) {
  const std::size_t n = s.vertex_count();
  if (s.normals.size() != n || s.influence_first.size() != n + 1 || s.morph_first.size() != n ||
      s.morph_count.size() != n || s.morph_weight_first.size() != n ||
      s.influence_matrix.size() != s.influence_weight.size() ||
      s.morph_position.size() != s.morph_normal.size())
    return ProcessingError("GPU skinning: the skinning data's per-vertex arrays do not match");
  std::unique_ptr<GpuSkinning> r(new GpuSkinning);
  r->impl_ = std::make_unique<Impl>();
  r->vertex_count_ = n;
  Impl& m = *r->impl_;
  m.matrix_slots = s.matrix_slots;
  m.weight_slots = s.weight_slots;
  Result<gl::Program> p = gl::LinkEmbeddedFeedbackProgram("skin.vert", {"v_position", "v_normal"});
  if (!p.ok()) return p.status();
  m.program = std::move(*p);

  std::vector<float> vertex(n * 6);
  std::vector<std::uint32_t> pose(n * 5);
  for (std::size_t v = 0; v < n; ++v) {
    for (int c = 0; c < 3; ++c) {
      vertex[v * 6 + c] = s.positions[v][c];
      vertex[v * 6 + 3 + c] = s.normals[v][c];
    }
    pose[v * 5 + 0] = s.influence_first[v];
    pose[v * 5 + 1] = s.influence_first[v + 1] - s.influence_first[v];
    pose[v * 5 + 2] = s.morph_first[v];
    pose[v * 5 + 3] = s.morph_count[v];
    pose[v * 5 + 4] = s.morph_weight_first[v];
  }
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vertex_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vertex_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex.size() * sizeof(float)),
               vertex.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &m.pose_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.pose_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pose.size() * sizeof(std::uint32_t)),
               pose.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_INT, 5 * sizeof(std::uint32_t), nullptr);
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 1, GL_UNSIGNED_INT, 5 * sizeof(std::uint32_t),
                         reinterpret_cast<void*>(4 * sizeof(std::uint32_t)));
  glBindVertexArray(0);

  struct Influence {
    std::int32_t matrix;
    float weight;
  };
  std::vector<Influence> inf(s.influence_matrix.size());
  for (std::size_t i = 0; i < inf.size(); ++i) inf[i] = {s.influence_matrix[i], s.influence_weight[i]};
  m.influence_ssbo = StorageBuffer(inf.data(), inf.size() * sizeof(Influence), GL_STATIC_DRAW);
  std::vector<float> deltas(s.morph_position.size() * 8, 0.f);
  for (std::size_t i = 0; i < s.morph_position.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      deltas[i * 8 + c] = s.morph_position[i][c];
      deltas[i * 8 + 4 + c] = s.morph_normal[i][c];
    }
  m.delta_ssbo = StorageBuffer(deltas.data(), deltas.size() * sizeof(float), GL_STATIC_DRAW);
  m.matrix_ssbo = StorageBuffer(nullptr, static_cast<std::size_t>(m.matrix_slots) * 16 * sizeof(float), GL_DYNAMIC_DRAW);
  m.weight_ssbo = StorageBuffer(nullptr, static_cast<std::size_t>(m.weight_slots) * sizeof(float), GL_DYNAMIC_DRAW);
  if (s.recompute_normals) {
    Result<gl::Program> np =
        gl::LinkEmbeddedFeedbackProgram("skin_normals.vert", {"v_position", "v_normal"});
    if (!np.ok()) return np.status();
    m.normals = std::move(*np);
    const VertexFans fans = BuildVertexFans(s.triangles, n);
    m.fan_offset_ssbo = StorageBuffer(fans.offset.data(), fans.offset.size() * sizeof(std::uint32_t), GL_STATIC_DRAW);
    m.fan_ssbo = StorageBuffer(fans.pairs.data(), fans.pairs.size() * sizeof(std::uint32_t), GL_STATIC_DRAW);
    glGenBuffers(1, &m.scratch_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.scratch_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * 6 * sizeof(float)), nullptr, GL_DYNAMIC_COPY);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  if (Status st = gl::CheckGl("uploading the skinning data"); !st.ok()) return st;
  return r;
}

Result<Bounds> GpuSkinning::Run(const anim::SkinningPose& pose, const Eigen::Vector3d& origin,
                                GLuint out_vbo) {
  Impl& m = *impl_;
  if (pose.matrices.size() != static_cast<std::size_t>(m.matrix_slots) ||
      pose.morph_weights.size() != static_cast<std::size_t>(m.weight_slots))
    return InvalidInput("GPU skinning: the pose has " + std::to_string(pose.matrices.size()) +
                        " matrices and " + std::to_string(pose.morph_weights.size()) +
                        " morph weights, the skinning data " + std::to_string(m.matrix_slots) +
                        " and " + std::to_string(m.weight_slots));
  // T(−origin) · M in double, then float (column-major, as GLSL's mat4).
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = -origin;
  m.matrices.resize(pose.matrices.size() * 16);
  for (std::size_t j = 0; j < pose.matrices.size(); ++j) {
    const Eigen::Matrix4f f = (shift * pose.matrices[j]).cast<float>();
    std::copy_n(f.data(), 16, m.matrices.begin() + static_cast<std::ptrdiff_t>(j * 16));
  }
  m.weights.assign(pose.morph_weights.begin(), pose.morph_weights.end());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, m.matrix_ssbo);
  if (!m.matrices.empty())
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(m.matrices.size() * sizeof(float)),
                    m.matrices.data());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, m.weight_ssbo);
  if (!m.weights.empty())
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(m.weights.size() * sizeof(float)),
                    m.weights.data());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);

  m.program.Use();
  glBindVertexArray(m.vao);
  const GLuint ssbos[4] = {m.influence_ssbo, m.matrix_ssbo, m.delta_ssbo, m.weight_ssbo};
  for (GLuint i = 0; i < 4; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, ssbos[i]);
  const bool two_pass = m.normals.id() != 0;
  auto feedback_pass = [&](GLuint into) {
    glEnable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, into);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(vertex_count_));
    glEndTransformFeedback();
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  };
  feedback_pass(two_pass ? m.scratch_vbo : out_vbo);
  for (GLuint i = 0; i < 4; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, 0);
  if (two_pass) {  // area-weighted normals of the posed positions
    m.normals.Use();
    const GLuint in[3] = {m.scratch_vbo, m.fan_offset_ssbo, m.fan_ssbo};
    for (GLuint i = 0; i < 3; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, in[i]);
    feedback_pass(out_vbo);
    for (GLuint i = 0; i < 3; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, 0);
  }
  glBindVertexArray(0);

  // The bounds, from the posed positions as drawn.
  m.readback.resize(vertex_count_ * 6);
  glBindBuffer(GL_ARRAY_BUFFER, out_vbo);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.readback.size() * sizeof(float)),
                     m.readback.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (Status st = gl::CheckGl("posing on the GPU"); !st.ok()) return st;
  Bounds b;
  for (std::size_t v = 0; v < vertex_count_; ++v) {
    const Eigen::Vector3d p =
        Eigen::Vector3d(m.readback[v * 6], m.readback[v * 6 + 1], m.readback[v * 6 + 2]) + origin;
    if (v == 0) b.min = b.max = p;
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

}  // namespace st
