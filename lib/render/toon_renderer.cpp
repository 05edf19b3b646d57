#include "render/toon_renderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/program.h"
#include "render/gpu_skinning.h"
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
  // GPU posing (gpu_skinning.h): the posed surface (posed_vbo, laid out as vbo) that the toon
  // and ridge vertex arrays read instead of vbo while a pose is set.
  Bounds rest_bounds;
  std::unique_ptr<GpuSkinning> skinning;
  GLuint posed_vbo = 0;

  // The steps of Create, in order.
  Status LinkPrograms();
  void UploadMesh(const BakedAsset& asset, const SurfaceAlbedo* albedo);
  void UploadRuntimeLines(const BakedAsset& asset);
  void CreateLineBuffer();

  // The steps of Render, in order (each one GL pass or buffer step; see Render).
  struct Matrices {
    Eigen::Matrix4f view, projection;  // the eye's, relative to `origin`
  };
  Status PrepareFramebuffers(const RenderOptions& o);
  const gl::Framebuffer& DrawTarget(const RenderOptions& o) const { return o.msaa > 1 ? ms : fb; }
  void ResolveSamples(const RenderOptions& o) {
    if (o.msaa > 1) ms.ResolveInto(fb);  // colour and depth drawn so far, into fb
  }
  void BeginFrame(const RenderOptions& o);
  Status DrawToonPass(const FrameState& f, const Matrices& mx, const Eigen::Vector3d& light,
                      const RenderOptions& o);
  void ReadColourBeforeLines(const RenderOptions& o);
  Status LinkRuntimeLinePrograms();
  Status ComputeViewDependentCurvature(const FrameState& f, const RenderOptions& o);
  Status DrawRuntimeLines(const FrameState& f, const Matrices& mx, const RenderOptions& o);
  Status DrawBakedLines(const FrameState& f, const Matrices& mx, const RenderOptions& o);
  Result<RenderedEye> ReadBack(const RenderOptions& o);

  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    skinning.reset();
    if (posed_vbo) glDeleteBuffers(1, &posed_vbo);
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

// Attributes 0 (position) and 1 (normal) of the bound vertex array from the bound `vbo`
// (6 floats per vertex).
void PositionNormalAttributes() {
  const GLsizei stride = 6 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
}

}  // namespace

// Create, step 1: the shared GL context and the toon and line programs.
Status ToonRenderer::Impl::LinkPrograms() {
  Result<std::unique_ptr<gl::Context>> ctx = gl::Context::Create();
  if (!ctx.ok()) return ctx.status();
  context = std::move(*ctx);
  Result<gl::Program> t = gl::LinkEmbeddedProgram("toon.vert", "toon.frag");
  if (!t.ok()) return t.status();
  toon = std::move(*t);
  Result<gl::Program> l = gl::LinkEmbeddedProgram("lines.vert", "lines.geom", "lines.frag");
  if (!l.ok()) return l.status();
  lines = std::move(*l);
  return Status::Ok();
}

// Create, step 2: positions (relative to the bounds center, as the G-buffer does) and
// normals, the per-frame offsets buffer (zeros), the albedo (uv + colour, textures, draw
// ranges by texture) and the indices.
void ToonRenderer::Impl::UploadMesh(const BakedAsset& asset, const SurfaceAlbedo* albedo) {
  rest_bounds = AssetBounds(asset);
  origin = rest_bounds.center();
  vertex_count = asset.positions.size();
  std::vector<float> vertex(vertex_count * 6);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d p = asset.positions[v].cast<double>() - origin;
    for (int c = 0; c < 3; ++c) {
      vertex[v * 6 + c] = static_cast<float>(p[c]);
      vertex[v * 6 + 3 + c] = asset.normals[v][c];
    }
  }
  std::vector<std::uint32_t> index(asset.triangles.size() * 3);
  for (std::size_t t = 0; t < asset.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) index[t * 3 + c] = asset.triangles[t][c];
  index_count = static_cast<GLsizei>(index.size());

  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex.size() * sizeof(float)),
               vertex.data(), GL_STATIC_DRAW);
  PositionNormalAttributes();
  // Offsets change per frame: their own buffer, re-uploaded in Render.
  glGenBuffers(1, &offset_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, offset_vbo);
  std::vector<float> zeros(vertex_count, 0.f);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(zeros.size() * sizeof(float)), zeros.data(),
               GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  has_albedo = albedo != nullptr && !albedo->empty() &&
               albedo->triangle_count() == asset.triangles.size();
  if (has_albedo) {
    std::vector<std::pair<std::int32_t, std::pair<GLsizei, GLsizei>>> by_texture;
    UploadAlbedo(asset, *albedo, &albedo_vbo, &textures, &index, &by_texture);
    for (const auto& [tex, range] : by_texture) ranges.push_back({tex, range.first, range.second});
  } else {
    ranges.push_back({-1, 0, index_count});
  }
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(index.size() * sizeof(std::uint32_t)), index.data(),
               GL_STATIC_DRAW);
}

