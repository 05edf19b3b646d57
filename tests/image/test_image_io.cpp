#include <gtest/gtest.h>

#include <cstring>

#include "image/pfm_io.h"
#include "image/png_io.h"
#include "support/test_util.h"

namespace st {
namespace {

TEST(Png, RoundTripsEveryChannelCount) {
  auto dir = test::MakeTempDir("png");
  for (int c = 1; c <= 4; ++c) {
    Image8 img(7, 5, c);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = std::uint8_t(i * 37 + c);
    const auto path = dir / ("img" + std::to_string(c) + ".png");
    ASSERT_TRUE(WritePng(path, img).ok());
    Result<Image8> back = ReadPng(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->width, 7);
    EXPECT_EQ(back->height, 5);
    EXPECT_EQ(back->channels, c);
    EXPECT_EQ(back->pixels, img.pixels);
    EXPECT_EQ(EncodePng(img), EncodePng(img));  // deterministic bytes
  }
  std::filesystem::remove_all(dir);
}

TEST(Png, RejectsNonPng) {
  Result<Image8> r = DecodePng({'n', 'o', 't', ' ', 'a', ' ', 'p', 'n', 'g'}, "x.png");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Code::kInvalidInput);
  EXPECT_NE(r.status().message().find("x.png"), std::string::npos);
}

TEST(Pfm, StoresRowsBottomToTopAndRoundTrips) {
  const std::vector<float> px = {1, 2, 3, 4, 5, 6};  // 3 × 2, row 0 = top = {1,2,3}
  const std::vector<std::uint8_t> bytes = EncodePfm(3, 2, 1, px);
  const std::string header = "Pf\n3 2\n-1.0\n";
  ASSERT_EQ(std::string(bytes.begin(), bytes.begin() + header.size()), header);
  float first;
  std::memcpy(&first, bytes.data() + header.size(), 4);
  EXPECT_EQ(first, 4.f);  // the file starts with the bottom row
  auto dir = test::MakeTempDir("pfm");
  ASSERT_TRUE(WritePfm(dir / "d.pfm", 3, 2, 1, px).ok());
  Result<FloatImage> back = ReadPfm(dir / "d.pfm");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->pixels, px);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
