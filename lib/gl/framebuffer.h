#pragma once
// An offscreen framebuffer object with float/int colour targets and a 32-bit float depth
// buffer, and readback into top-row-first arrays (the G-buffer layout, gbuffer.h: GL's row 0
// is the bottom row, so rows are flipped). No multisampling: every pixel is one sample, so
// the data are exact surface samples (needed for ids and for determinism).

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

 private:
  void Release();
  int width_ = 0, height_ = 0;
  unsigned fbo_ = 0, depth_ = 0;
  std::vector<unsigned> textures_;
  std::vector<Target> targets_;
};

int Channels(Target t);

}  // namespace st::gl