// Create, step 3 (assets with the curvature attributes): the runtime-lines buffers — a
// second vertex array over the same positions and normals plus the curvature attributes and
// the per-vertex threshold, the fans of rtsc's Dt1q1, the transform-feedback buffers and the
// adjacency indices (runtime_lines.h).
void ToonRenderer::Impl::UploadRuntimeLines(const BakedAsset& asset) {
  const std::vector<float> zeros(vertex_count, 0.f);
  std::vector<float> curv(vertex_count * 9);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    float* c = &curv[v * 9];
    c[0] = asset.curvature[v].x();
    c[1] = asset.curvature[v].y();
    for (int i = 0; i < 3; ++i) c[2 + i] = asset.principal_dir[v][i];
    for (int i = 0; i < 4; ++i) c[5 + i] = asset.curvature_deriv[v][i];
  }
  const std::vector<std::uint32_t> adj = TrianglesAdjacencyIndices(asset.triangles);
  adj_count = static_cast<GLsizei>(adj.size());
  uniform_T = UniformRidgeT(asset);
  glGenVertexArrays(1, &ridge_vao);
  glBindVertexArray(ridge_vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  PositionNormalAttributes();
  glGenBuffers(1, &curv_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, curv_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(curv.size() * sizeof(float)), curv.data(),
               GL_STATIC_DRAW);
  const GLsizei cs = 9 * sizeof(float);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, cs, nullptr);
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, cs, reinterpret_cast<void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(5);
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, cs, reinterpret_cast<void*>(5 * sizeof(float)));
  glGenBuffers(1, &threshold_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, threshold_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_count * sizeof(float)),
               zeros.data(), GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(6);
  glVertexAttribPointer(6, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  // The fans of rtsc's finite-difference Dt1q1 (ridges_dq1.vert).
  const VertexFans fans = BuildVertexFans(asset.triangles, vertex_count);
  glGenBuffers(1, &fan_offset_ssbo);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, fan_offset_ssbo);
  glBufferData(GL_SHADER_STORAGE_BUFFER,
               static_cast<GLsizeiptr>(fans.offset.size() * sizeof(std::uint32_t)),
               fans.offset.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &fan_ssbo);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, fan_ssbo);
  glBufferData(GL_SHADER_STORAGE_BUFFER,
               static_cast<GLsizeiptr>(std::max<std::size_t>(fans.pairs.size(), 2) *
                                       sizeof(std::uint32_t)),
               fans.pairs.empty() ? nullptr : fans.pairs.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  glGenBuffers(1, &feedback_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, feedback_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_count * 10 * sizeof(float)),
               nullptr, GL_DYNAMIC_COPY);
  // Per-eye pass: the captured per-vertex values (with Dt1q1), drawn with the adjacency
  // indices.
  glGenVertexArrays(1, &pass_vao);
  glBindVertexArray(pass_vao);
  glGenBuffers(1, &feedback2_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, feedback2_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_count * 10 * sizeof(float)),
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
  glGenBuffers(1, &adj_ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, adj_ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(adj.size() * sizeof(std::uint32_t)), adj.data(),
               GL_STATIC_DRAW);
}

