#pragma once
// Shader programs from embedded GLSL (gl/shaders.h). Needs a current context.

#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace st::gl {

// Owns a linked program object; 0 when empty.
class Program {
 public:
  Program() = default;
  explicit Program(unsigned id) : id_(id) {}
  ~Program();
  Program(Program&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  Program& operator=(Program&& o) noexcept;
  unsigned id() const { return id_; }
  void Use() const;
  int Uniform(const char* name) const;  // location, -1 when absent

 private:
  unsigned id_ = 0;
};

// Compiles and links a vertex + fragment program from source text. Code::kProcessing with the
// GL info log and `name` when compiling or linking fails.
Result<Program> LinkProgram(std::string_view vertex_src, std::string_view fragment_src,
                            const std::string& name);
// Vertex + geometry + fragment.
Result<Program> LinkProgram(std::string_view vertex_src, std::string_view geometry_src,
                            std::string_view fragment_src, const std::string& name);
// Same, with the sources looked up by file name among the embedded shaders.
Result<Program> LinkEmbeddedProgram(std::string_view vertex_file, std::string_view fragment_file);
Result<Program> LinkEmbeddedProgram(std::string_view vertex_file, std::string_view geometry_file,
                                    std::string_view fragment_file);

// The same programs, compiled and linked once per process in SharedContext() (which must be
// current) and kept until exit; later calls return the cached program. Not owned by the
// caller. The GL program object stays valid for the life of the shared context.
Result<const Program*> SharedEmbeddedProgram(std::string_view vertex_file,
                                             std::string_view fragment_file);

// A vertex-only program whose outputs `varyings` are captured, interleaved in that order,
// by transform feedback (draw with GL_RASTERIZER_DISCARD enabled). For per-vertex work
// that several draws reuse.
Result<Program> LinkEmbeddedFeedbackProgram(std::string_view vertex_file,
                                            const std::vector<std::string>& varyings);

}  // namespace st::gl
