// Stereo-matcher depth model (issue 23): the true-disparity formula against rendered
// G-buffers of both eyes, the matcher on textured and toon-shaded renders, determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "depth/stereo_matcher.h"
#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "image/png_io.h"
#include "support/shapes.h"
#include "support/stereo_sphere.h"

namespace st {
namespace {

// The wide-ipd sphere (support/stereo_sphere.h): disparities of several pixels, both signs.
using Scene = test::StereoSphere;

// Grey image of a G-buffer: a procedural colour of each pixel's world position (a sum of
// sines of moderate frequency, no aliasing at the limb: texture fixed to the surface, so both eyes
// see the same pattern), or a two-tone toon rule with a light at `light`. Background white.
Image8 Shade(const GBuffer& g, bool textured, const Eigen::Vector3d& light = {0, 0, 4}) {
  Image8 img(g.width, g.height, 1);
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) {
      img.pixels[i] = 255;
      continue;
    }
    const Eigen::Vector3d p = g.position[i].cast<double>();
    if (textured) {
      const double v = std::sin(31 * p.x()) * std::sin(27 * p.y()) * std::sin(23 * p.z() + 1) +
                       0.5 * std::sin(41 * p.x() + 17 * p.y());
      img.pixels[i] = static_cast<std::uint8_t>(std::clamp(128 + 80 * v, 0.0, 254.0));
    } else {
      const double ln = (light - p).normalized().dot(g.normal[i].cast<double>());
      img.pixels[i] = ln > 0.8 ? 199 : 91;
    }
  }
  return img;
}

TEST(StereoDisparity, FormulaMatchesTheRenderedRightEye) {
  // For every left object pixel away from the silhouette, the right-eye pixel at x − d(z)
  // must show the same surface point (within the pixel's footprint); the formula with the
  // wrong sign or without the convergence term must not.
  const int size = 256;
  Scene s(size, 0.4);
  const double px = 2 * s.left.depth[size / 2 * size + size / 2] * std::tan(20 * M_PI / 180) / size;
  double dmin = 1e9, dmax = -1e9;
  auto share_matching = [&](auto disparity) {
    std::size_t tested = 0, ok = 0;
    dmin = 1e9, dmax = -1e9;
    for (int y = 8; y < size - 8; ++y)
      for (int x = 8; x < size - 8; ++x) {
        const std::size_t i = std::size_t(y) * size + x;
        if (!s.left.covered(i)) continue;
        const Eigen::Vector3f n = s.left.normal[i];
        if (n.z() < 0.6) continue;  // facing both eyes, far from the silhouette
        const double d = disparity(s.left.depth[i]);
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
        const int xr = static_cast<int>(std::lround(x - d));
        ++tested;
        if (xr < 0 || xr >= size || !s.right.covered(std::size_t(y) * size + xr)) continue;
        const double dist =
            (s.right.position[std::size_t(y) * size + xr] - s.left.position[i]).norm();
        ok += dist < 0.8 * px / n.z();
      }
    EXPECT_GT(tested, 5000u);
    return double(ok) / double(tested);
  };
  EXPECT_GT(share_matching([&](double z) { return StereoDisparityPx(s.rig, size, z); }), 0.98);
  EXPECT_LT(dmin, -1.0);  // both signs, several pixels
  EXPECT_GT(dmax, 2.0);
  EXPECT_LT(share_matching([&](double z) { return -StereoDisparityPx(s.rig, size, z); }), 0.3);
  const double f = 0.5 * size / std::tan(20 * M_PI / 180);
  EXPECT_LT(share_matching([&](double z) { return f * s.rig.ipd / z; }), 0.3);
}

StereoMatchScore Match(const Scene& s, const Image8& l, const Image8& r,
                       StereoMatchField* f = nullptr, const StereoMatcherOptions& o = {}) {
  StereoPair p{&l, &r, s.left.depth, s.right.depth};
  return MatchStereo(p, s.rig, o, f);
}

