#pragma once
// libOSMesa, opened on first use (dlopen) instead of linked: the library and what it pulls in
// (llvmpipe's libLLVM, libz3, libxml2, ICU, X11 client libraries: 30+ shared objects and
// ~400k relocations, ≈ 30 ms of process start-up on this project's 2-core machine) are loaded
// only by a process that creates a GL context. `inspect`, `curvature` and every other command
// that does not render start without them (issue 20, "curvature command ≤ 0.5 s").
//
// OpenOsMesa() opens libOSMesa.so.8 (then libOSMesa.so), resolves the OSMesa entry points and
// every GL function of gl/gl.h's ST_GL_FUNCTIONS (the library's exports, else
// OSMesaGetProcAddress), once per process; later calls return the first call's result.
// Thread-safe. Code::kProcessing, naming the library or the missing function and the
// package to install, when it cannot. The handle is never closed (Mesa's threads and the
// shared context outlive every caller).

#include "core/status.h"

namespace st::gl {

Status OpenOsMesa();

// Thin wrappers over the OSMesa calls lib/gl needs; OpenOsMesa() must have succeeded.
// A core-profile RGBA context of the given GL version without a default depth buffer
// (nullptr when OSMesa refuses).
void* OsMesaCreateCoreContext(int major, int minor);
// OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, width, height).
bool OsMesaMakeCurrentRgba8(void* ctx, unsigned char* buffer, int width, int height);
void OsMesaDestroyContext(void* ctx);
// OSMesaMakeCurrent(NULL, NULL, 0, 0, 0): no context current on the calling thread.
void OsMesaReleaseCurrent();

}  // namespace st::gl
