// The stereo-matcher model on a keyframe's eye evaluators (lib/light/match_toon_stereo.h): the
// acceptance rule's grids — the full eyes and their polyphase components — against the
// evaluator-subsampled eyes (another code path: ToonEvaluator::Subsampled keeps the pixel
// at stride/2), and a missing estimate's cost (lib/depth/stereo_matcher.h) against the
// per-pixel field.
#include <gtest/gtest.h>

#include <cmath>

#include "depth/stereo_matcher.h"
#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "light/match_toon_stereo.h"
#include "support/stereo_sphere.h"

namespace st {
namespace {

// The wide-ipd sphere (support/stereo_sphere.h; ipd 0.4: disparities of both signs), both eyes
// as evaluators.
struct EyesFixture {
  StereoEyes eyes;
  explicit EyesFixture(int size) {
    const test::StereoSphere s(size, 0.4);
    eyes.rig = s.rig;
    eyes.left =
        std::make_shared<const ToonEvaluator>(EyeToonEvaluator(s.mesh, s.left, ToonParams{}));
    eyes.right =
        std::make_shared<const ToonEvaluator>(EyeToonEvaluator(s.mesh, s.right, ToonParams{}));
  }
};

TEST(MatchToonStereo, GridsAreTheFullEyesAndTheirPolyphaseComponents) {
  const EyesFixture f(256);
  const MatcherShading shadings[] = {{Eigen::Vector3d(0, 0, 4), {}, 0},
                                     {Eigen::Vector3d(2.5, 1.5, 2), {}, 0}};
  const auto grids = MatchToonStereoGrids(f.eyes, shadings, 2);
  const auto full = MatchToonStereo(f.eyes, shadings);
  const auto half = MatchToonStereo(SubsampleEyes(f.eyes, 2), shadings);
  ASSERT_EQ(grids.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(grids[k].size(), 5u);
    EXPECT_EQ(grids[k][0].rmse_px, full[k].rmse_px);
    EXPECT_EQ(grids[k][0].scored_pixels, full[k].scored_pixels);
    // Phase (1, 1) — index 1 + 1·2 + 1 — is the evaluator-subsampled eyes' grid.
    EXPECT_EQ(grids[k][4].rmse_px, half[k].rmse_px) << k;
    EXPECT_EQ(grids[k][4].scored_pixels, half[k].scored_pixels) << k;
    // The four components are four grids: each scores about a quarter of the full pixels.
    for (int p = 1; p <= 4; ++p) {
      EXPECT_GT(grids[k][p].scored_pixels, full[k].scored_pixels / 5) << k << " " << p;
      EXPECT_LT(grids[k][p].scored_pixels, full[k].scored_pixels / 3) << k << " " << p;
    }
  }
  // stride 1: the full grid only.
  EXPECT_EQ(MatchToonStereoGrids(f.eyes, shadings, 1)[0].size(), 1u);
}

TEST(MatchToonStereo, AMissingEstimateCostsOnePixel) {
  // A grazing light: broad flat tones, where the uniqueness test leaves pixels without an
  // estimate. The score, recomputed here from the per-pixel field: misses at 1 px (default) or
  // at the disparity range (missing_error_px < 0), the estimated pixels' RMS apart.
  const EyesFixture f(384);
  const Eigen::Vector3d light(0, 0, 4);
  const ToonEvaluator& l = *f.eyes.left;
  const ToonEvaluator& r = *f.eyes.right;
  const Image8 li = l.ToonImage(l.Shade(light, {}, 0)), ri = r.ToonImage(r.Shade(light, {}, 0));
  const StereoPair pair{&li, &ri, l.depth(), r.depth()};
  StereoMatchField field;
  const StereoMatchScore m = MatchStereo(pair, f.eyes.rig, {}, &field);
  double est2 = 0;
  std::size_t scored = 0, missing = 0;
  for (std::size_t i = 0; i < field.scored.size(); ++i) {
    if (!field.scored[i]) continue;
    ++scored;
    if (std::isnan(field.estimated[i]))
      ++missing;
    else
      est2 += std::pow(double(field.estimated[i]) - field.truth[i], 2);
  }
  ASSERT_EQ(scored, m.scored_pixels);
  ASSERT_GT(missing, 0u) << "the scene must leave pixels without an estimate";
  const double n = double(scored), range = std::max(m.disparity_max - m.disparity_min, 1.0);
  EXPECT_NEAR(m.missing, missing / n, 1e-12);
  EXPECT_NEAR(m.rmse_px, std::sqrt((est2 + missing) / n), 1e-9);
  EXPECT_NEAR(m.rmse_estimated_px, std::sqrt(est2 / (n - missing)), 1e-9);
  StereoMatcherOptions full_range;
  full_range.missing_error_px = -1;
  const StereoMatchScore old = MatchStereo(pair, f.eyes.rig, full_range);
  EXPECT_NEAR(old.rmse_px, std::sqrt((est2 + missing * range * range) / n), 1e-9);
  EXPECT_EQ(old.rmse_estimated_px, m.rmse_estimated_px);
  // Pooling a score with itself changes nothing; with a zero-pixel score neither.
  const StereoMatchScore two[] = {m, m};
  const StereoMatchScore pooled = PoolStereoScores(two);
  EXPECT_NEAR(pooled.rmse_px, m.rmse_px, 1e-12);
  EXPECT_NEAR(pooled.rmse_estimated_px, m.rmse_estimated_px, 1e-12);
  EXPECT_EQ(pooled.scored_pixels, 2 * m.scored_pixels);
  const StereoMatchScore with_empty[] = {m, StereoMatchScore{}};
  EXPECT_NEAR(PoolStereoScores(with_empty).rmse_px, m.rmse_px, 1e-12);
}

}  // namespace
}  // namespace st
