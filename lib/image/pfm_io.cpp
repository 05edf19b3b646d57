#include "image/pfm_io.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "core/atomic_file.h"

namespace st {

std::vector<std::uint8_t> EncodePfm(int width, int height, int channels,
                                    std::span<const float> px) {
  assert(channels == 1 || channels == 3);
  assert(px.size() == std::size_t(width) * height * channels);
  static_assert(std::endian::native == std::endian::little, "PFM writer assumes little-endian");
  const std::string header = std::string(channels == 1 ? "Pf" : "PF") + "\n" +
                             std::to_string(width) + " " + std::to_string(height) + "\n-1.0\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  const std::size_t row_bytes = std::size_t(width) * channels * sizeof(float);
  out.resize(header.size() + row_bytes * height);
  for (int y = 0; y < height; ++y) {  // PFM rows go bottom to top
    const float* src = px.data() + std::size_t(height - 1 - y) * width * channels;
    std::memcpy(out.data() + header.size() + y * row_bytes, src, row_bytes);
  }
  return out;
}

Status WritePfm(const std::filesystem::path& path, int width, int height, int channels,
                std::span<const float> px) {
  return WriteFileAtomic(path, EncodePfm(width, height, channels, px));
}

Result<FloatImage> ReadPfm(const std::filesystem::path& path) {
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  const std::string& s = *bytes;
  std::istringstream in(s);
  std::string magic;
  FloatImage img;
  double scale = 0;
  in >> magic >> img.width >> img.height >> scale;
  if (!in || (magic != "Pf" && magic != "PF") || img.width <= 0 || img.height <= 0 || scale == 0)
    return InvalidInput(path.string() + ": not a PFM file (expected 'Pf' or 'PF', size, scale)");
  in.get();  // the single whitespace byte after the scale
  img.channels = magic == "Pf" ? 1 : 3;
  const std::size_t n = std::size_t(img.width) * img.height * img.channels;
  const std::size_t offset = std::size_t(in.tellg());
  if (s.size() < offset + n * 4) return InvalidInput(path.string() + ": PFM data is truncated");
  img.pixels.resize(n);
  const bool swap = (scale > 0) != (std::endian::native == std::endian::big);
  const std::size_t row = std::size_t(img.width) * img.channels;
  for (int y = 0; y < img.height; ++y) {
    for (std::size_t k = 0; k < row; ++k) {
      std::uint32_t u;
      std::memcpy(&u, s.data() + offset + (std::size_t(y) * row + k) * 4, 4);
      if (swap) u = __builtin_bswap32(u);
      std::memcpy(&img.pixels[std::size_t(img.height - 1 - y) * row + k], &u, 4);
    }
  }
  return img;
}

}  // namespace st
