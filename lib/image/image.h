#pragma once
// 8-bit images for debug output (PNG) and float images (PFM). Plain data.
// Layout: row-major, row 0 is the TOP row (as gbuffer.h), channels interleaved.

#include <cstdint>
#include <vector>

namespace st {

struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 3;                  // 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> pixels;  // width * height * channels

  Image8() = default;
  Image8(int w, int h, int c) : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c) {}
  std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * channels]; }
  const std::uint8_t* at(int x, int y) const {
    return &pixels[(std::size_t(y) * width + x) * channels];
  }
};

}  // namespace st
