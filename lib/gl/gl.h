#pragma once
// The one way to include GL: core-profile prototypes, resolved against libOSMesa's exports
// (every GL <= 4.4 function is exported there). Use OSMesaGetProcAddress for 4.5-only entry
// points. Do not link libGL, libepoxy or GLEW alongside (see lib/gl/CMakeLists.txt).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
