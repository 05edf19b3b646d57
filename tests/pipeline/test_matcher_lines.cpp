// The stereo matcher WITH the drawn lines (issue 23, `depth_matcher_lines*`): the CPU line
// drawer of the matcher's eye images (lines/draw_lines.h, pipeline/draw_eye_lines.h) against
// the GL reference renderer's line pass on the same lines and eyes, and what the lines do to
// the matcher (they add matchable edges; drawn at the wrong place they would not help).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "gbuffer/render_gbuffer.h"
#include "lines/draw_lines.h"
#include "pipeline/analyze_mesh.h"
#include "pipeline/bake_analysis.h"
#include "pipeline/draw_eye_lines.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "support/test_util.h"

namespace st {
namespace {

double Covered(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h,
               int radius) {
  return test::MaskCoveredWithin(a, b, w, h, radius, 0.0);
}

std::size_t Count(const std::vector<std::uint8_t>& m) {
  return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1));
}

// A ratio-objective analysis (fast; the lines do not depend on the objective's choice beyond
// the adaptive threshold) that keeps its images.
MeshAnalysis Analyze(const std::string& mesh, int size) {
  AnalysisOptions o;
  o.width = o.height = size;
  o.objective.objective = LightObjective::kRatio;
  Result<MeshAnalysis> a = AnalyzeMesh(test::SharedMeshPath(mesh), {}, o);
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.ok() ? std::move(*a) : MeshAnalysis{};
}

// The keyframe's eyes again (the analysis frees its own after measuring), by the same function.
StereoEyes Eyes(const MeshAnalysis& a, const KeyframeAnalysis& ka, int size) {
  Result<std::unique_ptr<GBufferRenderer>> r =
      GBufferRenderer::Create(a.mesh, a.curvature.normal, a.curvature.K_smooth);
  EXPECT_TRUE(r.ok());
  Result<StereoEyes> eyes = RenderStereoEyes(**r, ka.rig, size, size, a.mesh, ToonParams{});
  EXPECT_TRUE(eyes.ok());
  return eyes.ok() ? std::move(*eyes) : StereoEyes{};
}

struct Agreement {
  double cpu_in_gl = 0, gl_in_cpu = 0, exact = 0;
  std::size_t cpu_px = 0, gl_px = 0;
};

// The CPU masks of both eyes against the GL renderer's line pixels of the same keyframe
// (BakedAssetFromAnalysis: the lines the bake stores), same eye views, lines on.
void CompareWithGl(const std::string& mesh, int size) {
  SCOPED_TRACE(mesh);
  const MeshAnalysis a = Analyze(mesh, size);
  ASSERT_EQ(a.keyframes.size(), 1u);
  const KeyframeAnalysis& ka = a.keyframes[0];
  const StereoEyes eyes = Eyes(a, ka, size);
  ASSERT_FALSE(eyes.empty());
  const EyeLineMasks cpu = DrawEyeLines(eyes, BakedKeyframeLines(ka, a.mesh));
  const BakedAsset asset = BakedAssetFromAnalysis(a, AnalysisOptions{});
  Result<std::unique_ptr<ToonRenderer>> gl = ToonRenderer::Create(asset);
  ASSERT_TRUE(gl.ok()) << gl.status().message();
  const FrameState f = FrameAtKeyframe(asset, 0);
  RenderOptions ro;
  ro.width = ro.height = size;
  ro.lines = true;
  for (Eye e : {Eye::kLeft, Eye::kRight}) {
    Result<RenderedEye> r = (*gl)->Render(f, ka.rig.View(e, 1.0), f.light, ro);
    ASSERT_TRUE(r.ok()) << r.status().message();
    const std::vector<std::uint8_t>& mine = e == Eye::kLeft ? cpu.left : cpu.right;
    Agreement g;
    g.cpu_px = Count(mine);
    g.gl_px = Count(r->lines);
    g.cpu_in_gl = Covered(mine, r->lines, size, size, 1);
    g.gl_in_cpu = Covered(r->lines, mine, size, size, 1);
    g.exact = Covered(mine, r->lines, size, size, 0);
    std::printf(
        "%s %s eye %d²: line px CPU %zu GL %zu; within 1 px: CPU in GL %.4f, GL in CPU "
        "%.4f; same pixel %.4f\n",
        mesh.c_str(), e == Eye::kLeft ? "left" : "right", size, g.cpu_px, g.gl_px, g.cpu_in_gl,
        g.gl_in_cpu, g.exact);
    EXPECT_GT(g.gl_px, 200u);  // the keyframe has lines to compare
    EXPECT_GE(g.cpu_in_gl, 0.97);
    EXPECT_GE(g.gl_in_cpu, 0.97);
    EXPECT_GE(g.exact, 0.99);  // the same pixel, not only a neighbour
    EXPECT_NEAR(double(g.cpu_px), double(g.gl_px), 0.02 * g.gl_px);
  }
}

