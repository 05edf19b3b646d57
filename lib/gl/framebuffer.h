#pragma once
// An offscreen framebuffer object with float/int colour targets and a 32-bit float depth
// buffer, and readback into top-row-first arrays (the G-buffer layout, gbuffer.h: GL's row 0
// is the bottom row, so rows are flipped). Create gives one sample per pixel, so the data are
// exact surface samples (needed for ids and for determinism). CreateMultisample is for
// presentation only (anti-aliased colour images): draw into it, ResolveInto a single-sample
// framebuffer of the same size and targets, read that.

#include <cstdint>
#include <vector>

#include "core/status.h"

namespace st::gl {

enum class Target {
  kRgba32f,   // 4 floats
  kRg32f,     // 2 floats
  kR32f,      // 1 float
  kR32i,      // 1 signed int
  kRgba32ui,  // 4 unsigned ints (e.g. float bits from floatBitsToUint)
  kRg32ui,    // 2 unsigned ints
  kRgba8,     // 4 bytes (colour images)
};

class Framebuffer {
 public:
  // Creates the FBO with one colour attachment per target (locations 0..n-1, in order) and
  // a depth buffer. Needs a current context.
  static Result<Framebuffer> Create(int width, int height, const std::vector<Target>& targets);
  // Same with `samples` samples per pixel (renderbuffers; >= 2, at most GL_MAX_SAMPLES, and
  // float or 8-bit targets only: integer targets cannot be resolved by averaging). Cannot be
  // read directly: ResolveInto first.
  static Result<Framebuffer> CreateMultisample(int width, int height,
                                               const std::vector<Target>& targets, int samples);
  Framebuffer() = default;
  ~Framebuffer();
  Framebuffer(Framebuffer&& o) noexcept;
  Framebuffer& operator=(Framebuffer&& o) noexcept;

  int width() const { return width_; }
  int height() const { return height_; }
  // Binds for drawing, sets the viewport, enables all attachments as draw buffers.
  void Bind() const;
  // Clears float targets to 0, int targets to `int_clear`, depth to 1.
  void Clear(std::int32_t int_clear = -1) const;
  // Reads attachment `index`: channels × width × height values, row 0 = top.
  std::vector<float> ReadFloat(int index) const;
  std::vector<std::int32_t> ReadInt(int index) const;
  // An integer target holding float bits, returned as the floats (bit-exact).
  std::vector<float> ReadFloatBits(int index) const;
  // Reads attachment `index` into `dst` (channels × width × height values of the target's
  // type) in GL order: row 0 = BOTTOM. For callers that reuse their buffers: in this
  // sandbox first-touch page faults of a fresh 16 MB buffer cost more than the readback.
  void ReadRaw(int index, void* dst) const;
  std::vector<std::uint8_t> ReadRgba8(int index) const;
  // Averages the samples of every colour attachment into the same attachment of `dst`
  // (glBlitFramebuffer). Precondition: multisampled; dst single-sample, same size and targets.
  void ResolveInto(const Framebuffer& dst) const;
  int samples() const { return samples_; }  // 0 for a single-sample framebuffer

 private:
  void Release();
  int width_ = 0, height_ = 0;
  unsigned fbo_ = 0, depth_ = 0;
  std::vector<unsigned> textures_;
  std::vector<unsigned> renderbuffers_;  // colour storage of a multisampled framebuffer
  int samples_ = 0;
  std::vector<Target> targets_;
};

int Channels(Target t);

}  // namespace st::gl
