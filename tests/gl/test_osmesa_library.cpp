// libOSMesa is loaded by the first GL context, not at process start (lib/gl/osmesa_library.h).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <string>

#include "gl/context.h"
#include "gl/gl.h"
#include "gl/osmesa_library.h"

namespace st::gl {
namespace {

bool OsMesaLoaded() {
  void* h = dlopen("libOSMesa.so.8", RTLD_LAZY | RTLD_NOLOAD);
  if (!h) return false;
  dlclose(h);  // drops only the reference RTLD_NOLOAD took
  return true;
}

// One test, so that the order is fixed: nothing before it in this process created a context.
TEST(OsMesaLibrary, OpenedByTheFirstContextNotAtStartUp) {
  // The executable links st_cli, i.e. every library the `stereotoon` command links: none of
  // them may bring libOSMesa (or llvmpipe's LLVM) into a process that does not render.
  EXPECT_FALSE(OsMesaLoaded());
  EXPECT_EQ(glGetString, nullptr);

  Result<Context*> c = SharedContext();
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(OsMesaLoaded());
  ASSERT_NE(glGetString, nullptr);
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  ASSERT_NE(renderer, nullptr);
  EXPECT_NE(std::string(renderer).find("llvmpipe"), std::string::npos) << renderer;
  EXPECT_EQ((*c)->renderer(), renderer);
  // A second open is the first one's result, and a GL call after it still works.
  EXPECT_TRUE(OpenOsMesa().ok());
  GLint major = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  EXPECT_GE(major, 4);
  EXPECT_TRUE(CheckGl("test_osmesa_library").ok());
}

}  // namespace
}  // namespace st::gl
