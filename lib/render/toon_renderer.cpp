#include "render/toon_renderer.h"

#include <cassert>

#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/program.h"

namespace st {

struct ToonRenderer::Impl {
  std::unique_ptr<gl::Context> context;
  gl::Program toon, lines;
  GLuint vao = 0, vbo = 0, offset_vbo = 0, ibo = 0;
  GLuint line_vao = 0, line_vbo = 0;
  GLsizei index_count = 0;
  std::size_t vertex_count = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int fb_width = 0, fb_height = 0;
  gl::Framebuffer fb;
  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    fb = gl::Framebuffer();
    toon = gl::Program();
    lines = gl::Program();
    GLuint bufs[] = {vbo, offset_vbo, ibo, line_vbo};
    for (GLuint b : bufs)
      if (b) glDeleteBuffers(1, &b);
    if (vao) glDeleteVertexArrays(1, &vao);
    if (line_vao) glDeleteVertexArrays(1, &line_vao);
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

Result<std::unique_ptr<ToonRenderer>> ToonRenderer::Create(const BakedAsset& asset) {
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
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(zeros.size() * sizeof(float)),
               zeros.data(), GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  glGenBuffers(1, &m.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(index.size() * sizeof(std::uint32_t)),
               index.data(), GL_STATIC_DRAW);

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

void AppendSegments(const BakedPolylines* p, const Eigen::Vector3d& origin, std::vector<float>& out) {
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
  }
  m.fb.Bind();
  glClearColor(0, 0, 0, 0);
  m.fb.Clear(0);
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
  const double aggr = use_offsets ? (o.aggressiveness >= 0 ? o.aggressiveness : f.aggressiveness) : 0.0;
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
  glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  if (Status s = gl::CheckGl("drawing the toon pass"); !s.ok()) return s;

  RenderedEye out;
  const std::size_t n = static_cast<std::size_t>(o.width) * o.height;
  std::vector<std::uint8_t> before;
  if (o.lines) before = m.fb.ReadRgba8(0);

  if (o.lines) {
    std::vector<float> seg;
    AppendSegments(f.strokes, m.origin, seg);
    AppendSegments(f.contours, m.origin, seg);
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

  const std::vector<std::uint8_t> rgba = m.fb.ReadRgba8(0);
  const std::vector<float> depth = m.fb.ReadFloat(1);
  if (Status s = gl::CheckGl("reading the render back"); !s.ok()) return s;
  out.image.width = o.width;
  out.image.height = o.height;
  out.image.channels = 3;
  out.image.pixels.resize(n * 3);
  out.depth.assign(n, 0.f);
  out.lines.assign(n, 0);
  out.object.assign(n, 0);
  const Eigen::Vector3d bg = o.background * 255.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool covered = rgba[4 * i + 3] != 0;  // alpha 1 where anything was drawn
    const bool obj = o.lines ? before[4 * i + 3] != 0 : covered;
    out.object[i] = obj ? 1 : 0;
    if (o.lines && covered &&
        (!obj || rgba[4 * i] != before[4 * i] || rgba[4 * i + 1] != before[4 * i + 1] ||
         rgba[4 * i + 2] != before[4 * i + 2]))
      out.lines[i] = 1;
    for (int c = 0; c < 3; ++c)
      out.image.pixels[3 * i + c] =
          covered ? rgba[4 * i + c] : static_cast<std::uint8_t>(std::lround(bg[c]));
    out.depth[i] = covered ? depth[i] : 0.f;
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
