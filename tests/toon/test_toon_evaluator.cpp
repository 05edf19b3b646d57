// The toon evaluator (lib/toon/toon_evaluator.h) against references computed here by hand:
// a unit quad seen head-on with a linear offset field, whose bright share with offsets is
// known in closed form (what `verify` relies on to re-measure a bake's ratios); the in-range
// share's convention; the feature mask against lib/depth's FindFeaturePixels of the toon
// image; the light stage's counts against the evaluator's (one rule); thread invariance.
#include <gtest/gtest.h>

#include <cmath>

#include "core/parallel.h"
#include "depth/depth_error.h"
#include "light/light_problem.h"
#include "support/cpu_gbuffer.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

// Unit quad in z = 0, vertices (0,0) (1,0) (1,1) (0,1), split along the diagonal; an n×n
// G-buffer looking down −z whose pixel centers are (u, v) = ((x+½)/n, 1 − (y+½)/n); segment
// 0 = the upper half of the rows, segment 1 = the lower half.
struct QuadScene {
  Mesh mesh;
  GBuffer g;
  Segmentation seg;
  explicit QuadScene(int n) {
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    g.Resize(n, n);
    g.eye = Eigen::Vector3d(0.5, 0.5, 5);
    seg.width = seg.height = n;
    seg.label.assign(g.pixel_count(), -1);
    seg.sizes = {0, 0};
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * n + x;
        const float u = (x + 0.5f) / n, v = 1.0f - (y + 0.5f) / n;
        g.position[i] = Eigen::Vector3f(u, v, 0);
        g.normal[i] = Eigen::Vector3f(0, 0, 1);
        g.depth[i] = 5;
        g.triangle[i] = u >= v ? 0 : 1;
        seg.label[i] = y < n / 2 ? 0 : 1;
        ++seg.sizes[seg.label[i]];
      }
  }
  double U(std::size_t i) const { return g.position[i].x(); }
};

// Far above the quad's center: L·N is 1 to within 1e-6 everywhere.
const Eigen::Vector3d kHighLight(0.5, 0.5, 1e3);

TEST(ToonEvaluator, RatiosWithOffsetsMatchTheLinearFieldByHand) {
  const QuadScene q(32);
  const ToonEvaluator ev(q.mesh, q.g, q.seg, ToonParams{});
  ASSERT_TRUE(ev.has_triangles());
  // O_v = −x_v: interpolated, O(p) = −u exactly (linear over each triangle).
  const std::vector<double> offsets = {0, -1, -1, 0};
  for (double a : {0.0, 0.25, 0.6, 0.9}) {
    // bright ⇔ 1 − a·u > 0.5 ⇔ u < 0.5 / a: count the pixel centers per segment.
    std::vector<std::int64_t> want(2, 0);
    for (std::size_t i = 0; i < q.g.pixel_count(); ++i)
      if (a == 0 || q.U(i) < 0.5 / a) ++want[q.seg.label[i]];
    const ToonRatios r = ev.Ratios(kHighLight, offsets, a);
    ASSERT_EQ(r.bright.size(), 2u);
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(r.bright[s], want[s]) << "a " << a << " segment " << s;
      EXPECT_DOUBLE_EQ(r.ratio[s], double(want[s]) / q.seg.sizes[s]);
    }
  }
  // a = 0.6: u < 0.8333 → 27 of 32 columns bright; the in-range share is 0 (0.84 > 0.625).
  EXPECT_EQ(ev.Ratios(kHighLight, offsets, 0.6).bright[0], 27 * 16);
  EXPECT_EQ(ev.InRange(ev.Ratios(kHighLight, offsets, 0.6).ratio), 0.0);
  // a = 0.9: u < 0.5556 → 18 of 32 columns, 0.5625: both segments in range.
  EXPECT_EQ(ev.InRange(ev.Ratios(kHighLight, offsets, 0.9).ratio), 1.0);
}

