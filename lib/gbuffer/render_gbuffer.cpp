#include "gbuffer/render_gbuffer.h"

#include <pthread.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cassert>
#include <mutex>

#include "core/large_blocks_on_huge_pages.h"
#include "core/release_mapped_code.h"
#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/program.h"

namespace st {

struct GBufferRenderer::Impl {
  gl::Context* context = nullptr;        // the process's shared context (gl/context.h)
  const gl::Program* program = nullptr;  // compiled once per process
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int fb_width = 0, fb_height = 0;
  gl::Framebuffer fb;
  // Readback buffers, kept across renders (fresh 16 MB buffers cost page faults each time).
  // One read-back buffer, 4 floats per pixel, reused for each attachment in turn (the
  // triangle ids are read straight into the G-buffer): 16 B per pixel instead of 44.
  std::vector<float> staging;

  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    fb = gl::Framebuffer();
    if (ibo) glDeleteBuffers(1, &ibo);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
  }
};

namespace {

// Set once a renderer was made (the shared context and the G-buffer program exist): what
// WarmUpGBufferRenderer would do is done, or done on a thread that holds the context.
std::atomic<bool> g_warmed_up{false};

// Triangles per draw call. llvmpipe bins a draw's triangles into a "scene" of at most ~36 MB
// and keeps a finished scene's memory, and references to the framebuffer it drew into, until
// it reuses that scene. A draw that overflows one scene makes llvmpipe start a second one
// while the first is still rasterized, and that second scene is then never reused: after the
// view stage ≈ 36 MB of bins and the deleted framebuffer's ≈ 46 MB of textures (1024²) stayed
// allocated for the rest of the process. Chunks that fit in one scene, each finished before
// the next is binned, keep llvmpipe on a single scene, which gl::ReleaseDriverScenes can
// empty (peak memory, issue 20). Same pixels: the triangles are drawn in the same order, each
// rasterized the same way. Measured (Spot ×2, 369k triangles, 1024², LP_NUM_THREADS=2): chunks
// of 2^17 still overflowed (a G-buffer triangle's bins with its five varyings are > 275 B, not
// the ~100 B first assumed; peak RSS 426 MB), 2^16 does not (376 MB; 2^15: 367 MB), at the
// same render CPU time (bench_gbuffer BM_Render, load 11: 71.8/76.4 vs 70.8/74.7 ms; 2^15 cost
// ≈ +10 ms per render).
constexpr GLsizei kChunkTriangles = 1 << 16;

// Draws triangles [0, triangles) of the bound vertex array, chunk by chunk; the fragment
// shader adds `first_uniform` (the chunk's first triangle) to gl_PrimitiveID.
void DrawInChunks(GLint first_uniform, GLsizei triangles) {
  for (GLsizei first = 0; first < triangles; first += kChunkTriangles) {
    const GLsizei count = std::min(kChunkTriangles, triangles - first);
    glUniform1i(first_uniform, first);
    glDrawElements(GL_TRIANGLES, 3 * count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(std::size_t(first) * 3 * sizeof(std::uint32_t)));
    if (first + count < triangles) glFinish();
  }
}

}  // namespace

GBufferRenderer::GBufferRenderer() : impl_(std::make_unique<Impl>()) {}
GBufferRenderer::~GBufferRenderer() = default;