// Create, step 4: the stream buffer of the baked polylines.
void ToonRenderer::Impl::CreateLineBuffer() {
  glGenVertexArrays(1, &line_vao);
  glBindVertexArray(line_vao);
  glGenBuffers(1, &line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
}

Result<std::unique_ptr<ToonRenderer>> ToonRenderer::Create(const BakedAsset& asset,
                                                           const SurfaceAlbedo* albedo) {
  std::unique_ptr<ToonRenderer> r(new ToonRenderer);
  Impl& m = *r->impl_;
  if (Status s = m.LinkPrograms(); !s.ok()) return s;
  m.UploadMesh(asset, albedo);
  m.has_curvature = HasRuntimeCurvature(asset);
  if (m.has_curvature) m.UploadRuntimeLines(asset);
  m.CreateLineBuffer();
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

// Step 1: the single-sample framebuffer of the requested size (colour + linear depth), and
// its multisampled twin when `msaa` asks for one (presentation only).
Status ToonRenderer::Impl::PrepareFramebuffers(const RenderOptions& o) {
  if (fb_width != o.width || fb_height != o.height) {
    Result<gl::Framebuffer> created =
        gl::Framebuffer::Create(o.width, o.height, {gl::Target::kRgba8, gl::Target::kR32f});
    if (!created.ok()) return created.status();
    fb = std::move(*created);
    fb_width = o.width;
    fb_height = o.height;
    ms = gl::Framebuffer();
    ms_samples = 0;
  }
  if (o.msaa > 1 && ms_samples != o.msaa) {
    Result<gl::Framebuffer> created = gl::Framebuffer::CreateMultisample(
        o.width, o.height, {gl::Target::kRgba8, gl::Target::kR32f}, o.msaa);
    if (!created.ok()) return created.status();
    ms = std::move(*created);
    ms_samples = o.msaa;
  }
  return Status::Ok();
}

// Step 2: a transparent clear and the fixed state of every pass.
void ToonRenderer::Impl::BeginFrame(const RenderOptions& o) {
  DrawTarget(o).Bind();
  glClearColor(0, 0, 0, 0);
  DrawTarget(o).Clear(0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
}

// Step 3: the toon pass (shaders/toon.*): the frame's offsets (zeros when disabled or absent)
// × the aggressiveness, the light, threshold and tones; one draw per albedo texture range.
Status ToonRenderer::Impl::DrawToonPass(const FrameState& f, const Matrices& mx,
                                        const Eigen::Vector3d& light, const RenderOptions& o) {
  const bool use_offsets = o.offsets && f.shading_offset.size() == vertex_count;
  glBindBuffer(GL_ARRAY_BUFFER, offset_vbo);
  if (use_offsets) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertex_count * sizeof(float)),
                    f.shading_offset.data());
  } else {
    std::vector<float> zeros(vertex_count, 0.f);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertex_count * sizeof(float)),
                    zeros.data());
  }
  const double aggr =
      use_offsets ? (o.aggressiveness >= 0 ? o.aggressiveness : f.aggressiveness) : 0.0;
  const Eigen::Vector3f l = (light - origin).cast<float>();

  toon.Use();
  glUniformMatrix4fv(toon.Uniform("u_view"), 1, GL_FALSE, mx.view.data());
  glUniformMatrix4fv(toon.Uniform("u_projection"), 1, GL_FALSE, mx.projection.data());
  glUniform3f(toon.Uniform("u_light"), l.x(), l.y(), l.z());
  glUniform1f(toon.Uniform("u_threshold"), static_cast<float>(f.toon_threshold));
  glUniform1f(toon.Uniform("u_aggressiveness"), static_cast<float>(aggr));
  const Eigen::Vector3f br = f.bright_color.cast<float>(), dk = f.dark_color.cast<float>();
  glUniform3f(toon.Uniform("u_bright"), br.x(), br.y(), br.z());
  glUniform3f(toon.Uniform("u_dark"), dk.x(), dk.y(), dk.z());
  glBindVertexArray(vao);
  if (!has_albedo) {  // constant uv and colour: the two tones as they are
    glVertexAttrib2f(3, 0.f, 0.f);
    glVertexAttrib3f(4, 1.f, 1.f, 1.f);
  }
  glUniform1i(toon.Uniform("u_albedo_map"), 0);
  glActiveTexture(GL_TEXTURE0);
  for (const DrawRange& dr : ranges) {
    const bool textured = dr.texture >= 0;
    glUniform1i(toon.Uniform("u_has_albedo_map"), textured ? 1 : 0);
    glBindTexture(GL_TEXTURE_2D, textured ? textures[dr.texture] : 0);
    glDrawElements(GL_TRIANGLES, dr.count, GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(static_cast<std::size_t>(dr.first) * sizeof(std::uint32_t)));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  return gl::CheckGl("drawing the toon pass");
}

