#pragma once
// The loader's side of gl/gl.h's function pointers, without any GL header (gl/osmesa_library.cpp
// includes GL/osmesa.h, which clashes with GL/glcorearb.h).
#include <string>

namespace st::gl::detail {

// Sets every pointer of gl/gl.h's ST_GL_FUNCTIONS from resolve(name); returns the names it
// could not resolve, comma-separated (empty when all were found). Called once, by
// OpenOsMesa(), before any context exists.
std::string ResolveGlFunctions(void* (*resolve)(const char* name));

}  // namespace st::gl::detail
