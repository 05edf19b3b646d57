// JPEG decoding (lib/image/jpeg_io.h, issue 21's JPEG textures): images written by libjpeg's own
// compressor decode back to their pixels; a third-party JPEG (Debian's assimp-testmodels) decodes
// to the size its SOF marker states (read here byte by byte, independently of libjpeg); damaged
// and oversized files are refused with the name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <jpeglib.h>

#include "image/jpeg_io.h"
#include "support/test_util.h"

namespace st {
namespace {

// A smooth colour field (JPEG's best case: quality 100 keeps it within a few levels).
Image8 Field(int w, int h) {
  Image8 im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.at(x, y);
      p[0] = std::uint8_t(255 * x / (w - 1));
      p[1] = std::uint8_t(255 * y / (h - 1));
      p[2] = std::uint8_t(64 + 128 * x * y / ((w - 1) * (h - 1)));
    }
  return im;
}

std::vector<std::uint8_t> EncodeWithLibjpeg(const Image8& im, int quality, bool grey) {
  jpeg_compress_struct c;
  jpeg_error_mgr err;
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = JDIMENSION(im.width);
  c.image_height = JDIMENSION(im.height);
  c.input_components = grey ? 1 : 3;
  c.in_color_space = grey ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  std::vector<std::uint8_t> row(std::size_t(im.width) * (grey ? 1 : 3));
  while (c.next_scanline < c.image_height) {
    const int y = int(c.next_scanline);
    for (int x = 0; x < im.width; ++x) {
      if (grey) row[x] = im.at(x, y)[0];
      else
        for (int ch = 0; ch < 3; ++ch) row[std::size_t(x) * 3 + ch] = im.at(x, y)[ch];
    }
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::vector<std::uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

int MaxDifference(const Image8& a, const Image8& b, bool grey) {
  int worst = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const int want = grey ? b.at(x, y)[0] : b.at(x, y)[ch];
        worst = std::max(worst, std::abs(int(a.at(x, y)[ch]) - want));
      }
  return worst;
}

TEST(JpegIo, LibjpegsOwnImagesDecodeToTheirPixels) {
  const Image8 src = Field(61, 37);  // odd sizes: partial MCUs on both axes
  for (bool grey : {false, true}) {
    const Result<Image8> im = DecodeJpeg(EncodeWithLibjpeg(src, 100, grey), "field.jpg");
    ASSERT_TRUE(im.ok()) << im.status().message();
    EXPECT_EQ(im->width, 61);
    EXPECT_EQ(im->height, 37);
    ASSERT_EQ(im->channels, 3);  // grey comes back as RGB
    EXPECT_LE(MaxDifference(*im, src, grey), grey ? 2 : 8) << (grey ? "grey" : "colour");
  }
  // Quality 30 still decodes near the field (a decoder that ignored the data would not).
  const Result<Image8> low = DecodeJpeg(EncodeWithLibjpeg(src, 30, false), "low.jpg");
  ASSERT_TRUE(low.ok());
  EXPECT_LE(MaxDifference(*low, src, false), 64);
}

// Width and height from the first SOFn marker, walking the segments by their lengths.
bool SofSize(const std::vector<std::uint8_t>& b, int* w, int* h) {
  std::size_t i = 2;
  while (i + 9 < b.size()) {
    if (b[i] != 0xFF) return false;
    const int m = b[i + 1];
    const std::size_t len = std::size_t(b[i + 2]) << 8 | b[i + 3];
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      *h = b[i + 5] << 8 | b[i + 6];
      *w = b[i + 7] << 8 | b[i + 8];
      return true;
    }
    i += 2 + len;
  }
  return false;
}

TEST(JpegIo, ThirdPartyJpegDecodesAtItsStatedSize) {
  const std::filesystem::path f = "/usr/share/assimp/models/Collada/duck_sample.jpg";
  if (!std::filesystem::exists(f)) {
    if (test::RunningInCi()) FAIL() << f << " missing: scripts/install-deps.sh installs assimp-testmodels";
    GTEST_SKIP() << f << " missing (Debian's assimp-testmodels)";
  }
  std::ifstream in(f, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  int w = 0, h = 0;
  ASSERT_TRUE(SofSize(bytes, &w, &h));
  const Result<Image8> im = DecodeJpeg(bytes, f.string());
  ASSERT_TRUE(im.ok()) << im.status().message();
  EXPECT_EQ(im->width, w);
  EXPECT_EQ(im->height, h);
  // Not a constant image: the decoder produced the picture, not a fill.
  int lo = 255, hi = 0;
  for (std::uint8_t v : im->pixels) lo = std::min(lo, int(v)), hi = std::max(hi, int(v));
  EXPECT_GT(hi - lo, 100);
}

TEST(JpegIo, DamagedAndOversizedFilesAreRefusedWithTheName) {
  std::vector<std::uint8_t> bytes = EncodeWithLibjpeg(Field(32, 32), 90, false);
  const Result<Image8> budget = DecodeJpeg(bytes, "big.jpg", 32 * 31);
  ASSERT_FALSE(budget.ok());
  EXPECT_NE(budget.status().message().find("big.jpg"), std::string::npos);
  const Result<Image8> none = DecodeJpeg({'n', 'o', 't', ' ', 'j', 'p', 'g'}, "text.jpg");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("text.jpg"), std::string::npos);
  // Cut inside the scan: refused with the name, or (libjpeg pads a premature end) decoded at
  // the stated size; never a crash or another size.
  bytes.resize(bytes.size() / 3);
  const Result<Image8> cut = DecodeJpeg(bytes, "cut.jpg");
  if (cut.ok()) {
    EXPECT_EQ(cut->width, 32);
    EXPECT_EQ(cut->height, 32);
  } else {
    EXPECT_NE(cut.status().message().find("cut.jpg"), std::string::npos);
  }
}

}  // namespace
}  // namespace st
