#include "render/toon_renderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/program.h"
#include "render/runtime_lines.h"

namespace st {

struct ToonRenderer::Impl {
  std::unique_ptr<gl::Context> context;
  gl::Program toon, lines;
  GLuint vao = 0, vbo = 0, offset_vbo = 0, ibo = 0;
  // Albedo (surface_albedo.h): uv + colour per vertex, one GL texture per albedo texture, and
  // the toon pass's index ranges by texture (−1: untextured), in triangle order otherwise.
  GLuint albedo_vbo = 0;
  bool has_albedo = false;
  std::vector<GLuint> textures;
  struct DrawRange {
    std::int32_t texture;
    GLsizei first, count;  // in indices
  };
  std::vector<DrawRange> ranges;
  GLuint line_vao = 0, line_vbo = 0;
  GLsizei index_count = 0;
  std::size_t vertex_count = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int fb_width = 0, fb_height = 0;
  gl::Framebuffer fb;
  // Multisampled twin of fb (presentation only), resolved into fb before reading.
  int ms_samples = 0;
  gl::Framebuffer ms;
  std::vector<std::uint8_t> rgba_raw, before_raw;  // readback buffers, reused
  std::vector<float> depth_raw;
  // Runtime lines: curvature attributes (k1 k2 | d1 | C, 9 floats per vertex), the frame's
  // ridge threshold, the adjacency index buffer; the program is linked on first use.
  // ridges.vert runs once per frame over the vertices into feedback_vbo (transform
  // feedback, 10 floats per vertex), ridges_dq1.vert adds rtsc's finite-difference Dt1q1
  // from it and the vertex fans (fan_*_ssbo) into feedback2_vbo; ridges_pass.vert +
  // ridges.geom draw that for each eye.
  bool has_curvature = false;
  gl::Program ridges_vertex, ridges_dq1, ridges;
  GLuint fan_offset_ssbo = 0, fan_ssbo = 0, feedback2_vbo = 0;
  GLuint ridge_vao = 0, curv_vbo = 0, threshold_vbo = 0, adj_ibo = 0;
  GLuint pass_vao = 0, feedback_vbo = 0;
  // What feedback_vbo was computed for (the center eye and the thresholds), to reuse it
  // for the second eye of a stereo pair.
  bool feedback_valid = false;
  Eigen::Vector3f feedback_eye = Eigen::Vector3f::Zero();
  std::vector<float> feedback_threshold;
  GLsizei adj_count = 0;
  double uniform_T = 0;
  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    fb = gl::Framebuffer();
    ms = gl::Framebuffer();
    toon = gl::Program();
    lines = gl::Program();
    ridges = gl::Program();
    ridges_dq1 = gl::Program();
    ridges_vertex = gl::Program();
    GLuint bufs[] = {vbo,          offset_vbo,      ibo,      line_vbo,     curv_vbo,
                     threshold_vbo, adj_ibo,        feedback_vbo, fan_offset_ssbo, fan_ssbo,
                     feedback2_vbo, albedo_vbo};
    if (!textures.empty()) glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    for (GLuint b : bufs)
      if (b) glDeleteBuffers(1, &b);
    if (vao) glDeleteVertexArrays(1, &vao);
    if (line_vao) glDeleteVertexArrays(1, &line_vao);
    if (ridge_vao) glDeleteVertexArrays(1, &ridge_vao);
    if (pass_vao) glDeleteVertexArrays(1, &pass_vao);
  }
};

ToonRenderer::ToonRenderer() : impl_(std::make_unique<Impl>()) {}
ToonRenderer::~ToonRenderer() = default;

Bounds AssetBounds(const BakedAsset& asset) {
  Bounds b;
  if (asset.positions.empty()) return b;
  b.min = b.max = asset.positions[0].cast<double>();
  for (const auto& p : asset.positions) {
    b.min = b.min.cwiseMin(p.cast<double>());
    b.max = b.max.cwiseMax(p.cast<double>());
  }
  return b;
}

