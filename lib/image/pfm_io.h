#pragma once
// Portable Float Map output (interfaces.md `render --depth-out`): "Pf" (1 channel) or "PF"
// (3 channels), little-endian (scale -1), rows stored BOTTOM to top as PFM requires. The
// input is row-major with row 0 the TOP row (the G-buffer layout); the writer flips.

#include <filesystem>
#include <span>
#include <vector>

#include "core/status.h"

namespace st {

std::vector<std::uint8_t> EncodePfm(int width, int height, int channels,
                                    std::span<const float> top_down_pixels);
Status WritePfm(const std::filesystem::path& path, int width, int height, int channels,
                std::span<const float> top_down_pixels);

struct FloatImage {
  int width = 0, height = 0, channels = 1;
  std::vector<float> pixels;  // row 0 = top
};
// Reads Pf/PF, either endianness, and flips to top-down. Code::kInvalidInput naming the file.
Result<FloatImage> ReadPfm(const std::filesystem::path& path);

}  // namespace st