// Step 4 (with lines): the colour before any line, so that ReadBack can tell the object
// from the lines drawn over it. Readbacks go into buffers the renderer keeps (GL order, row
// 0 = bottom): fresh 4 MB vectors per read cost more in first-touch page faults than the
// readback itself (gl/framebuffer.h ReadRaw).
void ToonRenderer::Impl::ReadColourBeforeLines(const RenderOptions& o) {
  before_raw.resize(static_cast<std::size_t>(o.width) * o.height * 4);
  ResolveSamples(o);
  fb.ReadRaw(0, before_raw.data());
  DrawTarget(o).Bind();
}

// The runtime-lines programs (docs/rendering.md "Runtime apparent ridges"), linked on first use.
Status ToonRenderer::Impl::LinkRuntimeLinePrograms() {
  if (ridges.id()) return Status::Ok();
  Result<gl::Program> v = gl::LinkEmbeddedFeedbackProgram(
      "ridges.vert", {"v_position", "v_ndotv", "v_q1", "v_t1", "v_dq1", "v_threshold"});
  if (!v.ok()) return v.status();
  ridges_vertex = std::move(*v);
  Result<gl::Program> d = gl::LinkEmbeddedFeedbackProgram(
      "ridges_dq1.vert", {"v_position", "v_ndotv", "v_q1", "v_t1", "v_dq1", "v_threshold"});
  if (!d.ok()) return d.status();
  ridges_dq1 = std::move(*d);
  Result<gl::Program> p = gl::LinkEmbeddedProgram("ridges_pass.vert", "ridges.geom", "lines.frag");
  if (!p.ok()) return p.status();
  ridges = std::move(*p);
  return Status::Ok();
}

// Step 5a (runtime lines): the view-dependent curvature of every vertex for the frame's
// center eye and thresholds (interpolated like the offsets, or the uniform fallback), by
// transform feedback: ridges.vert into feedback_vbo, then rtsc's finite-difference Dt1q1
// from the neighbours' q1 (ridges_dq1.vert) into feedback2_vbo. Kept for the second eye of a
// stereo pair when the eye and thresholds did not change.
Status ToonRenderer::Impl::ComputeViewDependentCurvature(const FrameState& f,
                                                         const RenderOptions& o) {
  const Eigen::Vector3f ce = (f.camera.eye - origin).cast<float>();
  std::vector<float> T = f.ridge_threshold;
  if (T.size() != vertex_count)
    T.assign(vertex_count, static_cast<float>(uniform_T * (o.runtime_uniform_threshold / 0.1)));
  if (feedback_valid && ce == feedback_eye && T == feedback_threshold) return Status::Ok();
  glBindBuffer(GL_ARRAY_BUFFER, threshold_vbo);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertex_count * sizeof(float)),
                  T.data());
  ridges_vertex.Use();
  glUniform3f(ridges_vertex.Uniform("u_eye"), ce.x(), ce.y(), ce.z());
  glBindVertexArray(ridge_vao);
  glEnable(GL_RASTERIZER_DISCARD);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback_vbo);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(vertex_count));
  glEndTransformFeedback();
  ridges_dq1.Use();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, feedback_vbo);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, fan_offset_ssbo);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, fan_ssbo);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback2_vbo);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(vertex_count));
  glEndTransformFeedback();
  for (GLuint i = 0; i < 3; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, 0);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glDisable(GL_RASTERIZER_DISCARD);
  if (Status s = gl::CheckGl("computing the view-dependent curvature"); !s.ok()) return s;
  feedback_valid = true;
  feedback_eye = ce;
  feedback_threshold = std::move(T);
  return Status::Ok();
}

