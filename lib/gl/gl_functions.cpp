// The GL function pointers of gl/gl.h, filled by gl/osmesa_library.cpp when libOSMesa opens.
#include "gl/gl_functions.h"

#include "gl/gl.h"

namespace st::gl {
namespace api {
#define ST_GL_DEFINE_POINTER(name, type) type name = nullptr;
ST_GL_FUNCTIONS(ST_GL_DEFINE_POINTER)
#undef ST_GL_DEFINE_POINTER
}  // namespace api

namespace detail {

std::string ResolveGlFunctions(void* (*resolve)(const char* name)) {
  std::string missing;
#define ST_GL_RESOLVE(name, type)                     \
  api::name = reinterpret_cast<type>(resolve(#name)); \
  if (!api::name) missing += (missing.empty() ? "" : ", ") + std::string(#name);
  ST_GL_FUNCTIONS(ST_GL_RESOLVE)
#undef ST_GL_RESOLVE
  return missing;
}

}  // namespace detail
}  // namespace st::gl
