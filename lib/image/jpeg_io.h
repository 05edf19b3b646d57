#pragma once
// JPEG decoding with libjpeg-turbo (issue 21: baseColorTexture images of glTF assets are PNG
// or JPEG; why libjpeg-turbo: docs/dependencies.md). Baseline and progressive, grey or colour
// (CMYK refused); output 8-bit RGB. The dimensions are checked against a pixel budget before
// anything is allocated.

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "image/image.h"

namespace st {

// Code::kInvalidInput naming `name` when the bytes are not a JPEG libjpeg decodes, or the
// image has more than `max_pixels` pixels.
Result<Image8> DecodeJpeg(const std::vector<std::uint8_t>& bytes, const std::string& name,
                          std::uint64_t max_pixels = std::uint64_t{1} << 28);

}  // namespace st
