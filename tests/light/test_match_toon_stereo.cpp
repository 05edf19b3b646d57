// The stereo-matcher model on a keyframe's eye evaluators (lib/light/match_toon_stereo.h): the
// acceptance rule's grids — the full eyes and their polyphase components — against the
// evaluator-subsampled eyes (another code path: ToonEvaluator::Subsampled keeps the pixel
// at stride/2), and a missing estimate's cost (lib/depth/stereo_matcher.h) against the
// per-pixel field.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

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
  // A shading whose full score the caller has: its four components alone, the same scores.
  MatcherShading known[] = {shadings[0], shadings[1]};
  known[1].full_grid = false;
  const auto phases = MatchToonStereoGrids(f.eyes, known, 2);
  ASSERT_EQ(phases[0].size(), 5u);
  ASSERT_EQ(phases[1].size(), 4u);
  for (int p = 0; p < 4; ++p) {
    EXPECT_EQ(phases[1][p].rmse_px, grids[1][p + 1].rmse_px) << p;
    EXPECT_EQ(phases[1][p].scored_pixels, grids[1][p + 1].scored_pixels) << p;
  }
  EXPECT_EQ(phases[0][0].rmse_px, grids[0][0].rmse_px);
}

// Shadings that give the same images are matched once: every score equals the score of that
// shading matched alone (MatchStereo on its images), duplicates included, and shadings that
// differ in the offsets' strength or in one line pixel are not taken for each other.
TEST(MatchToonStereo, TheSameImagesAreMatchedOnceAndScoredAsAlone) {
  const EyesFixture f(192);
  const Eigen::Vector3d light(2.5, 1.5, 2);
  const std::vector<double> offsets(f.eyes.left->vertex_count(), 0.3), copy = offsets;
  EyeLineMasks lines;
  lines.left.assign(f.eyes.left->depth().size(), 0);
  for (std::size_t i = 40 * 192; i < 44 * 192; ++i) lines.left[i] = 1;  // a band of rows
  lines.right = lines.left;
  EyeLineMasks same = lines, other = lines;
  other.left[42 * 192 + 100] = 0;
  const MatcherShading a{light, offsets, 0.5}, a_copy{light, copy, 0.5},
      weaker{light, offsets, 0.25};
  const MatcherShading a_lined{light, offsets, 0.5, &lines}, a_same{light, copy, 0.5, &same};
  const MatcherShading a_other{light, offsets, 0.5, &other};
  EXPECT_TRUE(SameToonImages(a, a_copy));
  EXPECT_TRUE(SameToonImages(a_lined, a_same));
  EXPECT_TRUE(SameToonImages(a, a_same, &lines));  // the call's lines where a has none
  EXPECT_FALSE(SameToonImages(a, weaker));
  EXPECT_FALSE(SameToonImages(a, a_lined));
  EXPECT_FALSE(SameToonImages(a_lined, a_other));
  EXPECT_FALSE(SameToonImages(a, {Eigen::Vector3d(2.5, 1.5, 2.001), offsets, 0.5}));
  const MatcherShading batch[] = {a, a_lined, a_copy, weaker, a_same, a_other};
  const std::vector<StereoMatchScore> m = MatchToonStereo(f.eyes, batch);
  ASSERT_EQ(m.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const StereoMatchScore alone = MatchToonStereo(f.eyes, std::span(&batch[k], 1))[0];
    EXPECT_EQ(m[k].rmse_px, alone.rmse_px) << k;
    EXPECT_EQ(m[k].scored_pixels, alone.scored_pixels) << k;
    EXPECT_EQ(m[k].missing, alone.missing) << k;
  }
  // The lines and the strength change the images, hence (here) the score.
  EXPECT_NE(m[0].rmse_px, m[1].rmse_px);
  EXPECT_NE(m[0].rmse_px, m[3].rmse_px);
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