// Step 5b (runtime lines): ridges and contours of the computed curvature, drawn for this eye
// as thick lines with the depth bias (ridges_pass.vert + ridges.geom over the adjacency).
Status ToonRenderer::Impl::DrawRuntimeLines(const FrameState& f, const Matrices& mx,
                                            const RenderOptions& o) {
  const Eigen::Vector3f ce = (f.camera.eye - origin).cast<float>();
  ridges.Use();
  glUniformMatrix4fv(ridges.Uniform("u_view"), 1, GL_FALSE, mx.view.data());
  glUniformMatrix4fv(ridges.Uniform("u_projection"), 1, GL_FALSE, mx.projection.data());
  glUniform3f(ridges.Uniform("u_eye"), ce.x(), ce.y(), ce.z());
  glUniform2f(ridges.Uniform("u_viewport"), static_cast<float>(o.width),
              static_cast<float>(o.height));
  glUniform1f(ridges.Uniform("u_width"), static_cast<float>(o.line_width_px));
  glUniform1f(ridges.Uniform("u_depth_bias"), static_cast<float>(o.line_depth_bias));
  glUniform1i(ridges.Uniform("u_ridges"), 1);
  glUniform1i(ridges.Uniform("u_contours"), 1);
  const Eigen::Vector3f lc = o.line_color.cast<float>();
  glUniform3f(ridges.Uniform("u_color"), lc.x(), lc.y(), lc.z());
  glBindVertexArray(pass_vao);
  glDrawElements(GL_TRIANGLES_ADJACENCY, adj_count, GL_UNSIGNED_INT, nullptr);
  return gl::CheckGl("drawing the runtime lines");
}

// Step 6: the frame's baked polylines as thick lines (lines.*): strokes and contours unless
// the runtime drew them, and the borders always.
Status ToonRenderer::Impl::DrawBakedLines(const FrameState& f, const Matrices& mx,
                                          const RenderOptions& o) {
  std::vector<float> seg;
  if (!o.runtime_lines) {
    AppendSegments(f.strokes, origin, seg);
    AppendSegments(f.contours, origin, seg);
  }
  AppendSegments(f.borders, origin, seg);
  if (seg.empty()) return Status::Ok();
  glBindVertexArray(line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(seg.size() * sizeof(float)), seg.data(),
               GL_STREAM_DRAW);
  lines.Use();
  glUniformMatrix4fv(lines.Uniform("u_view"), 1, GL_FALSE, mx.view.data());
  glUniformMatrix4fv(lines.Uniform("u_projection"), 1, GL_FALSE, mx.projection.data());
  glUniform2f(lines.Uniform("u_viewport"), static_cast<float>(o.width),
              static_cast<float>(o.height));
  glUniform1f(lines.Uniform("u_width"), static_cast<float>(o.line_width_px));
  glUniform1f(lines.Uniform("u_depth_bias"), static_cast<float>(o.line_depth_bias));
  const Eigen::Vector3f lc = o.line_color.cast<float>();
  glUniform3f(lines.Uniform("u_color"), lc.x(), lc.y(), lc.z());
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(seg.size() / 3));
  return gl::CheckGl("drawing the lines");
}

