#pragma once
// GLSL sources from shaders/, embedded at build time (cmake/embed_shaders.cmake).

#include <string_view>

namespace st::gl {

// The text of shaders/<file_name> (e.g. "gbuffer.vert"); empty when there is no such file.
std::string_view EmbeddedShader(std::string_view file_name);

}  // namespace st::gl
