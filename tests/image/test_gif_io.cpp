// Animated GIF: decoded back by giflib, frames, sizes and colours survive quantization.
#include <gtest/gtest.h>

#include <cstdlib>

#include "image/gif_io.h"

namespace st {
namespace {

Image8 Solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image8 im(w, h, 3);
  for (size_t p = 0; p < size_t(w) * h; ++p) {
    im.pixels[p * 3] = r;
    im.pixels[p * 3 + 1] = g;
    im.pixels[p * 3 + 2] = b;
  }
  return im;
}

// A horizontal grey ramp with a red square: more colours than a toon frame has.
Image8 Ramp(int w, int h) {
  Image8 im(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.at(x, y);
      const std::uint8_t v = std::uint8_t(255 * x / (w - 1));
      const bool square = x > w / 4 && x < w / 2 && y > h / 4 && y < h / 2;
      p[0] = square ? 220 : v;
      p[1] = square ? 20 : v;
      p[2] = square ? 30 : v;
    }
  return im;
}

TEST(GifIo, RoundTripsFramesAndColours) {
  const std::vector<Image8> frames = {Solid(40, 30, 255, 0, 0), Solid(40, 30, 0, 128, 255),
                                      Ramp(40, 30)};
  auto bytes = EncodeAnimatedGif(frames, {});
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  ASSERT_GT(bytes->size(), 6u);
  EXPECT_EQ(std::string(bytes->begin(), bytes->begin() + 6), "GIF89a");
  auto back = DecodeGifFrames(*bytes, "t.gif");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 3u);
  int worst = 0;
  for (size_t f = 0; f < 3; ++f) {
    ASSERT_EQ((*back)[f].width, 40);
    ASSERT_EQ((*back)[f].height, 30);
    for (size_t i = 0; i < frames[f].pixels.size(); ++i)
      worst = std::max(worst, std::abs(int(frames[f].pixels[i]) - int((*back)[f].pixels[i])));
  }
  // ≤ 256 distinct colours in all: the exact palette, every pixel back as it was.
  EXPECT_EQ(worst, 0);
}

TEST(GifIo, QuantizesWhenThereAreMoreThan256Colours) {
  Image8 im(64, 64, 3);  // 4096 distinct colours
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = im.at(x, y);
      p[0] = std::uint8_t(x * 4);
      p[1] = std::uint8_t(y * 4);
      p[2] = std::uint8_t(128);
    }
  auto bytes = EncodeAnimatedGif({im}, {});
  ASSERT_TRUE(bytes.ok());
  auto back = DecodeGifFrames(*bytes, "q.gif");
  ASSERT_TRUE(back.ok());
  double err = 0;
  for (size_t i = 0; i < im.pixels.size(); ++i)
    err += std::abs(int(im.pixels[i]) - int((*back)[0].pixels[i]));
  EXPECT_LT(err / im.pixels.size(), 6.0);  // mean absolute error per channel, 0..255
}

TEST(GifIo, HasTheLoopExtensionAndFrameDelay) {
  GifOptions o;
  o.delay_cs = 7;
  auto bytes = EncodeAnimatedGif({Solid(4, 4, 1, 2, 3), Solid(4, 4, 9, 9, 9)}, o);
  ASSERT_TRUE(bytes.ok());
  const std::string s(bytes->begin(), bytes->end());
  EXPECT_NE(s.find("NETSCAPE2.0"), std::string::npos);
  // Graphics Control Extension: 0x21 0xF9 0x04 flags delay_lo delay_hi.
  const std::string gce = std::string("\x21\xF9\x04\x04\x07\x00", 6);
  EXPECT_NE(s.find(gce), std::string::npos);
}

TEST(GifIo, SameFramesSameBytes) {
  const std::vector<Image8> frames = {Ramp(32, 16), Solid(32, 16, 5, 6, 7)};
  EXPECT_EQ(*EncodeAnimatedGif(frames, {}), *EncodeAnimatedGif(frames, {}));
}

TEST(GifIo, RefusesEmptyOrMixedFrames) {
  EXPECT_FALSE(EncodeAnimatedGif({}, {}).ok());
  EXPECT_FALSE(EncodeAnimatedGif({Solid(4, 4, 0, 0, 0), Solid(5, 4, 0, 0, 0)}, {}).ok());
  EXPECT_FALSE(DecodeGifFrames({'G', 'I', 'F', '8', '9', 'a', 1}, "bad.gif").ok());
}

}  // namespace
}  // namespace st
