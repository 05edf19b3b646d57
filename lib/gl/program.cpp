#include "gl/program.h"

#include <pthread.h>

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "gl/gl.h"
#include "gl/shaders.h"

namespace st::gl {
namespace {

Result<GLuint> Compile(GLenum type, std::string_view src, const std::string& name) {
  GLuint s = glCreateShader(type);
  const char* text = src.data();
  const GLint len = static_cast<GLint>(src.size());
  glShaderSource(s, 1, &text, &len);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(std::max(n, 1));
    glGetShaderInfoLog(s, n, nullptr, log.data());
    glDeleteShader(s);
    return ProcessingError("shader " + name + " does not compile: " + log.data());
  }
  return s;
}

}  // namespace

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteProgram(id_);
    id_ = o.id_;
    o.id_ = 0;
  }
  return *this;
}

void Program::Use() const {
  glUseProgram(id_);
}
int Program::Uniform(const char* name) const {
  return glGetUniformLocation(id_, name);
}

namespace {

struct Stage {
  GLenum type;
  std::string_view src;
  const char* label;
};

Result<Program> LinkStages(const std::vector<Stage>& stages, const std::string& name,
                           const std::vector<std::string>& feedback = {}) {
  std::vector<GLuint> shaders;
  for (const Stage& st : stages) {
    Result<GLuint> s = Compile(st.type, st.src, name + " (" + st.label + ")");
    if (!s.ok()) {
      for (GLuint x : shaders) glDeleteShader(x);
      return s.status();
    }
    shaders.push_back(*s);
  }
  GLuint p = glCreateProgram();
  for (GLuint x : shaders) glAttachShader(p, x);
  if (!feedback.empty()) {
    std::vector<const char*> names;
    for (const std::string& f : feedback) names.push_back(f.c_str());
    glTransformFeedbackVaryings(p, GLsizei(names.size()), names.data(), GL_INTERLEAVED_ATTRIBS);
  }
  glLinkProgram(p);
  for (GLuint x : shaders) glDeleteShader(x);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(std::max(n, 1));
    glGetProgramInfoLog(p, n, nullptr, log.data());
    glDeleteProgram(p);
    return ProcessingError("program " + name + " does not link: " + log.data());
  }
  return Program(p);
}

Status Missing(const std::string& name) {
  return ProcessingError("shader " + name + " is not embedded in this binary (rebuild; files " +
                         "live in shaders/)");
}

}  // namespace

Result<Program> LinkProgram(std::string_view vsrc, std::string_view fsrc, const std::string& name) {
  return LinkStages({{GL_VERTEX_SHADER, vsrc, "vertex"}, {GL_FRAGMENT_SHADER, fsrc, "fragment"}},
                    name);
}

Result<Program> LinkProgram(std::string_view vsrc, std::string_view gsrc, std::string_view fsrc,
                            const std::string& name) {
  return LinkStages({{GL_VERTEX_SHADER, vsrc, "vertex"},
                     {GL_GEOMETRY_SHADER, gsrc, "geometry"},
                     {GL_FRAGMENT_SHADER, fsrc, "fragment"}},
                    name);
}

Result<Program> LinkEmbeddedProgram(std::string_view vfile, std::string_view ffile) {
  const std::string_view vs = EmbeddedShader(vfile), fs = EmbeddedShader(ffile);
  const std::string name = std::string(vfile) + "+" + std::string(ffile);
  if (vs.empty() || fs.empty()) return Missing(name);
  return LinkProgram(vs, fs, name);
}

Result<Program> LinkEmbeddedProgram(std::string_view vfile, std::string_view gfile,
                                    std::string_view ffile) {
  const std::string_view vs = EmbeddedShader(vfile), gs = EmbeddedShader(gfile),
                         fs = EmbeddedShader(ffile);
  const std::string name = std::string(vfile) + "+" + std::string(gfile) + "+" + std::string(ffile);
  if (vs.empty() || gs.empty() || fs.empty()) return Missing(name);
  return LinkProgram(vs, gs, fs, name);
}

Result<const Program*> SharedEmbeddedProgram(std::string_view vfile, std::string_view ffile) {
  // Keyed by the file names; cleared in a child after fork like the context it belongs to.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Program>>* cache = nullptr;
  static std::once_flag fork_handler;
  std::call_once(fork_handler, [] { pthread_atfork(nullptr, nullptr, [] { cache = nullptr; }); });
  std::lock_guard<std::mutex> lock(mutex);
  if (!cache) cache = new std::map<std::string, std::unique_ptr<Program>>;  // kept until exit
  const std::string key = std::string(vfile) + "+" + std::string(ffile);
  auto it = cache->find(key);
  if (it != cache->end()) return it->second.get();
  Result<Program> p = LinkEmbeddedProgram(vfile, ffile);
  if (!p.ok()) return p.status();
  auto owned = std::make_unique<Program>(std::move(*p));
  const Program* raw = owned.get();
  (*cache)[key] = std::move(owned);
  return raw;
}

Result<Program> LinkEmbeddedFeedbackProgram(std::string_view vertex_file,
                                            const std::vector<std::string>& varyings) {
  const std::string_view vs = EmbeddedShader(vertex_file);
  const std::string name = std::string(vertex_file) + " (transform feedback)";
  if (vs.empty()) return Missing(name);
  return LinkStages({{GL_VERTEX_SHADER, vs, "vertex"}}, name, varyings);
}

}  // namespace st::gl
