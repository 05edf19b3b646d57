// JPEG decoding with libjpeg-turbo. See jpeg_io.h.
#include "image/jpeg_io.h"

// jpeglib.h needs FILE and size_t declared before it.
// clang-format off
#include <csetjmp>
#include <cstdio>

#include <jpeglib.h>
// clang-format on

namespace st {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void OnError(j_common_ptr info) {
  auto* e = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}

void OnMessage(j_common_ptr, int) {}  // warnings (corrupt-data notes) stay quiet

// Everything between setjmp and the end lives in plain C state: no destructor is skipped by
// the longjmp (the output vector is sized only after the header passed), and no C++ string is
// built here (a string's locals may be clobbered by the longjmp: GCC's -Wclobbered): the
// failure's text goes into `error`, a fixed buffer.
bool Decode(const std::vector<std::uint8_t>& bytes, std::uint64_t max_pixels, Image8* out,
            char (&error)[JMSG_LENGTH_MAX]) {
  jpeg_decompress_struct info;
  ErrorManager err;
  info.err = jpeg_std_error(&err.base);
  err.base.error_exit = OnError;
  err.base.emit_message = OnMessage;
  err.message[0] = '\0';
  if (setjmp(err.jump)) {
    std::snprintf(error, sizeof error, "%s", err.message);
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  if (info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK) {
    std::snprintf(error, sizeof error, "CMYK JPEG images are not supported");
    jpeg_destroy_decompress(&info);
    return false;
  }
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  const std::uint64_t w = info.output_width, h = info.output_height;
  if (w == 0 || h == 0 || w * h > max_pixels || info.output_components != 3) {
    std::snprintf(error, sizeof error, "%llu x %llu pixels: above the budget",
                  static_cast<unsigned long long>(w), static_cast<unsigned long long>(h));
    jpeg_destroy_decompress(&info);
    return false;
  }
  out->width = static_cast<int>(w);
  out->height = static_cast<int>(h);
  out->channels = 3;
  out->pixels.resize(w * h * 3);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = &out->pixels[static_cast<std::size_t>(info.output_scanline) * w * 3];
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

}  // namespace

Result<Image8> DecodeJpeg(const std::vector<std::uint8_t>& bytes, const std::string& name,
                          std::uint64_t max_pixels) {
  Image8 img;
  char error[JMSG_LENGTH_MAX] = {};
  if (bytes.size() < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8)
    return InvalidInput(name + ": not a JPEG image (no SOI marker): re-export the texture");
  if (!Decode(bytes, max_pixels, &img, error))
    return InvalidInput(name + ": JPEG image cannot be decoded (" + std::string(error) +
                        "): re-export the texture as PNG or baseline JPEG");
  return img;
}

}  // namespace st