StereoRig FrameRig(const FrameState& f, const Bounds& bounds, double ipd, double conv) {
  Keyframe kf;
  kf.eye = f.camera.eye;
  kf.target = f.camera.target;
  kf.up = f.camera.up;
  kf.fov_y_deg = f.camera.fov_y_deg;
  StereoRig rig;
  rig.center = MakeCamera(kf, bounds);
  rig.ipd = ipd > 0 ? ipd : f.ipd;
  rig.convergence = conv > 0 ? conv : f.convergence;
  return rig;
}

namespace {

GLint GlWrap(TextureWrap w) { return static_cast<GLint>(w); }  // the glTF values are GL's

// Uploads the albedo (per-vertex uv and colour at locations 3 and 4 of the bound vertex
// array, the textures) and orders the indices by texture into draw ranges.
void UploadAlbedo(const BakedAsset& asset, const SurfaceAlbedo& a,
                  GLuint* vbo, std::vector<GLuint>* textures,
                  std::vector<std::uint32_t>* index,
                  std::vector<std::pair<std::int32_t, std::pair<GLsizei, GLsizei>>>* ranges) {
  const std::size_t nv = asset.positions.size();
  std::vector<float> data(nv * 5, 0.f);
  for (std::size_t v = 0; v < nv; ++v) data[v * 5 + 2] = data[v * 5 + 3] = data[v * 5 + 4] = 1.f;
  for (std::size_t t = 0; t < asset.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      float* d = &data[asset.triangles[t][c] * 5];
      if (!a.uv.empty()) d[0] = a.uv[3 * t + c].x(), d[1] = a.uv[3 * t + c].y();
      for (int k = 0; k < 3; ++k) d[2 + k] = a.colour[3 * t + c][k];
    }
  glGenBuffers(1, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float),
                        reinterpret_cast<void*>(2 * sizeof(float)));
  textures->assign(a.textures.size(), 0);
  if (!a.textures.empty()) glGenTextures(static_cast<GLsizei>(textures->size()), textures->data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (std::size_t i = 0; i < a.textures.size(); ++i) {
    const AlbedoTexture& tex = a.textures[i];
    glBindTexture(GL_TEXTURE_2D, (*textures)[i]);
    // Row 0 of the image (its top, v = 0 in glTF) at GL's t = 0: uv is used unflipped.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tex.rgba.width, tex.rgba.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, tex.rgba.pixels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GlWrap(tex.wrap_s));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GlWrap(tex.wrap_t));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  // Triangles grouped by texture (stable: one texture keeps the triangle order).
  std::vector<std::uint32_t> order(asset.triangles.size());
  for (std::uint32_t t = 0; t < order.size(); ++t) order[t] = t;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return a.texture[x] < a.texture[y]; });
  index->clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::int32_t tex = a.texture[order[k]];
    if (ranges->empty() || ranges->back().first != tex)
      ranges->push_back({tex, {static_cast<GLsizei>(index->size()), 0}});
    for (int c = 0; c < 3; ++c) index->push_back(asset.triangles[order[k]][c]);
    ranges->back().second.second += 3;
  }
}

}  // namespace

