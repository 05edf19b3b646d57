# The only GL on the algorithm side (the renderer is the other user). Headless OSMesa, opened
# with dlopen on first use (gl/osmesa_library.h): libOSMesa pulls in llvmpipe's libLLVM and
# 30+ other shared objects, ~30 ms of start-up for every process that links it. Only its
# headers are used at build time; never link libGL alongside (it silently breaks shader
# compilation); GL entry points come from libOSMesa's exports (gl/gl.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Shaders: every file in shaders/ is embedded into the binary at build time.
file(GLOB ST_SHADER_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.glsl ${PROJECT_SOURCE_DIR}/shaders/*.vert
  ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.geom
  ${PROJECT_SOURCE_DIR}/shaders/*.comp)
string(JOIN "|" ST_SHADER_LIST ${ST_SHADER_FILES})
set(ST_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${ST_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUTS=${ST_SHADER_LIST} -DOUTPUT=${ST_SHADER_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${ST_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(st_gl STATIC context.cpp osmesa_library.cpp gl_functions.cpp program.cpp framebuffer.cpp
            ${ST_SHADER_CPP})
target_include_directories(st_gl PUBLIC ${OSMESA_INCLUDE_DIRS})
target_link_libraries(st_gl PUBLIC st_core ${CMAKE_DL_LIBS})
