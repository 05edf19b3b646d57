#include "gl/framebuffer.h"

#include <cassert>
#include <cstring>
#include <utility>

#include "gl/context.h"
#include "gl/gl.h"

namespace st::gl {
namespace {

struct Format {
  GLenum internal, format, type;
};
Format FormatOf(Target t) {
  switch (t) {
    case Target::kRgba32f:
      return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
    case Target::kRg32f:
      return {GL_RG32F, GL_RG, GL_FLOAT};
    case Target::kR32f:
      return {GL_R32F, GL_RED, GL_FLOAT};
    case Target::kR32i:
      return {GL_R32I, GL_RED_INTEGER, GL_INT};
    case Target::kRgba8:
      return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE};
    case Target::kRgba32ui:
      return {GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT};
    case Target::kRg32ui:
      return {GL_RG32UI, GL_RG_INTEGER, GL_UNSIGNED_INT};
  }
  return {};
}

template <class T>
std::vector<T> ReadFlipped(int index, int w, int h, Target t) {
  const Format f = FormatOf(t);
  const int c = Channels(t);
  std::vector<T> raw(std::size_t(w) * h * c), out(raw.size());
  glReadBuffer(GL_COLOR_ATTACHMENT0 + index);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, f.format, f.type, raw.data());
  const std::size_t row = std::size_t(w) * c;
  for (int y = 0; y < h; ++y)
    std::memcpy(&out[std::size_t(y) * row], &raw[std::size_t(h - 1 - y) * row], row * sizeof(T));
  return out;
}

}  // namespace

int Channels(Target t) {
  switch (t) {
    case Target::kRgba32f:
    case Target::kRgba8:
    case Target::kRgba32ui:
      return 4;
    case Target::kRg32f:
    case Target::kRg32ui:
      return 2;
    default:
      return 1;
  }
}

Result<Framebuffer> Framebuffer::Create(int width, int height, const std::vector<Target>& targets) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    return ProcessingError("framebuffer size " + std::to_string(width) + "x" +
                           std::to_string(height) + " is outside 1.." + std::to_string(max_size));
  Framebuffer fb;
  fb.width_ = width;
  fb.height_ = height;
  fb.targets_ = targets;
  glGenFramebuffers(1, &fb.fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo_);
  fb.textures_.resize(targets.size());
  glGenTextures(GLsizei(targets.size()), fb.textures_.data());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    glBindTexture(GL_TEXTURE_2D, fb.textures_[i]);
    glTexStorage2D(GL_TEXTURE_2D, 1, FormatOf(targets[i]).internal, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + GLenum(i), GL_TEXTURE_2D,
                           fb.textures_[i], 0);
  }
  glGenRenderbuffers(1, &fb.depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, fb.depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    return ProcessingError("framebuffer incomplete (status " + std::to_string(status) + ")");
  if (Status s = CheckGl("framebuffer creation"); !s.ok()) return s;
  return fb;
}

Result<Framebuffer> Framebuffer::CreateMultisample(int width, int height,
                                                   const std::vector<Target>& targets,
                                                   int samples) {
  GLint max_size = 0, max_samples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    return ProcessingError("framebuffer size " + std::to_string(width) + "x" +
                           std::to_string(height) + " is outside 1.." + std::to_string(max_size));
  if (samples < 2 || samples > max_samples)
    return ProcessingError("multisampling with " + std::to_string(samples) +
                           " samples: this GL supports 2.." + std::to_string(max_samples));
  for (Target t : targets)
    if (t == Target::kR32i || t == Target::kRgba32ui || t == Target::kRg32ui)
      return ProcessingError("integer targets cannot be multisampled and resolved");
  Framebuffer fb;
  fb.width_ = width;
  fb.height_ = height;
  fb.targets_ = targets;
  fb.samples_ = samples;
  glGenFramebuffers(1, &fb.fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo_);
  fb.renderbuffers_.resize(targets.size());
  glGenRenderbuffers(GLsizei(targets.size()), fb.renderbuffers_.data());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, fb.renderbuffers_[i]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, FormatOf(targets[i]).internal, width,
                                     height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + GLenum(i), GL_RENDERBUFFER,
                              fb.renderbuffers_[i]);
  }
  glGenRenderbuffers(1, &fb.depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, fb.depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    return ProcessingError("multisampled framebuffer incomplete (status " + std::to_string(status) +
                           ")");
  if (Status s = CheckGl("multisampled framebuffer creation"); !s.ok()) return s;
  return fb;
}