Result<std::unique_ptr<ToonRenderer>> ToonRenderer::Create(const BakedAsset& asset,
                                                           const SurfaceAlbedo* albedo) {
  std::unique_ptr<ToonRenderer> r(new ToonRenderer);
  Impl& m = *r->impl_;
  Result<std::unique_ptr<gl::Context>> ctx = gl::Context::Create();
  if (!ctx.ok()) return ctx.status();
  m.context = std::move(*ctx);
  Result<gl::Program> toon = gl::LinkEmbeddedProgram("toon.vert", "toon.frag");
  if (!toon.ok()) return toon.status();
  m.toon = std::move(*toon);
  Result<gl::Program> lines = gl::LinkEmbeddedProgram("lines.vert", "lines.geom", "lines.frag");
  if (!lines.ok()) return lines.status();
  m.lines = std::move(*lines);

  // Float data relative to the bounds center, as the G-buffer does.
  m.origin = AssetBounds(asset).center();
  m.vertex_count = asset.positions.size();
  std::vector<float> vertex(m.vertex_count * 6);
  for (std::size_t v = 0; v < m.vertex_count; ++v) {
    const Eigen::Vector3d p = asset.positions[v].cast<double>() - m.origin;
    for (int c = 0; c < 3; ++c) {
      vertex[v * 6 + c] = static_cast<float>(p[c]);
      vertex[v * 6 + 3 + c] = asset.normals[v][c];
    }
  }
  std::vector<std::uint32_t> index(asset.triangles.size() * 3);
  for (std::size_t t = 0; t < asset.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) index[t * 3 + c] = asset.triangles[t][c];
  m.index_count = static_cast<GLsizei>(index.size());

  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex.size() * sizeof(float)),
               vertex.data(), GL_STATIC_DRAW);
  const GLsizei stride = 6 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(3 * sizeof(float)));
  // Offsets change per frame: their own buffer, re-uploaded in Render.
  glGenBuffers(1, &m.offset_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.offset_vbo);
  std::vector<float> zeros(m.vertex_count, 0.f);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(zeros.size() * sizeof(float)), zeros.data(),
               GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  m.has_albedo = albedo != nullptr && !albedo->empty() &&
                 albedo->triangle_count() == asset.triangles.size();
  if (m.has_albedo) {
    std::vector<std::pair<std::int32_t, std::pair<GLsizei, GLsizei>>> ranges;
    UploadAlbedo(asset, *albedo, &m.albedo_vbo, &m.textures, &index, &ranges);
    for (const auto& [tex, range] : ranges) m.ranges.push_back({tex, range.first, range.second});
  } else {
    m.ranges.push_back({-1, 0, m.index_count});
  }
  glGenBuffers(1, &m.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(index.size() * sizeof(std::uint32_t)), index.data(),
               GL_STATIC_DRAW);

  // Runtime lines: a second vertex array over the same positions and normals plus the
  // curvature attributes, drawn with the adjacency indices (runtime_lines.h).
  m.has_curvature = HasRuntimeCurvature(asset);
  if (m.has_curvature) {
    std::vector<float> curv(m.vertex_count * 9);
    for (std::size_t v = 0; v < m.vertex_count; ++v) {
      float* c = &curv[v * 9];
      c[0] = asset.curvature[v].x();
      c[1] = asset.curvature[v].y();
      for (int i = 0; i < 3; ++i) c[2 + i] = asset.principal_dir[v][i];
      for (int i = 0; i < 4; ++i) c[5 + i] = asset.curvature_deriv[v][i];
    }
    const std::vector<std::uint32_t> adj = TrianglesAdjacencyIndices(asset.triangles);
    m.adj_count = static_cast<GLsizei>(adj.size());
    m.uniform_T = UniformRidgeT(asset);
    glGenVertexArrays(1, &m.ridge_vao);
    glBindVertexArray(m.ridge_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glGenBuffers(1, &m.curv_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.curv_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(curv.size() * sizeof(float)), curv.data(),
                 GL_STATIC_DRAW);
    const GLsizei cs = 9 * sizeof(float);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, cs, nullptr);
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, cs, reinterpret_cast<void*>(2 * sizeof(float)));
    glEnableVertexAttribArray(5);
    glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, cs, reinterpret_cast<void*>(5 * sizeof(float)));
    glGenBuffers(1, &m.threshold_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.threshold_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
                 zeros.data(), GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(6);
    glVertexAttribPointer(6, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
    // The fans of rtsc's finite-difference Dt1q1 (ridges_dq1.vert).
    const VertexFans fans = BuildVertexFans(asset.triangles, m.vertex_count);
    glGenBuffers(1, &m.fan_offset_ssbo);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, m.fan_offset_ssbo);
    glBufferData(GL_SHADER_STORAGE_BUFFER,
                 static_cast<GLsizeiptr>(fans.offset.size() * sizeof(std::uint32_t)),
                 fans.offset.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &m.fan_ssbo);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, m.fan_ssbo);
    glBufferData(GL_SHADER_STORAGE_BUFFER,
                 static_cast<GLsizeiptr>(std::max<std::size_t>(fans.pairs.size(), 2) *
                                         sizeof(std::uint32_t)),
                 fans.pairs.empty() ? nullptr : fans.pairs.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    glGenBuffers(1, &m.feedback_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.feedback_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * 10 * sizeof(float)),
                 nullptr, GL_DYNAMIC_COPY);
    // Per-eye pass: the captured per-vertex values (with Dt1q1), drawn with the adjacency
    // indices.
    glGenVertexArrays(1, &m.pass_vao);
    glBindVertexArray(m.pass_vao);
    glGenBuffers(1, &m.feedback2_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.feedback2_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * 10 * sizeof(float)),
                 nullptr, GL_DYNAMIC_COPY);
    const GLsizei fs = 10 * sizeof(float);
    const int sizes[6] = {3, 1, 1, 3, 1, 1};  // position, ndotv, q1, t1, Dt1q1, T
    int offset = 0;
    for (int i = 0; i < 6; ++i) {
      glEnableVertexAttribArray(i);
      glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, fs,
                            reinterpret_cast<void*>(offset * sizeof(float)));
      offset += sizes[i];
    }
    glGenBuffers(1, &m.adj_ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.adj_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(adj.size() * sizeof(std::uint32_t)), adj.data(),
                 GL_STATIC_DRAW);
  }

  glGenVertexArrays(1, &m.line_vao);
  glBindVertexArray(m.line_vao);
  glGenBuffers(1, &m.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  if (Status s = gl::CheckGl("uploading the baked mesh"); !s.ok()) return s;
  return r;
}