Result<std::unique_ptr<GBufferRenderer>> GBufferRenderer::Create(
    const Mesh& mesh, std::span<const Eigen::Vector3d> normals, std::span<const double> k_smooth) {
  assert(normals.size() == mesh.vertex_count() && k_smooth.size() == mesh.vertex_count());
  std::unique_ptr<GBufferRenderer> r(new GBufferRenderer);
  Impl& m = *r->impl_;
  Result<gl::Context*> ctx = gl::SharedContext();
  if (!ctx.ok()) return ctx.status();
  m.context = *ctx;
  Result<const gl::Program*> prog = gl::SharedEmbeddedProgram("gbuffer.vert", "gbuffer.frag");
  if (!prog.ok()) return prog.status();
  m.program = *prog;

  // Float vertex data relative to the bounds center: meshes in metres far from the origin
  // keep their sub-millimetre digits (mesh.h keeps double for the same reason).
  m.origin = ComputeBounds(mesh).center();
  const std::size_t nv = mesh.vertex_count();
  std::vector<float> vertex(nv * 7);
  for (std::size_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d p = mesh.positions[v] - m.origin;
    float* o = &vertex[v * 7];
    for (int c = 0; c < 3; ++c) {
      o[c] = float(p[c]);
      o[3 + c] = float(normals[v][c]);
    }
    o[6] = float(k_smooth[v]);
  }
  std::vector<std::uint32_t> index(mesh.triangle_count() * 3);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int c = 0; c < 3; ++c) index[t * 3 + c] = mesh.triangles[t][c];
  m.index_count = GLsizei(index.size());

  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertex.size() * sizeof(float)), vertex.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &m.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(index.size() * sizeof(std::uint32_t)),
               index.data(), GL_STATIC_DRAW);
  const GLsizei stride = 7 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(6 * sizeof(float)));
  if (Status s = gl::CheckGl("uploading the mesh"); !s.ok()) return s;
  g_warmed_up.store(true);  // context and program exist, current on this thread
  return r;
}

Result<GBuffer> GBufferRenderer::Render(const EyeView& eye, int width, int height) {
  GBuffer g;
  if (Status s = Render(eye, width, height, &g); !s.ok()) return s;
  return g;
}

Status GBufferRenderer::Render(const EyeView& eye, int width, int height, GBuffer* out) {
  Impl& m = *impl_;
  if (Status s = m.context->MakeCurrent(); !s.ok()) return s;
  if (m.fb_width != width || m.fb_height != height) {
    using gl::Target;
    Result<gl::Framebuffer> fb = gl::Framebuffer::Create(
        width, height, {Target::kRgba32f, Target::kRgba32f, Target::kRg32f, Target::kR32i});
    if (!fb.ok()) return fb.status();
    m.fb = std::move(*fb);
    m.fb_width = width;
    m.fb_height = height;
    // The staging buffer and the G-buffer's arrays (below) are ~53 MB at 1024², first touched
    // by the first render: on huge pages, 13k fewer page faults in it (core/
    // large_blocks_on_huge_pages.h; docs/benchmarks.md "G-buffer, session 13").
    LargeBlocksOnHugePages huge_pages;
    m.staging.resize(4 * std::size_t(width) * height);
  }
  m.fb.Bind();
  m.fb.Clear(-1);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_MULTISAMPLE);

  // Fold the origin shift into the view matrix in double, then round once.
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift.block<3, 1>(0, 3) = m.origin;
  const Eigen::Matrix4f view = (eye.view * shift).cast<float>();
  const Eigen::Matrix4f proj = eye.projection.cast<float>();
  m.program->Use();
  glUniformMatrix4fv(m.program->Uniform("u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(m.program->Uniform("u_projection"), 1, GL_FALSE, proj.data());
  glBindVertexArray(m.vao);
  DrawInChunks(m.program->Uniform("u_first_triangle"), m.index_count / 3);
  if (Status s = gl::CheckGl("drawing the G-buffer"); !s.ok()) return s;

  GBuffer& g = *out;
  if (g.width != width || g.height != height || g.triangle.size() != g.pixel_count() ||
      g.back_facing.size() != g.pixel_count()) {
    LargeBlocksOnHugePages huge_pages;
    g.Resize(width, height);
  }
  g.eye = eye.position;
  g.view = eye.view;
  g.projection = eye.projection;
  // GL rows are bottom-up; gbuffer.h wants row 0 = top. Triangle ids first (in place, rows
  // swapped), then each float attachment through the staging buffer.
  m.fb.ReadRaw(3, g.triangle.data());
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(g.triangle.begin() + std::ptrdiff_t(y) * width,
                     g.triangle.begin() + std::ptrdiff_t(y + 1) * width,
                     g.triangle.begin() + std::ptrdiff_t(height - 1 - y) * width);
  const float* st = m.staging.data();
  // f(i, j): pixel i of the G-buffer from pixel j of the staging buffer; background zeros.
  // Rows in parallel: each pixel is written by its own iteration (core/parallel.h).
  auto each = [&](auto f, auto background) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const std::size_t i = std::size_t(y) * width + x;
        const std::size_t j = std::size_t(height - 1 - y) * width + x;
        if (g.triangle[i] < 0)
          background(i);
        else
          f(i, j);
      }
  };
  m.fb.ReadRaw(0, m.staging.data());
  each(
      [&](std::size_t i, std::size_t j) {
        g.position[i] =
            (Eigen::Vector3d(st[4 * j], st[4 * j + 1], st[4 * j + 2]) + m.origin).cast<float>();
      },
      [&](std::size_t i) { g.position[i].setZero(); });
  m.fb.ReadRaw(1, m.staging.data());
  each(
      [&](std::size_t i, std::size_t j) {
        g.normal[i] = Eigen::Vector3f(st[4 * j], st[4 * j + 1], st[4 * j + 2]);
        g.back_facing[i] = st[4 * j + 3] > 0.5f ? 1 : 0;
      },
      [&](std::size_t i) {
        g.normal[i].setZero();
        g.back_facing[i] = 0;
      });
  m.fb.ReadRaw(2, m.staging.data());
  each(
      [&](std::size_t i, std::size_t j) {
        g.k_smooth[i] = st[2 * j];
        g.depth[i] = st[2 * j + 1];
      },
      [&](std::size_t i) { g.k_smooth[i] = g.depth[i] = 0.f; });
  if (Status s = gl::CheckGl("reading the G-buffer back"); !s.ok()) return s;
  return Status::Ok();
}

