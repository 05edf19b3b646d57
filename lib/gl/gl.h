#pragma once
// The one way to include GL: core-profile types and enums (GL/glcorearb.h, no prototypes) and
// the GL entry points stereotoon calls, as function pointers that gl/osmesa_library.cpp fills
// from libOSMesa when the first context is created (Context::Create). libOSMesa (and the
// llvmpipe/LLVM libraries it pulls in: ~400k relocations, ~30 ms of every process start) is
// opened with dlopen on first use, not linked: commands that never render (inspect,
// curvature, compare ...) do not load it at all (issue 20).
//
// Calls read as plain GL (`glDrawArrays(...)`): the pointers live in st::gl::api, made
// visible everywhere this header is included. Calling one before a context exists is a
// null-pointer call; every user gets its context from gl/context.h first. A GL function not
// in the list below does not compile: add it to ST_GL_FUNCTIONS (the loader resolves every
// entry or fails Context::Create with its name). Do not include GL/gl.h, libGL, libepoxy or
// GLEW alongside (see lib/gl/CMakeLists.txt).
#include <GL/glcorearb.h>

// X(name, pointer type) for every GL entry point used by lib/gl, lib/gbuffer, lib/render.
#define ST_GL_FUNCTIONS(X)                                                     \
  X(glActiveTexture, PFNGLACTIVETEXTUREPROC)                                   \
  X(glAttachShader, PFNGLATTACHSHADERPROC)                                     \
  X(glBeginTransformFeedback, PFNGLBEGINTRANSFORMFEEDBACKPROC)                 \
  X(glBindBuffer, PFNGLBINDBUFFERPROC)                                         \
  X(glBindBufferBase, PFNGLBINDBUFFERBASEPROC)                                 \
  X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                               \
  X(glBindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                             \
  X(glBindTexture, PFNGLBINDTEXTUREPROC)                                       \
  X(glBindVertexArray, PFNGLBINDVERTEXARRAYPROC)                               \
  X(glBlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)                               \
  X(glBufferData, PFNGLBUFFERDATAPROC)                                         \
  X(glBufferSubData, PFNGLBUFFERSUBDATAPROC)                                   \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)                 \
  X(glClearBufferfv, PFNGLCLEARBUFFERFVPROC)                                   \
  X(glClearBufferiv, PFNGLCLEARBUFFERIVPROC)                                   \
  X(glClearBufferuiv, PFNGLCLEARBUFFERUIVPROC)                                 \
  X(glClearColor, PFNGLCLEARCOLORPROC)                                         \
  X(glCompileShader, PFNGLCOMPILESHADERPROC)                                   \
  X(glCreateProgram, PFNGLCREATEPROGRAMPROC)                                   \
  X(glCreateShader, PFNGLCREATESHADERPROC)                                     \
  X(glDeleteBuffers, PFNGLDELETEBUFFERSPROC)                                   \
  X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)                         \
  X(glDeleteProgram, PFNGLDELETEPROGRAMPROC)                                   \
  X(glDeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)                       \
  X(glDeleteShader, PFNGLDELETESHADERPROC)                                     \
  X(glDeleteTextures, PFNGLDELETETEXTURESPROC)                                 \
  X(glDeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)                         \
  X(glDepthFunc, PFNGLDEPTHFUNCPROC)                                           \
  X(glDisable, PFNGLDISABLEPROC)                                               \
  X(glDrawArrays, PFNGLDRAWARRAYSPROC)                                         \
  X(glDrawBuffers, PFNGLDRAWBUFFERSPROC)                                       \
  X(glDrawElements, PFNGLDRAWELEMENTSPROC)                                     \
  X(glEnable, PFNGLENABLEPROC)                                                 \
  X(glEnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)               \
  X(glEndTransformFeedback, PFNGLENDTRANSFORMFEEDBACKPROC)                     \
  X(glFinish, PFNGLFINISHPROC)                                                 \
  X(glFramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)               \
  X(glFramebufferTexture2D, PFNGLFRAMEBUFFERTEXTURE2DPROC)                     \
  X(glGenBuffers, PFNGLGENBUFFERSPROC)                                         \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                               \
  X(glGenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)                             \
  X(glGenTextures, PFNGLGENTEXTURESPROC)                                       \
  X(glGenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                               \
  X(glGetBufferSubData, PFNGLGETBUFFERSUBDATAPROC)                             \
  X(glGetError, PFNGLGETERRORPROC)                                             \
  X(glGetIntegerv, PFNGLGETINTEGERVPROC)                                       \
  X(glGetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)                           \
  X(glGetProgramiv, PFNGLGETPROGRAMIVPROC)                                     \
  X(glGetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                             \
  X(glGetShaderiv, PFNGLGETSHADERIVPROC)                                       \
  X(glGetString, PFNGLGETSTRINGPROC)                                           \
  X(glGetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                         \
  X(glLinkProgram, PFNGLLINKPROGRAMPROC)                                       \
  X(glPixelStorei, PFNGLPIXELSTOREIPROC)                                       \
  X(glReadBuffer, PFNGLREADBUFFERPROC)                                         \
  X(glReadPixels, PFNGLREADPIXELSPROC)                                         \
  X(glRenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)                       \
  X(glRenderbufferStorageMultisample, PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC) \
  X(glShaderSource, PFNGLSHADERSOURCEPROC)                                     \
  X(glTexImage2D, PFNGLTEXIMAGE2DPROC)                                         \
  X(glTexParameteri, PFNGLTEXPARAMETERIPROC)                                   \
  X(glTexStorage2D, PFNGLTEXSTORAGE2DPROC)                                     \
  X(glTransformFeedbackVaryings, PFNGLTRANSFORMFEEDBACKVARYINGSPROC)           \
  X(glUniform1f, PFNGLUNIFORM1FPROC)                                           \
  X(glUniform1i, PFNGLUNIFORM1IPROC)                                           \
  X(glUniform2f, PFNGLUNIFORM2FPROC)                                           \
  X(glUniform3f, PFNGLUNIFORM3FPROC)                                           \
  X(glUniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)                             \
  X(glUseProgram, PFNGLUSEPROGRAMPROC)                                         \
  X(glVertexAttrib2f, PFNGLVERTEXATTRIB2FPROC)                                 \
  X(glVertexAttrib3f, PFNGLVERTEXATTRIB3FPROC)                                 \
  X(glVertexAttribIPointer, PFNGLVERTEXATTRIBIPOINTERPROC)                     \
  X(glVertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)                       \
  X(glViewport, PFNGLVIEWPORTPROC)

namespace st::gl::api {
#define ST_GL_DECLARE_POINTER(name, type) extern type name;
ST_GL_FUNCTIONS(ST_GL_DECLARE_POINTER)
#undef ST_GL_DECLARE_POINTER
}  // namespace st::gl::api

using namespace st::gl::api;  // NOLINT: calls read as plain GL