namespace {

void AppendSegments(const BakedPolylines* p, const Eigen::Vector3d& origin,
                    std::vector<float>& out) {
  if (!p) return;
  for (std::size_t i = 0; i + 1 < p->offsets.size(); ++i) {
    for (std::uint32_t k = p->offsets[i]; k + 1 < p->offsets[i + 1]; ++k) {
      for (std::uint32_t e : {k, k + 1}) {
        const Eigen::Vector3d q = p->points[e].cast<double>() - origin;
        out.push_back(static_cast<float>(q.x()));
        out.push_back(static_cast<float>(q.y()));
        out.push_back(static_cast<float>(q.z()));
      }
    }
  }
}

}  // namespace

Result<RenderedEye> ToonRenderer::Render(const FrameState& f, const EyeView& eye,
                                         const Eigen::Vector3d& light, const RenderOptions& o) {
  Impl& m = *impl_;
  if (Status s = m.context->MakeCurrent(); !s.ok()) return s;
  if (m.fb_width != o.width || m.fb_height != o.height) {
    Result<gl::Framebuffer> fb =
        gl::Framebuffer::Create(o.width, o.height, {gl::Target::kRgba8, gl::Target::kR32f});
    if (!fb.ok()) return fb.status();
    m.fb = std::move(*fb);
    m.fb_width = o.width;
    m.fb_height = o.height;
    m.ms = gl::Framebuffer();
    m.ms_samples = 0;
  }
  const bool msaa = o.msaa > 1;
  if (msaa && m.ms_samples != o.msaa) {
    Result<gl::Framebuffer> ms = gl::Framebuffer::CreateMultisample(
        o.width, o.height, {gl::Target::kRgba8, gl::Target::kR32f}, o.msaa);
    if (!ms.ok()) return ms.status();
    m.ms = std::move(*ms);
    m.ms_samples = o.msaa;
  }
  const gl::Framebuffer& draw = msaa ? m.ms : m.fb;
  // Colour and depth of what was drawn so far, read from the single-sample framebuffer.
  auto resolve = [&]() {
    if (msaa) m.ms.ResolveInto(m.fb);
  };
  if (o.lines && o.runtime_lines && !m.has_curvature)
    return ProcessingError(
        "runtime lines need the baked curvature attributes (_CURVATURE, _PRINCIPAL_DIR, "
        "_CURVATURE_DERIV); this asset has none: bake it with curvature, or use the baked lines");
  draw.Bind();
  glClearColor(0, 0, 0, 0);
  draw.Clear(0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = m.origin;
  const Eigen::Matrix4f view = (eye.view * shift).cast<float>();
  const Eigen::Matrix4f proj = eye.projection.cast<float>();

  // Offsets for this frame (zeros when disabled or absent).
  const bool use_offsets = o.offsets && f.shading_offset.size() == m.vertex_count;
  glBindBuffer(GL_ARRAY_BUFFER, m.offset_vbo);
  if (use_offsets) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
                    f.shading_offset.data());
  } else {
    std::vector<float> zeros(m.vertex_count, 0.f);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
                    zeros.data());
  }
  const double aggr =
      use_offsets ? (o.aggressiveness >= 0 ? o.aggressiveness : f.aggressiveness) : 0.0;
  const Eigen::Vector3f l = (light - m.origin).cast<float>();

  m.toon.Use();
  glUniformMatrix4fv(m.toon.Uniform("u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(m.toon.Uniform("u_projection"), 1, GL_FALSE, proj.data());
  glUniform3f(m.toon.Uniform("u_light"), l.x(), l.y(), l.z());
  glUniform1f(m.toon.Uniform("u_threshold"), static_cast<float>(f.toon_threshold));
  glUniform1f(m.toon.Uniform("u_aggressiveness"), static_cast<float>(aggr));
  const Eigen::Vector3f br = f.bright_color.cast<float>(), dk = f.dark_color.cast<float>();
  glUniform3f(m.toon.Uniform("u_bright"), br.x(), br.y(), br.z());
  glUniform3f(m.toon.Uniform("u_dark"), dk.x(), dk.y(), dk.z());
  glBindVertexArray(m.vao);
  if (!m.has_albedo) {  // constant uv and colour: the two tones as they are
    glVertexAttrib2f(3, 0.f, 0.f);
    glVertexAttrib3f(4, 1.f, 1.f, 1.f);
  }
  glUniform1i(m.toon.Uniform("u_albedo_map"), 0);
  glActiveTexture(GL_TEXTURE0);
  for (const Impl::DrawRange& dr : m.ranges) {
    const bool textured = dr.texture >= 0;
    glUniform1i(m.toon.Uniform("u_has_albedo_map"), textured ? 1 : 0);
    glBindTexture(GL_TEXTURE_2D, textured ? m.textures[dr.texture] : 0);
    glDrawElements(GL_TRIANGLES, dr.count, GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(static_cast<std::size_t>(dr.first) * sizeof(std::uint32_t)));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  if (Status s = gl::CheckGl("drawing the toon pass"); !s.ok()) return s;

  RenderedEye out;
  const std::size_t n = static_cast<std::size_t>(o.width) * o.height;
  // Readbacks go into buffers the renderer keeps (GL order, row 0 = bottom): fresh 4 MB
  // vectors per read cost more in first-touch page faults than the readback itself
  // (gl/framebuffer.h ReadRaw).
  m.rgba_raw.resize(n * 4);
  m.depth_raw.resize(n);
  if (o.lines) {
    m.before_raw.resize(n * 4);
    resolve();
    m.fb.ReadRaw(0, m.before_raw.data());
    draw.Bind();
  }

  if (o.lines && o.runtime_lines) {
    // Runtime ridges and contours for this frame's center eye (docs/rendering.md).
    if (!m.ridges.id()) {
      Result<gl::Program> v = gl::LinkEmbeddedFeedbackProgram(
          "ridges.vert", {"v_position", "v_ndotv", "v_q1", "v_t1", "v_dq1", "v_threshold"});
      if (!v.ok()) return v.status();
      m.ridges_vertex = std::move(*v);
      Result<gl::Program> d = gl::LinkEmbeddedFeedbackProgram(
          "ridges_dq1.vert", {"v_position", "v_ndotv", "v_q1", "v_t1", "v_dq1", "v_threshold"});
      if (!d.ok()) return d.status();
      m.ridges_dq1 = std::move(*d);
      Result<gl::Program> p =
          gl::LinkEmbeddedProgram("ridges_pass.vert", "ridges.geom", "lines.frag");
      if (!p.ok()) return p.status();
      m.ridges = std::move(*p);
    }
    const Eigen::Vector3f ce = (f.camera.eye - m.origin).cast<float>();
    // The frame's thresholds (interpolated like the offsets), or the uniform fallback.
    std::vector<float> T = f.ridge_threshold;
    if (T.size() != m.vertex_count)
      T.assign(m.vertex_count,
               static_cast<float>(m.uniform_T * (o.runtime_uniform_threshold / 0.1)));
    if (!m.feedback_valid || ce != m.feedback_eye || T != m.feedback_threshold) {
      glBindBuffer(GL_ARRAY_BUFFER, m.threshold_vbo);
      glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.vertex_count * sizeof(float)),
                      T.data());
      m.ridges_vertex.Use();
      glUniform3f(m.ridges_vertex.Uniform("u_eye"), ce.x(), ce.y(), ce.z());
      glBindVertexArray(m.ridge_vao);
      glEnable(GL_RASTERIZER_DISCARD);
      glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, m.feedback_vbo);
      glBeginTransformFeedback(GL_POINTS);
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(m.vertex_count));
      glEndTransformFeedback();
      // Second pass: Dt1q1 from the neighbours' q1 (rtsc's finite difference).
      m.ridges_dq1.Use();
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m.feedback_vbo);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m.fan_offset_ssbo);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m.fan_ssbo);
      glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, m.feedback2_vbo);
      glBeginTransformFeedback(GL_POINTS);
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(m.vertex_count));
      glEndTransformFeedback();
      for (GLuint i = 0; i < 3; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, 0);
      glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
      glDisable(GL_RASTERIZER_DISCARD);
      if (Status s = gl::CheckGl("computing the view-dependent curvature"); !s.ok()) return s;
      m.feedback_valid = true;
      m.feedback_eye = ce;
      m.feedback_threshold = std::move(T);
    }
    m.ridges.Use();
    glUniformMatrix4fv(m.ridges.Uniform("u_view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(m.ridges.Uniform("u_projection"), 1, GL_FALSE, proj.data());
    glUniform3f(m.ridges.Uniform("u_eye"), ce.x(), ce.y(), ce.z());
    glUniform2f(m.ridges.Uniform("u_viewport"), static_cast<float>(o.width),
                static_cast<float>(o.height));
    glUniform1f(m.ridges.Uniform("u_width"), static_cast<float>(o.line_width_px));
    glUniform1f(m.ridges.Uniform("u_depth_bias"), static_cast<float>(o.line_depth_bias));
    glUniform1i(m.ridges.Uniform("u_ridges"), 1);
    glUniform1i(m.ridges.Uniform("u_contours"), 1);
    const Eigen::Vector3f lc = o.line_color.cast<float>();
    glUniform3f(m.ridges.Uniform("u_color"), lc.x(), lc.y(), lc.z());
    glBindVertexArray(m.pass_vao);
    glDrawElements(GL_TRIANGLES_ADJACENCY, m.adj_count, GL_UNSIGNED_INT, nullptr);
    if (Status s = gl::CheckGl("drawing the runtime lines"); !s.ok()) return s;
  }

  if (o.lines) {
    std::vector<float> seg;
    if (!o.runtime_lines) {
      AppendSegments(f.strokes, m.origin, seg);
      AppendSegments(f.contours, m.origin, seg);
    }
    AppendSegments(f.borders, m.origin, seg);
    if (!seg.empty()) {
      glBindVertexArray(m.line_vao);
      glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(seg.size() * sizeof(float)), seg.data(),
                   GL_STREAM_DRAW);
      m.lines.Use();
      glUniformMatrix4fv(m.lines.Uniform("u_view"), 1, GL_FALSE, view.data());
      glUniformMatrix4fv(m.lines.Uniform("u_projection"), 1, GL_FALSE, proj.data());
      glUniform2f(m.lines.Uniform("u_viewport"), static_cast<float>(o.width),
                  static_cast<float>(o.height));
      glUniform1f(m.lines.Uniform("u_width"), static_cast<float>(o.line_width_px));
      glUniform1f(m.lines.Uniform("u_depth_bias"), static_cast<float>(o.line_depth_bias));
      const Eigen::Vector3f lc = o.line_color.cast<float>();
      glUniform3f(m.lines.Uniform("u_color"), lc.x(), lc.y(), lc.z());
      glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(seg.size() / 3));
      if (Status s = gl::CheckGl("drawing the lines"); !s.ok()) return s;
    }
  }

  resolve();
  m.fb.ReadRaw(0, m.rgba_raw.data());
  m.fb.ReadRaw(1, m.depth_raw.data());
  if (Status s = gl::CheckGl("reading the render back"); !s.ok()) return s;
  const std::uint8_t* rgba_gl = m.rgba_raw.data();
  const std::uint8_t* before_gl = o.lines ? m.before_raw.data() : rgba_gl;
  const float* depth_gl = m.depth_raw.data();
  out.image.width = o.width;
  out.image.height = o.height;
  out.image.channels = 3;
  out.image.pixels.resize(n * 3);
  out.depth.assign(n, 0.f);
  out.lines.assign(n, 0);
  out.object.assign(n, 0);
  const Eigen::Vector3d bg = o.background * 255.0;
  const std::size_t w = static_cast<std::size_t>(o.width);
  for (std::size_t i = 0; i < n; ++i) {
    // Output row y (0 = top) is GL row height − 1 − y.
    const std::size_t gi = (static_cast<std::size_t>(o.height) - 1 - i / w) * w + i % w;
    const std::uint8_t* rgba = rgba_gl + 4 * gi;
    const std::uint8_t* before = before_gl + 4 * gi;
    const int alpha = rgba[3];  // 255 where anything was drawn (partial with MSAA)
    const bool covered = alpha != 0;
    const bool obj = o.lines ? before[3] != 0 : covered;
    out.object[i] = obj ? 1 : 0;
    if (o.lines && covered &&
        (!obj || rgba[0] != before[0] || rgba[1] != before[1] || rgba[2] != before[2]))
      out.lines[i] = 1;
    // The framebuffer holds premultiplied colour over a transparent clear: composite over
    // the background. Without MSAA alpha is 0 or 255, i.e. either the colour or background.
    for (int c = 0; c < 3; ++c)
      out.image.pixels[3 * i + c] =
          alpha == 255 ? rgba[c]
          : alpha == 0 ? static_cast<std::uint8_t>(std::lround(bg[c]))
                       : static_cast<std::uint8_t>(std::min<long>(
                             255, rgba[c] + std::lround(bg[c] * (255 - alpha) / 255.0)));
    out.depth[i] = covered ? depth_gl[gi] : 0.f;
  }
  return out;
}

Image8 ComposeAnaglyph(const Image8& left, const Image8& right) {
  assert(left.width == right.width && left.height == right.height);
  assert(left.channels == 3 && right.channels == 3);
  Image8 out = right;
  const std::size_t n = static_cast<std::size_t>(left.width) * left.height;
  for (std::size_t i = 0; i < n; ++i) out.pixels[3 * i] = left.pixels[3 * i];
  return out;
}

Image8 ComposeSideBySide(const Image8& left, const Image8& right) {
  assert(left.height == right.height && left.channels == right.channels);
  Image8 out;
  out.width = left.width + right.width;
  out.height = left.height;
  out.channels = left.channels;
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height * out.channels);
  for (int y = 0; y < out.height; ++y) {
    std::copy_n(&left.pixels[static_cast<std::size_t>(y) * left.width * left.channels],
                left.width * left.channels,
                &out.pixels[static_cast<std::size_t>(y) * out.width * out.channels]);
    std::copy_n(&right.pixels[static_cast<std::size_t>(y) * right.width * right.channels],
                right.width * right.channels,
                &out.pixels[(static_cast<std::size_t>(y) * out.width + left.width) * out.channels]);
  }
  return out;
}

}  // namespace st
