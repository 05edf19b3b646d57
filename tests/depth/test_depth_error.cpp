// Feature pixels, perceived-depth error and its MSE, adaptive threshold (lib/depth).
#include <gtest/gtest.h>

#include <cmath>

#include "depth/adaptive_threshold.h"
#include "depth/depth_error.h"
#include "support/shapes.h"

namespace st {
namespace {

Image8 Filled(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image8 img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y)[0] = r;
      img.at(x, y)[1] = g;
      img.at(x, y)[2] = b;
    }
  return img;
}

TEST(FeaturePixels, OnlyHorizontalColourChanges) {
  const int w = 20, h = 20;
  Image8 img = Filled(w, h, 200, 200, 200);
  // Right half dark (a vertical boundary at x = 10), bottom quarter blue (a horizontal one).
  for (int y = 0; y < h; ++y)
    for (int x = 10; x < w; ++x) img.at(x, y)[0] = 50;
  for (int y = 15; y < h; ++y)
    for (int x = 0; x < 10; ++x) img.at(x, y)[2] = 255;
  std::vector<std::uint8_t> object(w * h, 1);
  const auto f = FindFeaturePixels(img, object);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool expect = x == 9 || x == 10;  // the horizontal boundary at y = 15 gives none
      EXPECT_EQ(f[y * w + x], expect) << x << "," << y;
    }
  // Background neighbours make silhouette features, unless switched off (then colours decide;
  // here the background has the object's colour).
  std::vector<std::uint8_t> obj2(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 2; x < 8; ++x) obj2[y * w + x] = 1;
  const auto f2 = FindFeaturePixels(img, obj2);
  EXPECT_EQ(f2[5 * w + 2], 1);
  EXPECT_EQ(f2[5 * w + 7], 1);
  EXPECT_EQ(f2[5 * w + 5], 0);
  EXPECT_EQ(f2[5 * w + 1], 0);  // background is never a feature
  FeatureOptions off;
  off.background_is_feature = false;
  EXPECT_EQ(FindFeaturePixels(img, obj2, off)[5 * w + 2], 0);
}

// A strip whose depth rises linearly in x, features only at its two ends: every pixel is
// perceived at the depth of the nearer end.
TEST(DepthError, LinearRampBetweenTwoFeatureColumns) {
  const int w = 120, h = 6, x0 = 10, x1 = 109;  // object columns x0..x1
  std::vector<std::uint8_t> object(w * h, 0), feature(w * h, 0);
  std::vector<float> depth(w * h, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = x0; x <= x1; ++x) {
      object[y * w + x] = 1;
      depth[y * w + x] = 2.0f + 0.5f * (x - x0);
      feature[y * w + x] = x == x0 || x == x1;
    }
  const DepthErrorField f = ComputeDepthError(w, h, depth, object, feature);
  EXPECT_EQ(f.object_pixels, std::size_t(h * (x1 - x0 + 1)));
  EXPECT_EQ(f.feature_pixels, std::size_t(2 * h));
  double sum = 0;
  for (int x = x0; x <= x1; ++x) {
    const int near = (x - x0 <= x1 - x) ? x0 : x1;
    const double e = 0.5 * (near - x);
    EXPECT_FLOAT_EQ(f.error[3 * w + x], static_cast<float>(e)) << x;
    sum += e * e;
  }
  const double mse = sum / (x1 - x0 + 1);
  const double range = 0.5 * (x1 - x0);
  EXPECT_NEAR(f.mse, mse, 1e-9 * mse);
  EXPECT_NEAR(f.normalized_mse, mse / (range * range), 1e-9);
  EXPECT_DOUBLE_EQ(f.depth_min, 2.0);
  EXPECT_DOUBLE_EQ(f.max_abs_error, 0.5 * 49);
  EXPECT_EQ(f.error[3 * w + 5], 0.f);  // background
  // Debug images: the right size, background grey, zero error white, positive error blue.
  const Image8 img = DepthErrorImage(f, object);
  EXPECT_EQ(img.width, w);
  EXPECT_EQ(img.at(5, 3)[0], 40);
  EXPECT_EQ(img.at(x0, 3)[0], 255);
  const Image8 fi = FeatureImage(w, h, object, feature);
  EXPECT_EQ(fi.pixels[3 * w + x0], 0);
  EXPECT_EQ(fi.pixels[3 * w + x0 + 1], 255);
}

// The adaptive threshold lowers the threshold only where the error is large, monotonically,
// and leaves hidden vertices alone.
TEST(AdaptiveThreshold, MonotoneInTheLocalError) {
  // Camera at the origin looking down -z, 90° field of view, square 100x100 image:
  // a point (x, y, -1) lands on pixel ((x + 1)·50, (1 − y)·50).
  const int w = 100, h = 100;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  const double n = 0.1, fa = 10;
  proj(0, 0) = 1;
  proj(1, 1) = 1;
  proj(2, 2) = -(fa + n) / (fa - n);
  proj(2, 3) = -2 * fa * n / (fa - n);
  proj(3, 2) = -1;
  std::vector<std::uint8_t> object(w * h, 1);
  std::vector<float> depth(w * h, 1.0f);
  depth[0] = 0.5f;  // depth range 0.5
  DepthErrorField f;
  f.width = w;
  f.height = h;
  f.error.assign(w * h, 0.f);
  f.depth_min = 0.5;
  f.depth_max = 1.0;
  // Error grows with x: |e| = 0.5 · x / 99.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.error[y * w + x] = (x % 2 ? 1 : -1) * 0.5f * x / 99.f;
  Mesh m;
  for (double x : {-0.8, -0.2, 0.3, 0.9}) m.positions.push_back(Eigen::Vector3d(x, 0.1, -1.0));
  m.positions.push_back(Eigen::Vector3d(0.5, 0.5, -3.0));  // behind the surface: hidden
  AdaptiveThresholdOptions o;
  o.threshold = 0.1;
  o.strength = 10;
  const AdaptiveThreshold a = ComputeAdaptiveThreshold(m, f, depth, object, view, proj, o);
  ASSERT_EQ(a.vertex_threshold.size(), 5u);
  EXPECT_EQ(a.vertices_visible, 4u);
  for (int v = 1; v < 4; ++v) EXPECT_LT(a.vertex_threshold[v], a.vertex_threshold[v - 1]);
  EXPECT_EQ(a.vertex_threshold[4], 0.1);
  // The documented function at vertex 3 (pixel x = 95, window 93..97): ê = mean|e| / range.
  double mean = 0;
  for (int x = 93; x <= 97; ++x) mean += 0.5 * x / 99.0 / 5.0;
  EXPECT_NEAR(a.vertex_threshold[3], 0.1 / (1 + 10 * mean / 0.5), 1e-6);
  o.strength = 0;
  const AdaptiveThreshold u = ComputeAdaptiveThreshold(m, f, depth, object, view, proj, o);
  for (double t : u.vertex_threshold) EXPECT_EQ(t, 0.1);
  EXPECT_EQ(u.vertices_lowered, 0u);
}

}  // namespace
}  // namespace st
