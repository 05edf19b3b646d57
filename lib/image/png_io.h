#pragma once
// PNG encode/decode with libpng (debug images of every stage). 8 bits per channel,
// no interlacing, no timestamps or text chunks, fixed zlib level: the same image gives the
// same bytes on every run.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/status.h"
#include "image/image.h"

namespace st {

// Encodes `image` (1..4 channels) as PNG bytes. Asserts a valid image.
std::vector<std::uint8_t> EncodePng(const Image8& image);
// Encodes and writes through WriteFileAtomic (Code::kOutput on failure).
Status WritePng(const std::filesystem::path& path, const Image8& image);
// Decodes any PNG libpng reads into 8-bit grey/grey+alpha/RGB/RGBA (palette expanded to RGB,
// 16-bit stripped to 8, tRNS expanded to alpha). Code::kInvalidInput naming the file.
Result<Image8> DecodePng(const std::vector<std::uint8_t>& bytes, const std::string& name);
Result<Image8> ReadPng(const std::filesystem::path& path);

}  // namespace st
