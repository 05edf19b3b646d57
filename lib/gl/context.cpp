#include "gl/context.h"

#include <pthread.h>

#include <cstdio>
#include <mutex>

#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/osmesa_library.h"

namespace st::gl {

Result<std::unique_ptr<Context>> Context::Create() {
  if (Status s = OpenOsMesa(); !s.ok()) return s;
  void* ctx = OsMesaCreateCoreContext(4, 5);
  if (!ctx)
    return ProcessingError(
        "cannot create an OpenGL 4.5 core context with OSMesa (is libosmesa6 from Mesa >= 20 "
        "installed? LIBGL_ALWAYS_SOFTWARE / GALLIUM_DRIVER must not select a driver other than "
        "llvmpipe)");
  std::unique_ptr<Context> c(new Context);
  c->ctx_ = ctx;
  if (Status s = c->MakeCurrent(); !s.ok()) return s;
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  c->renderer_ = str(GL_RENDERER);
  c->version_ = str(GL_VERSION);
  // Only llvmpipe is known to give the same bytes everywhere (GALLIUM_DRIVER and friends could
  // select another rasterizer): refuse rather than bake different assets (docs/pipeline.md).
  if (c->renderer_.find("llvmpipe") == std::string::npos)
    return ProcessingError("OSMesa renderer is '" + c->renderer_ +
                           "', stereotoon needs llvmpipe: unset GALLIUM_DRIVER / "
                           "MESA_LOADER_DRIVER_OVERRIDE");
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 45)
    return ProcessingError("OSMesa gave OpenGL " + c->version_ + " (" + c->renderer_ +
                           "); stereotoon needs 4.5 core");
  return c;
}

Context::~Context() {
  if (ctx_) OsMesaDestroyContext(ctx_);
}

Status Context::MakeCurrent() {
  if (!OsMesaMakeCurrentRgba8(ctx_, dummy_, 1, 1))
    return ProcessingError("OSMesaMakeCurrent failed");
  return Status::Ok();
}

namespace {
std::mutex g_shared_mutex;
Context* g_shared = nullptr;  // never destroyed: Mesa may be torn down before statics are
void ForgetSharedAfterFork() {
  g_shared = nullptr;
}  // leaks the parent's (unusable) one
}  // namespace

Result<Context*> SharedContext() {
  std::lock_guard<std::mutex> lock(g_shared_mutex);
  if (!g_shared) {
    static std::once_flag fork_handler;
    std::call_once(fork_handler, [] { pthread_atfork(nullptr, nullptr, &ForgetSharedAfterFork); });
    Result<std::unique_ptr<Context>> c = Context::Create();
    if (!c.ok()) return c.status();
    g_shared = c->release();
    return g_shared;
  }
  if (Status s = g_shared->MakeCurrent(); !s.ok()) return s;
  return g_shared;
}

void ReleaseCurrentContext() {
  OsMesaReleaseCurrent();
}

void ReleaseDriverScenes() {
  // One finished clear: llvmpipe takes its first idle scene for it and frees what that scene
  // held. (The G-buffer renderer's draws keep llvmpipe on that one scene: render_gbuffer.cpp.)
  Result<Framebuffer> fb = Framebuffer::Create(1, 1, {Target::kR32i});
  if (!fb.ok()) return;
  fb->Bind();
  fb->Clear(0);
  glFinish();
}

Status CheckGl(const char* what) {
  std::string codes;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04x", e);
    codes += (codes.empty() ? "" : ", ") + std::string(buf);
  }
  if (codes.empty()) return Status::Ok();
  return ProcessingError(std::string("OpenGL error during ") + what + ": " + codes);
}

}  // namespace st::gl