TEST(StereoMatcher, RecoversTheDisparityOfATexturedSphere) {
  Scene s(256, 0.4);
  const Image8 l = Shade(s.left, true), r = Shade(s.right, true);
  StereoMatchField f;
  const StereoMatchScore m = Match(s, l, r, &f);
  if (const char* dbg = std::getenv("STEREO_DEBUG")) {
    WritePng(std::string(dbg) + "_err.png", StereoErrorImage(f));
    WritePng(std::string(dbg) + "_l.png", l);
    WritePng(std::string(dbg) + "_r.png", r);
    fprintf(stderr, "rmse %g within %g missing %g range %g..%g search %d+%d\n", m.rmse_px,
            m.within_1px, m.missing, m.disparity_min, m.disparity_max, m.search_min,
            m.search_count);
  }
  EXPECT_GT(m.scored_pixels, 20000u);
  EXPECT_LT(m.disparity_min, -1.5);
  EXPECT_GT(m.disparity_max, 2.0);
  EXPECT_LT(m.rmse_px, 0.3);  // measured 0.09
  EXPECT_GT(m.within_1px, 0.98);
  EXPECT_LT(m.missing, 0.01);
  EXPECT_NEAR(m.rmse_normalized, m.rmse_px / (m.disparity_max - m.disparity_min), 1e-12);
  EXPECT_LE(m.search_min, std::floor(m.disparity_min));
  EXPECT_EQ(m.search_count % 16, 0);
  // Field agrees with the score.
  std::size_t scored = 0;
  for (std::size_t i = 0; i < f.scored.size(); ++i) scored += f.scored[i];
  EXPECT_EQ(scored, m.scored_pixels);
}

TEST(StereoMatcher, UnrelatedImagesScoreBadly) {
  Scene s(256, 0.4);
  const Image8 l = Shade(s.left, true);
  // The right image of a different texture: no consistent match.
  Image8 r = Shade(s.right, true);
  for (std::size_t i = 0; i < r.pixels.size(); ++i)
    if (r.pixels[i] != 255)
      r.pixels[i] = static_cast<std::uint8_t>((r.pixels[i] * 37 + i * 11) % 250);
  const StereoMatchScore m = Match(s, l, r);
  EXPECT_GT(m.rmse_px, 1.5);
  EXPECT_LT(m.within_1px, 0.5);
}

TEST(StereoMatcher, FlatToonShadingRecoversLessThanTexture) {
  // Two tones give the matcher only the tone boundary: a larger error than the texture.
  Scene s(256, 0.4);
  const StereoMatchScore tex = Match(s, Shade(s.left, true), Shade(s.right, true));
  const StereoMatchScore toon = Match(s, Shade(s.left, false), Shade(s.right, false));
  EXPECT_GT(toon.rmse_px, 1.5 * tex.rmse_px);
  EXPECT_LT(toon.within_1px, tex.within_1px);
}

TEST(StereoMatcher, IdenticalForAnyThreadCount) {
  Scene s(192, 0.4);
  const Image8 l0 = Shade(s.left, true), r0 = Shade(s.right, true);
  const Image8 l1 = Shade(s.left, false), r1 = Shade(s.right, false);
  const StereoPair pairs[] = {{&l0, &r0, s.left.depth, s.right.depth},
                              {&l1, &r1, s.left.depth, s.right.depth},
                              {&l0, &r1, s.left.depth, s.right.depth}};
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = MatchStereoBatch(pairs, s.rig);
  omp_set_num_threads(2);
  const auto two = MatchStereoBatch(pairs, s.rig);
  omp_set_num_threads(saved);
  for (int k = 0; k < 3; ++k) {
    const StereoMatchScore direct = MatchStereo(pairs[k], s.rig);
    EXPECT_EQ(one[k].rmse_px, two[k].rmse_px);
    EXPECT_EQ(one[k].within_1px, two[k].within_1px);
    EXPECT_EQ(one[k].rmse_px, direct.rmse_px);
    EXPECT_EQ(one[k].scored_pixels, direct.scored_pixels);
  }
}

TEST(StereoMatcher, EmptyAndInvalidInput) {
  Image8 a(32, 32, 1);
  std::fill(a.pixels.begin(), a.pixels.end(), 255);
  std::vector<float> z(32 * 32, 0.f);
  StereoRig rig;
  rig.ipd = 0.1;
  const StereoMatchScore m = MatchStereo({&a, &a, z, z}, rig);
  EXPECT_EQ(m.scored_pixels, 0u);
  EXPECT_EQ(m.rmse_px, 0);
  StereoMatcherOptions o;
  o.block_size = 4;
  EXPECT_FALSE(ValidateStereoMatcherOptions(o).empty());
  EXPECT_TRUE(ValidateStereoMatcherOptions({}).empty());
}

}  // namespace
}  // namespace st