// verify's precision band (lib/render verify_baked.cpp): one evaluator, its threshold moved
// by a shift, counts what the linear field gives by hand and what an evaluator built with the
// moved threshold counts; Shade (a dot pass, then a scatter) marks the same pixels bright.
TEST(ToonEvaluator, ThresholdShiftCountsAsAnEvaluatorWithThatThreshold) {
  const QuadScene q(32);
  const ToonEvaluator ev(q.mesh, q.g, q.seg, ToonParams{});
  const std::vector<double> offsets = {0, -1, -1, 0};  // O(p) = −u
  const double a = 0.6;
  std::vector<float> dot, term;
  ev.Dots(kHighLight, &dot);
  ev.OffsetTerms(offsets, a, &term);
  // bright ⇔ 1 − a·u > 0.5 + shift ⇔ u < (0.5 − shift) / a: 32, 27, 24, 16 of 32 columns.
  const std::vector<std::pair<double, int>> cases = {{-0.1, 32}, {0, 27}, {0.05, 24}, {0.2, 16}};
  for (const auto& [shift, columns] : cases) {
    const ToonRatios r = ev.RatiosFrom(dot, term, shift);
    ToonParams moved;
    moved.threshold += shift;
    const ToonRatios want = ToonEvaluator(q.mesh, q.g, q.seg, moved).Ratios(kHighLight, offsets, a);
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(r.bright[s], columns * 16) << "shift " << shift << " segment " << s;
      EXPECT_EQ(r.bright[s], want.bright[s]) << "shift " << shift << " segment " << s;
    }
  }
  const std::vector<std::uint8_t> shade = ev.Shade(kHighLight, offsets, a);
  for (std::size_t i = 0; i < q.g.pixel_count(); ++i) {
    const auto want = q.U(i) < 0.5 / a ? ToonShade::kBright : ToonShade::kDark;
    ASSERT_EQ(shade[i], static_cast<std::uint8_t>(want)) << "pixel " << i;
  }
}

TEST(ToonEvaluator, OffsetsInterpolateOverEachPixelsOwnTriangle) {
  const QuadScene q(16);
  const ToonEvaluator ev(q.mesh, q.g, q.seg, ToonParams{});
  // Only vertex 1 (1, 0) carries an offset: it belongs to triangle 0 alone, where its weight
  // is the barycentric u − v; triangle 1's pixels see 0.
  const std::vector<double> offsets = {0, 1, 0, 0};
  for (std::int64_t k = 0; k < ev.samples(); ++k) {
    const std::size_t i = ev.pixel(k);
    const double u = q.g.position[i].x(), v = q.g.position[i].y();
    const double want = u >= v ? u - v : 0.0;
    EXPECT_NEAR(ev.Offset(k, offsets), want, 1e-6) << "pixel " << i;
  }
}

TEST(ToonEvaluator, InRangeShareCountsSegmentsWithPixelsAndIsZeroWithoutAny) {
  const ToonParams p;
  const std::vector<double> ratio = {0.5, 0.9, 0.0, 0.4};
  const std::vector<std::int64_t> pixels = {10, 10, 0, 3};
  EXPECT_DOUBLE_EQ(InRangeShare(ratio, pixels, p), 2.0 / 3.0);  // the empty segment is skipped
  EXPECT_EQ(InRangeShare({}, {}, p), 0.0);
  const std::vector<std::int64_t> none = {0, 0, 0, 0};
  EXPECT_EQ(InRangeShare(ratio, none, p), 0.0);
  ToonParams edge;  // both ends belong to the range
  EXPECT_TRUE(RatioInRange(edge.ratio_lo, edge));
  EXPECT_TRUE(RatioInRange(edge.ratio_hi, edge));
}

TEST(ToonEvaluator, FeatureMaskIsFindFeaturePixelsOfTheToonImage) {
  const test::CpuScene s = test::DentedSphereScene(128);
  const ToonEvaluator ev(Mesh{}, s.gbuffer, s.segmentation, ToonParams{});
  for (const Eigen::Vector3d& light :
       {Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(2, 1, 1.5), Eigen::Vector3d(-3, 0.5, 0.2)}) {
    const std::vector<std::uint8_t> shade = ev.Shade(light, {}, 0.0);
    const Image8 img = ev.ToonImage(shade);
    const std::vector<std::uint8_t> want = FindFeaturePixels(img, ev.object());
    const std::vector<std::uint8_t> got = ev.FeatureMask(shade);
    ASSERT_EQ(got.size(), want.size());
    std::size_t features = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i], want[i]) << "pixel " << i;
      features += got[i];
    }
    EXPECT_GT(features, 100u);  // the silhouette at least
    // Bright pixels carry the bright colour, dark ones the dark colour (value·255 rounded).
    for (std::size_t i = 0; i < shade.size(); ++i)
      if (shade[i] == static_cast<std::uint8_t>(ToonShade::kDark)) {
        EXPECT_EQ(img.pixels[3 * i], 89);  // 0.35 · 255 = 89.25
      }
  }
}