void GBufferRenderer::ReleaseBuffers() {
  Impl& m = *impl_;
  if (m.fb_width == 0) return;
  if (!m.context->MakeCurrent().ok()) return;  // no context: nothing of ours is alive in it
  m.fb = gl::Framebuffer();
  m.fb_width = m.fb_height = 0;
  std::vector<float>().swap(m.staging);
  gl::ReleaseDriverScenes();  // the scenes of the last renders still hold the textures
  // llvmpipe's compiler ran for this program's variants; until the next render compiles
  // again, its code pages need not be resident (≈ 47 MB at the stages after the view stage).
  ReleaseMappedCode("/libLLVM");
}

namespace {

// One triangle (z = 0, identity matrices: it covers the lower left half of the image) rendered
// at 16×16: the shared context and program are made, and llvmpipe JITs the program's variants
// for the G-buffer's attachments and vertex layout.
Status RenderOneTriangle() {
  Mesh mesh;
  mesh.positions = {{-0.5, -0.5, 0.0}, {0.5, -0.5, 0.0}, {-0.5, 0.5, 0.0}};
  mesh.triangles = {{0, 1, 2}};
  const std::vector<Eigen::Vector3d> normals(3, Eigen::Vector3d::UnitZ());
  const std::vector<double> k_smooth(3, 0.0);
  Result<GBuffer> g = RenderGBuffer(mesh, normals, k_smooth, EyeView{}, 16, 16);
  return g.ok() ? Status::Ok() : g.status();
}

}  // namespace

std::future<Status> WarmUpGBufferRenderer() {
  // A child after fork() gets a fresh context (gl/context.h): its warm-up is not done.
  static std::once_flag fork_handler;
  std::call_once(fork_handler,
                 [] { pthread_atfork(nullptr, nullptr, [] { g_warmed_up.store(false); }); });
  if (g_warmed_up.load()) {
    std::promise<Status> done;
    done.set_value(Status::Ok());
    return done.get_future();
  }
  return std::async(std::launch::async, [] {
    Status s = RenderOneTriangle();
    gl::ReleaseCurrentContext();  // the caller's thread makes it current next
    // The variants are compiled: libLLVM's code pages need not be resident through the load,
    // curvature and the first renders (what those still run of it is mapped back on use).
    ReleaseMappedCode("/libLLVM");
    return s;
  });
}

Result<GBuffer> RenderGBuffer(const Mesh& mesh, std::span<const Eigen::Vector3d> normals,
                              std::span<const double> k_smooth, const EyeView& eye, int width,
                              int height) {
  Result<std::unique_ptr<GBufferRenderer>> r = GBufferRenderer::Create(mesh, normals, k_smooth);
  if (!r.ok()) return r.status();
  return (*r)->Render(eye, width, height);
}

}  // namespace st
