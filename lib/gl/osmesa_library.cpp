#include "gl/osmesa_library.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <mutex>
#include <string>

// No gl/gl.h here: GL/osmesa.h brings GL/gl.h, whose prototypes and version macros clash with
// GL/glcorearb.h's; gl/gl_functions.cpp owns the pointers.
#include "gl/gl_functions.h"

namespace st::gl {
namespace {

struct OsMesa {
  decltype(&OSMesaCreateContextAttribs) create = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;
};
OsMesa g_osmesa;
void* g_lib = nullptr;  // the dlopen handle, never closed

constexpr const char* kInstall =
    " (install Mesa's off-screen library: Debian/Ubuntu package libosmesa6; "
    "scripts/install-deps.sh)";

Status Open() {
  void* lib = nullptr;
  std::string why;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
    // RTLD_LAZY: the libraries' own function bindings as when linked (resolved on first call);
    // RTLD_NOW would bind all of libLLVM's up front (+2.2 M instructions, ~8% of the open).
    // What stereotoon calls is resolved and checked below.
    lib = dlopen(name, RTLD_LAZY | RTLD_LOCAL);
    if (lib) break;
    const char* e = dlerror();
    why += std::string(why.empty() ? "" : "; ") + (e ? e : name);
  }
  if (!lib) return ProcessingError("cannot load libOSMesa for rendering: " + why + kInstall);
  auto sym = [lib](const char* name) { return dlsym(lib, name); };
  g_osmesa.create = reinterpret_cast<decltype(g_osmesa.create)>(sym("OSMesaCreateContextAttribs"));
  g_osmesa.make_current =
      reinterpret_cast<decltype(g_osmesa.make_current)>(sym("OSMesaMakeCurrent"));
  g_osmesa.destroy = reinterpret_cast<decltype(g_osmesa.destroy)>(sym("OSMesaDestroyContext"));
  g_osmesa.get_proc = reinterpret_cast<decltype(g_osmesa.get_proc)>(sym("OSMesaGetProcAddress"));
  if (!g_osmesa.create || !g_osmesa.make_current || !g_osmesa.destroy || !g_osmesa.get_proc)
    return ProcessingError(
        "libOSMesa lacks OSMesaCreateContextAttribs/OSMesaGetProcAddress (needs Mesa >= 20)" +
        std::string(kInstall));
  g_lib = lib;
  const std::string missing = detail::ResolveGlFunctions([](const char* name) -> void* {
    if (void* f = dlsym(g_lib, name)) return f;
    return reinterpret_cast<void*>(g_osmesa.get_proc(name));
  });
  if (!missing.empty())
    return ProcessingError("libOSMesa does not provide the OpenGL functions " + missing +
                           " (stereotoon needs OpenGL 4.5 core from Mesa >= 20)" + kInstall);
  return Status::Ok();
}

}  // namespace

Status OpenOsMesa() {
  static std::once_flag once;
  static Status status = Status::Ok();
  std::call_once(once, [] { status = Open(); });
  return status;
}

void* OsMesaCreateCoreContext(int major, int minor) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         major,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         minor,
                         0};
  return g_osmesa.create(attribs, nullptr);
}

bool OsMesaMakeCurrentRgba8(void* ctx, unsigned char* buffer, int width, int height) {
  return g_osmesa.make_current(static_cast<OSMesaContext>(ctx), buffer, GL_UNSIGNED_BYTE, width,
                               height) != 0;
}

void OsMesaReleaseCurrent() {
  if (g_osmesa.make_current) g_osmesa.make_current(nullptr, nullptr, 0, 0, 0);
}

void OsMesaDestroyContext(void* ctx) {
  g_osmesa.destroy(static_cast<OSMesaContext>(ctx));
}

}  // namespace st::gl