TEST(ToonEvaluator, LightProblemCountsAreTheEvaluatorsRatios) {
  const test::CpuScene s = test::DentedSphereScene(128);
  ToonParams t;
  t.threshold = 0.3;
  const ToonEvaluator ev(Mesh{}, s.gbuffer, s.segmentation, t);
  const LightProblem p(ev);
  for (const Eigen::Vector3d& light : {Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1.5, 2, 1)}) {
    LightEvaluation e;
    p.Evaluate(light, &e, true);
    SmoothLightEvaluation se;
    p.EvaluateSmooth(light, 0.1, &se, true);
    const ToonRatios r = ev.Ratios(light, {}, 0.0);
    EXPECT_EQ(e.bright, r.bright);
    EXPECT_EQ(se.bright, r.bright);
  }
}

// Depth measures the nearest-feature model on the object's bounding box (speed); its field
// must be ComputeDepthError's on the whole image, label for label and bit for bit.
TEST(ToonEvaluator, DepthFieldIsTheWholeImageNearestFeatureField) {
  const test::CpuScene s = test::DentedSphereScene(128);
  const ToonEvaluator ev(Mesh{}, s.gbuffer, s.segmentation, ToonParams{});
  ASSERT_EQ(ev.object()[0], 0);  // the box is smaller than the image: the crop is exercised
  for (const Eigen::Vector3d& light : {Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(-3, 0.5, 0.2)}) {
    const std::vector<std::uint8_t> feature = ev.FeatureMask(ev.Shade(light, {}, 0.0));
    const DepthErrorField want =
        ComputeDepthError(ev.width(), ev.height(), ev.depth(), ev.object(), feature);
    DepthErrorField got;
    DepthScratch scratch;
    scratch.field = &got;
    const DepthMetrics m = ev.Depth(light, {}, 0.0, scratch);
    ASSERT_EQ(got.width, want.width);
    ASSERT_EQ(got.height, want.height);
    ASSERT_EQ(got.nearest, want.nearest);
    ASSERT_EQ(got.error, want.error);
    EXPECT_EQ(got.object_pixels, want.object_pixels);
    EXPECT_EQ(got.feature_pixels, want.feature_pixels);
    EXPECT_EQ(got.depth_min, want.depth_min);
    EXPECT_EQ(got.depth_max, want.depth_max);
    EXPECT_EQ(got.mse, want.mse);
    EXPECT_EQ(got.normalized_mse, want.normalized_mse);
    EXPECT_EQ(got.max_abs_error, want.max_abs_error);
    EXPECT_EQ(m.mse, want.normalized_mse);
    EXPECT_GT(want.feature_pixels, 100u);
  }
}

TEST(ToonEvaluator, BitIdenticalForAnyThreadCount) {
  const test::CpuScene s = test::DentedSphereScene(160);
  const ToonEvaluator ev(Mesh{}, s.gbuffer, s.segmentation, ToonParams{});
  const Eigen::Vector3d light(1.2, 0.8, 2.5);
  SetThreadCount(1);
  const ToonRatios r1 = ev.Ratios(light, {}, 0.0);
  const DepthMetrics d1 = ev.Depth(light, {}, 0.0);
  SetThreadCount(2);
  const ToonRatios r2 = ev.Ratios(light, {}, 0.0);
  const DepthMetrics d2 = ev.Depth(light, {}, 0.0);
  SetThreadCount(0);
  EXPECT_EQ(r1.bright, r2.bright);
  EXPECT_EQ(d1.mse, d2.mse);
  EXPECT_EQ(d1.mse_harmonic, d2.mse_harmonic);
  EXPECT_GT(d1.mse_harmonic, 0.0);
}

}  // namespace
}  // namespace st