// Step 7: colour and depth read back and flipped to row 0 = top; the object mask from the
// colour before the lines, the line mask where the lines changed it; the premultiplied
// colour composited over the background (without MSAA alpha is 0 or 255: either the colour
// or the background).
Result<RenderedEye> ToonRenderer::Impl::ReadBack(const RenderOptions& o) {
  const std::size_t n = static_cast<std::size_t>(o.width) * o.height;
  rgba_raw.resize(n * 4);
  depth_raw.resize(n);
  ResolveSamples(o);
  fb.ReadRaw(0, rgba_raw.data());
  fb.ReadRaw(1, depth_raw.data());
  if (Status s = gl::CheckGl("reading the render back"); !s.ok()) return s;
  const std::uint8_t* rgba_gl = rgba_raw.data();
  const std::uint8_t* before_gl = o.lines ? before_raw.data() : rgba_gl;
  const float* depth_gl = depth_raw.data();
  RenderedEye out;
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

// The steps above, in order: framebuffers, clear, toon pass, (lines: colour before lines,
// runtime ridges and contours or none, baked polylines), read back.
Result<RenderedEye> ToonRenderer::Render(const FrameState& f, const EyeView& eye,
                                         const Eigen::Vector3d& light, const RenderOptions& o) {
  Impl& m = *impl_;
  if (Status s = m.context->MakeCurrent(); !s.ok()) return s;
  if (Status s = m.PrepareFramebuffers(o); !s.ok()) return s;
  if (o.lines && o.runtime_lines && !m.has_curvature)
    return ProcessingError(
        "runtime lines need the baked curvature attributes (_CURVATURE, _PRINCIPAL_DIR, "
        "_CURVATURE_DERIV); this asset has none: bake it with curvature, or use the baked lines");
  m.BeginFrame(o);
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = m.origin;
  const Impl::Matrices mx{(eye.view * shift).cast<float>(), eye.projection.cast<float>()};
  if (Status s = m.DrawToonPass(f, mx, light, o); !s.ok()) return s;
  if (o.lines) {
    m.ReadColourBeforeLines(o);
    if (o.runtime_lines) {
      if (Status s = m.LinkRuntimeLinePrograms(); !s.ok()) return s;
      if (Status s = m.ComputeViewDependentCurvature(f, o); !s.ok()) return s;
      if (Status s = m.DrawRuntimeLines(f, mx, o); !s.ok()) return s;
    }
    if (Status s = m.DrawBakedLines(f, mx, o); !s.ok()) return s;
  }
  return m.ReadBack(o);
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

Status ToonRenderer::EnableGpuPose(const anim::SceneSkinning& skinning) {
  Impl& m = *impl_;
  if (skinning.vertex_count() != m.vertex_count)
    return InvalidInput("GPU posing: the scene has " + std::to_string(skinning.vertex_count()) +
                        " vertices, the baked asset " + std::to_string(m.vertex_count));
  if (Status s = m.context->MakeCurrent(); !s.ok()) return s;
  Result<std::unique_ptr<GpuSkinning>> g = GpuSkinning::Create(skinning);
  if (!g.ok()) return g.status();
  m.skinning = std::move(*g);
  if (!m.posed_vbo) glGenBuffers(1, &m.posed_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.posed_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * 6 * sizeof(float)),
               nullptr, GL_DYNAMIC_COPY);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return gl::CheckGl("allocating the posed vertex buffer");
}

Result<Bounds> ToonRenderer::SetPose(const anim::SkinningPose* pose) {
  Impl& m = *impl_;
  if (Status s = m.context->MakeCurrent(); !s.ok()) return s;
  Bounds bounds = m.rest_bounds;
  GLuint surface = m.vbo;
  if (pose) {
    if (!m.skinning) return ProcessingError("GPU posing: EnableGpuPose was not called");
    Result<Bounds> b = m.skinning->Run(*pose, m.origin, m.posed_vbo);
    if (!b.ok()) return b.status();
    bounds = *b;
    surface = m.posed_vbo;
  }
  // Positions and normals (locations 0, 1) of the toon and ridge vertex arrays.
  const GLsizei stride = 6 * sizeof(float);
  for (GLuint vao : {m.vao, m.ridge_vao}) {
    if (!vao) continue;
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, surface);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(3 * sizeof(float)));
  }
  glBindVertexArray(0);
  m.feedback_valid = false;  // the runtime ridges' per-vertex pass read the old surface
  if (Status s = gl::CheckGl("setting the pose"); !s.ok()) return s;
  return bounds;
}

}  // namespace st