TEST(MatcherLines, CpuLinePixelsAreTheGlRenderersLinePixels) {
  ST_REQUIRE_SHARED_MESH("spot.obj");
  ST_REQUIRE_SHARED_MESH("fandisk.obj");
  CompareWithGl("spot.obj", 256);
  CompareWithGl("fandisk.obj", 384);
}

// Lines add matchable features: on meshes with strong ridges (fandisk's creases, Spot's ears,
// horns and legs) the report's with-lines error of each shading is below the one without.
// And the geometry matters: the same lines drawn at ZERO disparity (both eyes projecting them
// with the center eye's camera, so they sit at the convergence plane in depth) are worse
// than the lines drawn by each eye's own camera.
TEST(MatcherLines, LinesAddMatchableFeaturesWhereTheyAreDrawnRight) {
  for (const char* mesh : {"fandisk.obj", "spot.obj"}) {
    SCOPED_TRACE(mesh);
    ST_REQUIRE_SHARED_MESH(mesh);
    const MeshAnalysis a = Analyze(mesh, 256);
    ASSERT_EQ(a.keyframes.size(), 1u);
    const KeyframeAnalysis& ka = a.keyframes[0];
    std::printf(
        "%s 256²: matcher px without / with lines: initial %.4f / %.4f, light %.4f / "
        "%.4f, offsets %.4f / %.4f; line px %zu / %zu\n",
        mesh, ka.matcher_initial.rmse_px, ka.matcher_lines_initial.rmse_px,
        ka.matcher_light.rmse_px, ka.matcher_lines_light.rmse_px, ka.matcher_offsets.rmse_px,
        ka.matcher_lines_offsets.rmse_px, ka.line_pixels_left, ka.line_pixels_right);
    EXPECT_GT(ka.line_pixels_left, 200u);
    EXPECT_GT(ka.line_pixels_right, 200u);
    EXPECT_LT(ka.matcher_lines_initial.rmse_px, ka.matcher_initial.rmse_px);
    EXPECT_LT(ka.matcher_lines_light.rmse_px, ka.matcher_light.rmse_px);
    EXPECT_LT(ka.matcher_lines_offsets.rmse_px, ka.matcher_offsets.rmse_px);

    // Zero-disparity lines: the center eye's projection in both eyes.
    const StereoEyes eyes = Eyes(a, ka, 256);
    ASSERT_FALSE(eyes.empty());
    const KeyframeLines lines = BakedKeyframeLines(ka, a.mesh);
    const EyeView center = ka.rig.View(Eye::kCenter, 1.0);
    EyeLineMasks flat;
    for (std::vector<std::uint8_t>* m : {&flat.left, &flat.right}) {
      m->assign(eyes.left->depth().size(), 0);
      const std::span<const float> d = m == &flat.left ? eyes.left->depth() : eyes.right->depth();
      for (const BakedPolylines* p : {&lines.strokes, &lines.contours, &lines.borders})
        DrawLines({p->points, p->offsets}, center, 256, 256, d, LineStyle{}, *m);
    }
    const MatcherShading s[] = {{ka.final_light().light_initial, {}, 0.0}};
    const double flat_rmse = MatchToonStereo(eyes, s, {}, &flat)[0].rmse_px;
    const double right_rmse = MatchToonStereo(eyes, s, {}, nullptr)[0].rmse_px;
    std::printf(
        "%s: initial light, lines at zero disparity %.4f px vs drawn per eye %.4f px "
        "(no lines %.4f px)\n",
        mesh, flat_rmse, ka.matcher_lines_initial.rmse_px, right_rmse);
    EXPECT_GT(flat_rmse, ka.matcher_lines_initial.rmse_px);
  }
}

}  // namespace
}  // namespace st
