// AnalysisOptions::defer_report_metrics (stage overlap, issue 20): the last keyframe's
// report-only matcher numbers are left pending by AnalyzeMesh and measured later, on a thread
// of their own (RunBeside, as the bake does beside its encode), to exactly the numbers an
// analysis that does not defer measures in place.
#include <gtest/gtest.h>

#include <fstream>

#include "core/run_beside.h"
#include "pipeline/analyze_mesh.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

void ExpectSameScore(const StereoMatchScore& a, const StereoMatchScore& b, const char* what) {
  EXPECT_EQ(a.rmse_px, b.rmse_px) << what;
  EXPECT_EQ(a.within_1px, b.within_1px) << what;
  EXPECT_EQ(a.missing, b.missing) << what;
  EXPECT_EQ(a.rmse_estimated_px, b.rmse_estimated_px) << what;
  EXPECT_EQ(a.scored_pixels, b.scored_pixels) << what;
}

void ExpectSameMetrics(const KeyframeAnalysis& a, const KeyframeAnalysis& b) {
  ExpectSameScore(a.matcher_initial, b.matcher_initial, "matcher_initial");
  ExpectSameScore(a.matcher_light, b.matcher_light, "matcher_light");
  ExpectSameScore(a.matcher_offsets, b.matcher_offsets, "matcher_offsets");
  ExpectSameScore(a.matcher_lines_initial, b.matcher_lines_initial, "matcher_lines_initial");
  ExpectSameScore(a.matcher_lines_light, b.matcher_lines_light, "matcher_lines_light");
  ExpectSameScore(a.matcher_lines_offsets, b.matcher_lines_offsets, "matcher_lines_offsets");
  EXPECT_EQ(a.line_pixels_left, b.line_pixels_left);
  EXPECT_EQ(a.line_pixels_right, b.line_pixels_right);
}

TEST(DeferReportMetrics, PendingNumbersMeasuredBesideEqualTheInPlaceOnes) {
  const fs::path mesh = test::SharedMeshPath("spot.obj");
  ASSERT_TRUE(fs::exists(mesh)) << mesh;
  const fs::path dir = test::MakeTempDir("defer_metrics");
  const fs::path views = dir / "views.json";
  {
    std::ofstream f(views);
    f << R"({"keyframes": [{"time": 0, "eye": [0, 0.3, 2.6], "target": [0, 0, 0], "up": [0, 1, 0]},
                          {"time": 1, "eye": [1.8, 0.4, 1.8], "target": [0, 0, 0], "up": [0, 1, 0]}]})";
  }
  AnalysisOptions o;
  o.width = o.height = 128;
  o.keep_images = false;  // as the bake
  Result<MeshAnalysis> in_place = AnalyzeMesh(mesh, views, o);
  ASSERT_TRUE(in_place.ok()) << in_place.status().message();
  ASSERT_EQ(in_place->keyframes.size(), 2u);
  EXPECT_FALSE(HasPendingReportMetrics(*in_place));

  o.defer_report_metrics = true;
  Result<MeshAnalysis> deferred = AnalyzeMesh(mesh, views, o);
  ASSERT_TRUE(deferred.ok()) << deferred.status().message();
  ASSERT_EQ(deferred->keyframes.size(), 2u);
  // Only the last keyframe waits, with its eyes; the first was measured in place.
  EXPECT_TRUE(HasPendingReportMetrics(*deferred));
  EXPECT_FALSE(deferred->keyframes[0].report_metrics_pending);
  EXPECT_EQ(deferred->keyframes[0].eyes, nullptr);
  EXPECT_TRUE(deferred->keyframes[1].report_metrics_pending);
  EXPECT_NE(deferred->keyframes[1].eyes, nullptr);
  EXPECT_EQ(deferred->keyframes[1].line_pixels_left, 0u);
  ExpectSameMetrics(deferred->keyframes[0], in_place->keyframes[0]);

  RunBeside(1, [&] { MeasurePendingReportMetrics(o, *deferred); }).get();
  EXPECT_FALSE(HasPendingReportMetrics(*deferred));
  EXPECT_EQ(deferred->keyframes[1].eyes, nullptr);
  const KeyframeAnalysis& ref = in_place->keyframes[1];
  // The reference measured something: a pending number left at zero would differ.
  EXPECT_GT(ref.matcher_light.scored_pixels, 0u);
  EXPECT_GT(ref.matcher_lines_light.scored_pixels, 0u);
  EXPECT_GT(ref.line_pixels_left, 0u);
  ExpectSameMetrics(deferred->keyframes[1], ref);
  // Nothing else moved: a second measurement finds nothing pending.
  MeasurePendingReportMetrics(o, *deferred);
  ExpectSameMetrics(deferred->keyframes[1], ref);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
