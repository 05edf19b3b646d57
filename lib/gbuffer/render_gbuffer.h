#pragma once
// Renders the center-eye G-buffer (gbuffer.h; thesis §4.5.2) headlessly with OSMesa.
//
// Per pixel: world position, the interpolated per-vertex normal (renormalized), K_smooth
// interpolated from the vertices, linear view-space depth, and the triangle index (-1 for
// background). One sample per pixel, no MSAA, depth test LESS: the nearest surface wins.
// Back faces are drawn (no culling): an open shell seen through an opening shows its inside;
// there the normal is flipped to face the eye and back_facing[i] = 1 (K is unchanged: a
// normal flip negates both principal curvatures, so K = k1·k2 keeps its sign).
//
// Geometry and camera do not change while the light is optimized (next stage), so render
// once per keyframe and reuse the G-buffer; GBufferRenderer keeps the uploaded mesh across
// keyframes, and the context and the compiled program (~0.3 s of context creation and shader
// JIT on llvmpipe) are the process's shared ones (gl::SharedContext), created by the first
// renderer and reused by every later one (the next batch input, verify, the benchmarks).
// Output is byte-identical across runs and LP_NUM_THREADS values.

#include <Eigen/Core>
#include <future>
#include <memory>
#include <span>

#include "core/status.h"
#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "view/camera.h"

namespace st {

class GBufferRenderer {
 public:
  // Gets the shared GL context and G-buffer program (creating them on first use) and uploads
  // the mesh with one normal
  // and one K_smooth per vertex (sizes must equal mesh.vertex_count(); typically
  // CurvatureField::normal and ::K_smooth). Code::kProcessing when GL fails.
  static Result<std::unique_ptr<GBufferRenderer>> Create(const Mesh& mesh,
                                                         std::span<const Eigen::Vector3d> normals,
                                                         std::span<const double> k_smooth);
  ~GBufferRenderer();

  // Renders `eye` (usually rig.View(Eye::kCenter, width / height)) at width × height.
  Result<GBuffer> Render(const EyeView& eye, int width, int height);
  // Same into `out`, reusing its storage when the size matches (no per-render allocation).
  Status Render(const EyeView& eye, int width, int height, GBuffer* out);
  // Frees the framebuffer and the read-back buffer (≈ 64 B per pixel: 67 MB at 1024², most
  // of it llvmpipe's textures) while the mesh stays uploaded; the next Render re-creates
  // them. Also has llvmpipe free the binned triangles of the last renders, which hold those
  // textures (gl::ReleaseDriverScenes), and drops libLLVM's resident code pages (llvmpipe's
  // compiler, ≈ 47 MB; core/release_mapped_code.h), mapped back if a later render compiles.
  // For callers done with full-size renders for a while (the pipeline after its view stage).
  void ReleaseBuffers();

 private:
  GBufferRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What a process's first G-buffer render pays once and that does not depend on the mesh,
// started on a background thread: libOSMesa opened (with llvmpipe's libLLVM), the shared
// context created (gl::SharedContext), the G-buffer program compiled and linked, and
// llvmpipe's JIT of its shader variants (which happens at a program's first draw: one
// triangle rendered at 16×16 through GBufferRenderer, same program, attachments and vertex
// layout as every later render). The pipeline starts it before loading the mesh, so that this
// serial work (≈ 0.2 s idle) runs beside load and curvature (issue 20, stage overlap).
// The future is ready when the work is done and the context is current on no thread: wait for
// it before any other GL call of the process (its destructor waits too). Its Status is for
// information only: Create reports the same failure on the caller's thread. A process that
// has made a renderer before (warm-up included) gets an already-ready future: the context
// is then current on the thread that made it and stays there. Later renders give the same bytes
// with or without it (the same code is JIT'd either way; tests/gbuffer checks it).
std::future<Status> WarmUpGBufferRenderer();

// One-shot convenience: Create + Render.
Result<GBuffer> RenderGBuffer(const Mesh& mesh, std::span<const Eigen::Vector3d> normals,
                              std::span<const double> k_smooth, const EyeView& eye, int width,
                              int height);

}  // namespace st