void Framebuffer::ResolveInto(const Framebuffer& dst) const {
  assert(samples_ > 0 && dst.samples_ == 0);
  assert(dst.width_ == width_ && dst.height_ == height_ && dst.targets_ == targets_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, dst.fbo_);
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    const GLenum att = GL_COLOR_ATTACHMENT0 + GLenum(i);
    glReadBuffer(att);
    glDrawBuffers(1, &att);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
}

Framebuffer::~Framebuffer() {
  Release();
}

void Framebuffer::Release() {
  if (!textures_.empty()) glDeleteTextures(GLsizei(textures_.size()), textures_.data());
  if (!renderbuffers_.empty())
    glDeleteRenderbuffers(GLsizei(renderbuffers_.size()), renderbuffers_.data());
  renderbuffers_.clear();
  samples_ = 0;
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  textures_.clear();
  depth_ = fbo_ = 0;
}

Framebuffer::Framebuffer(Framebuffer&& o) noexcept {
  *this = std::move(o);
}

Framebuffer& Framebuffer::operator=(Framebuffer&& o) noexcept {
  if (this != &o) {
    Release();
    width_ = o.width_;
    height_ = o.height_;
    fbo_ = std::exchange(o.fbo_, 0u);
    depth_ = std::exchange(o.depth_, 0u);
    textures_ = std::move(o.textures_);
    targets_ = std::move(o.targets_);
    renderbuffers_ = std::move(o.renderbuffers_);
    samples_ = std::exchange(o.samples_, 0);
    o.textures_.clear();
    o.renderbuffers_.clear();
  }
  return *this;
}

void Framebuffer::Bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  std::vector<GLenum> bufs(targets_.size());
  for (std::size_t i = 0; i < bufs.size(); ++i) bufs[i] = GL_COLOR_ATTACHMENT0 + GLenum(i);
  glDrawBuffers(GLsizei(bufs.size()), bufs.data());
  glViewport(0, 0, width_, height_);
}

void Framebuffer::Clear(std::int32_t int_clear) const {
  const GLfloat zero[4] = {0, 0, 0, 0};
  const GLint ints[4] = {int_clear, int_clear, int_clear, int_clear};
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (targets_[i] == Target::kR32i) {
      glClearBufferiv(GL_COLOR, GLint(i), ints);
    } else if (targets_[i] == Target::kRgba32ui || targets_[i] == Target::kRg32ui) {
      const GLuint zeros[4] = {0, 0, 0, 0};  // the bits of 0.0f
      glClearBufferuiv(GL_COLOR, GLint(i), zeros);
    } else {
      glClearBufferfv(GL_COLOR, GLint(i), zero);
    }
  }
  const GLfloat one = 1.f;
  glClearBufferfv(GL_DEPTH, 0, &one);
}

std::vector<float> Framebuffer::ReadFloat(int index) const {
  assert(targets_[index] == Target::kRgba32f || targets_[index] == Target::kRg32f ||
         targets_[index] == Target::kR32f);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  return ReadFlipped<float>(index, width_, height_, targets_[index]);
}

std::vector<std::int32_t> Framebuffer::ReadInt(int index) const {
  assert(targets_[index] == Target::kR32i);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  return ReadFlipped<std::int32_t>(index, width_, height_, targets_[index]);
}

std::vector<float> Framebuffer::ReadFloatBits(int index) const {
  assert(targets_[index] == Target::kRgba32ui || targets_[index] == Target::kRg32ui);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  static_assert(sizeof(float) == sizeof(std::uint32_t));
  return ReadFlipped<float>(index, width_, height_, targets_[index]);  // raw bits, no conversion
}

void Framebuffer::ReadRaw(int index, void* dst) const {
  const Format f = FormatOf(targets_[index]);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0 + index);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, f.format, f.type, dst);
}

std::vector<std::uint8_t> Framebuffer::ReadRgba8(int index) const {
  assert(targets_[index] == Target::kRgba8);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  return ReadFlipped<std::uint8_t>(index, width_, height_, targets_[index]);
}

}  // namespace st::gl
