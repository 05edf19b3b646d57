#pragma once
// A headless OpenGL 4.5 core context (Mesa llvmpipe through OSMesa). No X, no GPU needed.
//
// llvmpipe reads LP_NUM_THREADS when the first context of the process is created; results
// are byte-identical for any thread count (tests/gbuffer checks it). The context renders into
// framebuffer objects; the OSMesa default buffer is a 1×1 dummy.
// Thread affinity: a context is current on the thread that created it or called MakeCurrent.

#include <memory>
#include <string>

#include "core/status.h"

namespace st::gl {

class Context {
 public:
  // Creates and makes current a 4.5 core context. Code::kProcessing when OSMesa cannot.
  static Result<std::unique_ptr<Context>> Create();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  Status MakeCurrent();
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  const std::string& version() const { return version_; }    // GL_VERSION

 private:
  Context() = default;
  void* ctx_ = nullptr;  // OSMesaContext
  unsigned char dummy_[4] = {0, 0, 0, 0};
  std::string renderer_, version_;
};

// The process's one context, created (and made current) on first use and kept until exit:
// llvmpipe's context creation and every shader compile are paid once per process, not per
// keyframe or batch input. Made current on every call. A child process after fork() gets a
// fresh one on first use (the parent's llvmpipe threads do not survive fork). Use it from
// one thread at a time; GL state other than what a caller binds itself is not preserved
// between users, so every user sets the state it needs.
Result<Context*> SharedContext();

// Leaves no context current on the calling thread, so that another thread can make the shared
// context current (a context is current on one thread at a time): for a thread that prepared
// GL work and hands the context on (lib/gbuffer's WarmUpGBufferRenderer). Nothing when
// libOSMesa was never opened.
void ReleaseCurrentContext();

// Frees what llvmpipe keeps of the last draws. llvmpipe bins a draw's triangles into a
// "scene" (up to ~36 MB of 64 KiB blocks) and keeps a finished scene's blocks, and its
// references to the framebuffer textures it drew into, until it reuses that scene for new
// work: after the last large draw that memory stays allocated (≈ 36 MB of bins plus the
// textures of a deleted framebuffer, 46 MB at 1024² for the G-buffer). This gives llvmpipe
// a finished clear of a 1×1 framebuffer, for which it empties and reuses its first idle
// scene. It frees everything only when the draws used one scene (each draw small enough and
// finished before the next: lib/gbuffer/render_gbuffer.cpp); llvmpipe does not revisit a
// second scene while the first is idle. Needs the context current; for callers done with a
// batch of large renders (peak memory, issue 20). Leaves no framebuffer bound.
void ReleaseDriverScenes();

// Drains glGetError; ProcessingError naming `what` and the GL error codes, if any.
Status CheckGl(const char* what);

}  // namespace st::gl
