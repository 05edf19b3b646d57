// The depth-objective light solver (lib/light/optimize_light_depth.h). Every assertion is on
// raw metrics measured HERE, independently of the solver's own candidate values: the
// harmonic error of the chosen light, the initial light and the ratio light, each with its
// own offsets where the scene has a mesh, re-measured on a fresh G-buffer of another size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>

#include "core/parallel.h"
#include "curvature/curvature.h"
#include "depth/depth_error.h"
#include "gbuffer/render_gbuffer.h"
#include "light/match_toon_stereo.h"
#include "light/optimize_light_depth.h"
#include "segment/segment_gbuffer.h"
#include "support/cpu_gbuffer.h"
#include "support/shapes.h"

namespace st {
namespace {

LightSolution StartAt(const Eigen::Vector3d& light) {
  LightSolution s;
  s.solver = "none";
  s.light_initial = s.light = s.light_last = light;
  return s;
}

Eigen::Vector3d SideLight(double angle_deg) {
  const double a = angle_deg * M_PI / 180;
  return Eigen::Vector3d(3 * std::sin(a), 0, 3 * std::cos(a));
}

// An analytic sphere (CPU ray cast, no mesh: no offsets).
struct SphereFixture {
  test::CpuScene scene;
  Mesh mesh;
  ToonEvaluator toon;
  LightProblem problem;
  explicit SphereFixture(int size)
      : scene(test::SphereScene(size)),
        toon(mesh, scene.gbuffer, scene.segmentation, ToonParams{}),
        problem(toon) {}
  DepthLightProblem Problem() const {
    DepthLightProblem p;
    p.mesh = &mesh;
    p.light_problem = &problem;
    p.offsets = false;
    return p;
  }
  double Harmonic(const Eigen::Vector3d& light) const {
    return toon.Depth(light, {}, 0.0).mse_harmonic;
  }
};

// A sphere with two dents seen from +Z, its curvature and a stereo rig on it.
struct DentedScene {
  Mesh mesh = test::DentedSphere(
      1.0, 4,
      {{Eigen::Vector3d(0.5, 0.45, 1), 0.42, 0.12}, {Eigen::Vector3d(-0.6, -0.35, 1), 0.42, 0.12}});
  CurvatureField curv = ComputeCurvature(mesh);
  Keyframe kf;
  StereoRig rig;
  DentedScene() {
    kf.eye = {0, 0, 3.2};
    rig.center = MakeCamera(kf, ComputeBounds(mesh));
  }
};

TEST(OptimizeLightForDepth, TurnsASideLightTowardTheRingOnRawMetrics) {
  const SphereFixture f(128);
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  o.prior_weight = 0;  // J ∝ the harmonic error alone: the raw metric must improve
  const Eigen::Vector3d side = SideLight(70);
  const DepthLightSolution r = OptimizeLightForDepth(f.Problem(), StartAt(side), {}, o);
  ASSERT_EQ(r.best().name, "refined");
  EXPECT_LE(r.evaluations, o.max_evaluations);
  // Re-measured on a ray cast at another size (not the solver's image, not its numbers).
  const SphereFixture check(200);
  const double chosen = check.Harmonic(r.light()), start = check.Harmonic(side);
  EXPECT_LT(chosen, 0.7 * start) << chosen << " vs " << start;
  EXPECT_LT(std::abs(r.light().x() / r.light().norm()), std::sin(70 * M_PI / 180) - 0.1);
  // The record is the depth solver's own, in the light stage's format.
  EXPECT_EQ(r.solution.light, r.light());
  EXPECT_EQ(r.solution.light_initial, side);
  EXPECT_EQ(r.solution.trace.size(), r.solution.trace_light.size());
  EXPECT_EQ(r.solution.trace_light.front(), side);
  EXPECT_EQ(r.solution.iterations + 1, static_cast<int>(r.solution.trace.size()));
  ASSERT_EQ(r.solution.segments.size(), 1u);
  EXPECT_EQ(r.solution.segments[0].ratio, f.toon.Ratios(r.light(), {}, 0.0).ratio[0]);
}

TEST(OptimizeLightForDepth, KeepsTheStartWhenNothingIsBetter) {
  // Start at the side light with a direction prior so strong that every poll of the search
  // (the smallest turn, 1°, costs 1e4 · |Δd|² ≈ 3 > any gain of the normalized error, and the
  // distance steps are off) is worse: the start must come back, exactly.
  const SphereFixture f(128);
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  o.prior_weight = 1e4;
  o.distance_step = 1.0;
  const Eigen::Vector3d start = SideLight(30);
  SetThreadCount(1);
  const DepthLightSolution a = OptimizeLightForDepth(f.Problem(), StartAt(start), {}, o);
  SetThreadCount(2);
  const DepthLightSolution b = OptimizeLightForDepth(f.Problem(), StartAt(start), {}, o);
  SetThreadCount(0);
  EXPECT_EQ(a.light(), start);
  EXPECT_EQ(a.solution.light_last, start);
  EXPECT_EQ(a.solution.iterations, 0);
  // initial and ratio, both the start[, the thesis solver's light]: nothing refined
  for (const DepthCandidate& c : a.candidates) EXPECT_NE(c.name, "refined");
  EXPECT_EQ(f.Harmonic(a.light()), f.Harmonic(start));
  // Thread invariance of the whole record.
  EXPECT_EQ(a.light(), b.light());
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k)
    EXPECT_EQ(a.candidates[k].objective, b.candidates[k].objective);
}

// DepthObjectiveOptions::other_solvers: the thesis solver's light, solved here from the same
// start, is a candidate of the full-size check. With no search move (one evaluation) it is the
// only light that leaves the start; it is chosen because it is better on the raw metric,
// re-measured on a ray cast at another size; without other solvers the start comes back; a
// ratio solution that is the thesis solver's adds no candidate.
TEST(OptimizeLightForDepth, TheThesisSolversLightIsACandidate) {
  const SphereFixture f(128);
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  o.prior_weight = 0;
  o.max_evaluations = 1;  // the search evaluates its start alone: no refined light
  const Eigen::Vector3d side = SideLight(70);
  const DepthLightSolution r = OptimizeLightForDepth(f.Problem(), StartAt(side), {}, o);
  LightOptions lo;
  lo.solver = LightSolver::kThesis;
  lo.scene_radius = 1.0;
  lo.start_light = side;
  const Eigen::Vector3d thesis = OptimizeLight(f.problem, lo).light;
  ASSERT_GT((thesis - side).norm(), 1e-3);
  ASSERT_EQ(r.candidates.size(), 3u);
  const DepthCandidate& t = r.candidates[2];
  EXPECT_EQ(t.name, "thesis");
  EXPECT_EQ(t.light, thesis);
  EXPECT_EQ(t.offsets.mse_harmonic, f.Harmonic(thesis));  // measured as every candidate
  EXPECT_EQ(r.best().name, "thesis");
  const SphereFixture check(200);
  EXPECT_LT(check.Harmonic(thesis), check.Harmonic(side));
  o.other_solvers = {};
  const DepthLightSolution none = OptimizeLightForDepth(f.Problem(), StartAt(side), {}, o);
  EXPECT_EQ(none.candidates.size(), 2u);
  EXPECT_EQ(none.light(), side);
  LightSolution by_thesis = StartAt(side);
  by_thesis.solver = "thesis";
  o.other_solvers = {LightSolver::kThesis};
  EXPECT_EQ(OptimizeLightForDepth(f.Problem(), by_thesis, {}, o).candidates.size(), 2u);
}

// A dented sphere through the GL G-buffer, with offsets: the chosen light's harmonic error
// with ITS offsets against the initial light's and the ratio light's, each with its own
// offsets, all recomputed here at another resolution.
TEST(OptimizeLightForDepth, ChosenLightWithItsOffsetsBeatsInitialAndRatioWithTheirs) {
  const DentedScene d;
  const Mesh& mesh = d.mesh;
  const CurvatureField& curv = d.curv;
  const Keyframe& kf = d.kf;
  StereoRig rig = d.rig;
  const EyeView eye = rig.View(Eye::kCenter, 1.0);
  struct View {
    GBuffer g;
    Segmentation seg;
    std::unique_ptr<ToonEvaluator> toon;
  };
  auto view = [&](int size) {
    View v;
    Result<GBuffer> g = RenderGBuffer(mesh, curv.normal, curv.K_smooth, eye, size, size);
    EXPECT_TRUE(g.ok()) << g.status().message();
    v.g = std::move(*g);
    v.seg = SegmentGBuffer(v.g, {}, mesh.triangles);
    v.toon = std::make_unique<ToonEvaluator>(mesh, v.g, v.seg, ToonParams{});
    return v;
  };
  const View a = view(160);
  const LightProblem problem(*a.toon);
  DepthLightProblem p;
  p.mesh = &mesh;
  p.light_problem = &problem;
  p.center = eye;
  p.scene_radius = 1.0;
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  o.prior_weight = 0;
  o.size = 80;
  LightSolution ratio = StartAt(kf.eye);         // front light: the initial
  ratio.light = Eigen::Vector3d(1.6, 1.4, 2.2);  // a ratio solution off to the side
  const DepthLightSolution r = OptimizeLightForDepth(p, ratio, {}, o);
  // The numbers without offsets that the depth stage reads (the initial light's and the
  // chosen one's) are measured, and equal a cold measurement here; the solver skips the rest.
  for (const DepthCandidate* c : {&r.candidates[0], &r.best()}) {
    ASSERT_TRUE(c->plain_measured) << c->name;
    EXPECT_EQ(c->plain.mse_harmonic, a.toon->Depth(c->light, {}, 0.0).mse_harmonic) << c->name;
    EXPECT_EQ(c->plain.mse, a.toon->Depth(c->light, {}, 0.0).mse) << c->name;
  }

  const View b = view(224);
  auto harmonic_with_own_offsets = [&](const Eigen::Vector3d& light) {
    const OffsetResult off = ComputeOffsets(mesh, *b.toon, eye, light);
    return b.toon->Depth(light, off.offset, b.toon->toon().aggressiveness).mse_harmonic;
  };
  const double chosen = harmonic_with_own_offsets(r.light());
  const double initial = harmonic_with_own_offsets(ratio.light_initial);
  const double side = harmonic_with_own_offsets(ratio.light);
  std::printf("harmonic with own offsets: chosen %.5f (%s), initial %.5f, ratio %.5f\n", chosen,
              r.best().name.c_str(), initial, side);
  // 3% for the change of resolution (the solver compared at 160², this is 224²).
  EXPECT_LE(chosen, 1.03 * initial);
  EXPECT_LE(chosen, 1.03 * side);
}

// The search's start (issue 23, session 11; header "Search"): the ratio solution and the
// initial light are compared at the reduced size each with its OWN offsets (what the check
// then measures), and the search holds the chosen start's. Re-measured here on the reduced
// evaluator with offsets computed here: the search's first J is the better of the two, and the
// initial light judged with the ratio solution's offsets (session 10's search) would have
// scored otherwise — so the test fails on a search that misplaces the offsets.
TEST(OptimizeLightForDepth, TheSearchStartsFromTheBetterLightWithItsOwnOffsets) {
  const DentedScene d;
  const EyeView eye = d.rig.View(Eye::kCenter, 1.0);
  Result<GBuffer> g = RenderGBuffer(d.mesh, d.curv.normal, d.curv.K_smooth, eye, 160, 160);
  ASSERT_TRUE(g.ok()) << g.status().message();
  const Segmentation seg = SegmentGBuffer(*g, {}, d.mesh.triangles);
  const ToonEvaluator toon(d.mesh, *g, seg, ToonParams{});
  const LightProblem problem(toon);
  DepthLightProblem p;
  p.mesh = &d.mesh;
  p.light_problem = &problem;
  p.center = eye;
  p.scene_radius = 1.0;
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  o.prior_weight = 0;  // J = E_h / E_h(ratio) at the reduced size
  o.size = 80;         // stride 2
  o.other_solvers = {};
  LightSolution ratio = StartAt(d.kf.eye);       // front light: the initial
  ratio.light = Eigen::Vector3d(1.6, 1.4, 2.2);  // a ratio solution off to the side
  const DepthLightSolution r = OptimizeLightForDepth(p, ratio, {}, o);

  const ToonEvaluator reduced = toon.Subsampled(2);
  const double a = toon.toon().aggressiveness;
  auto reduced_harmonic = [&](const Eigen::Vector3d& light, const Eigen::Vector3d& offsets_of) {
    const OffsetResult off = ComputeOffsets(d.mesh, toon, eye, offsets_of);
    return reduced.Depth(light, off.offset, a).mse_harmonic;
  };
  const double e_ratio = reduced_harmonic(ratio.light, ratio.light);
  const double j_own = reduced_harmonic(ratio.light_initial, ratio.light_initial) / e_ratio;
  const double j_held = reduced_harmonic(ratio.light_initial, ratio.light) / e_ratio;
  std::printf(
      "reduced J: ratio 1, initial with its own offsets %.4f, with the ratio light's %.4f; "
      "search start %s at %.4f\n",
      j_own, j_held, r.search_start.c_str(), r.objective_reduced_start);
  // The case separates the two searches: the initial light is the better start with its own
  // offsets, and its J with the ratio light's differs by more than the PCG's tolerance.
  ASSERT_LT(j_own, 1.0);
  ASSERT_GT(std::abs(j_held - j_own), 0.02 * j_own);
  EXPECT_EQ(r.search_start, "initial");
  // (the search warm-starts the initial light's solve from the ratio light's field)
  EXPECT_NEAR(r.objective_reduced_start, j_own, 0.005 * j_own);
  EXPECT_LE(r.objective_reduced_end, r.objective_reduced_start);
}

// Lines counted as features (issue 23, DepthScratch::lines): the evaluator's metrics with a
// line mask equal the metrics of the toon IMAGE with the lines painted black over it, found
// by the image path (FindFeaturePixels on the RGB image, ComputeDepthError) — and a line
// across the sphere lowers the nearest-feature error (it adds features where the flat tone
// has none).
TEST(OptimizeLightForDepth, LineFeaturesAreTheEdgesOfTheDrawnLines) {
  const SphereFixture f(128);
  const Eigen::Vector3d light = SideLight(30);
  std::vector<std::uint8_t> lines(128 * 128, 0);
  for (int y = 20; y < 108; ++y)
    for (int x = 62; x < 66; ++x) lines[y * 128 + x] = 1;  // a vertical line, 4 px wide
  DepthScratch scratch;
  scratch.lines = lines;
  const DepthMetrics with = f.toon.Depth(light, {}, 0.0, scratch);
  const DepthMetrics without = f.toon.Depth(light, {}, 0.0);
  Image8 img = f.toon.ToonImage(f.toon.Shade(light, {}, 0.0));
  for (int p = 0; p < 128 * 128; ++p)
    if (lines[p]) std::fill_n(img.pixels.data() + p * img.channels, img.channels, 0);
  const std::vector<std::uint8_t> feat = FindFeaturePixels(img, f.toon.object());
  const DepthErrorField field =
      ComputeDepthError(128, 128, f.toon.depth(), f.toon.object(), feat);
  EXPECT_EQ(with.mse, field.normalized_mse);
  EXPECT_LT(with.mse, 0.9 * without.mse) << with.mse << " vs " << without.mse;
}

// A contour line straddles the silhouette: the background meets the object there whatever is
// drawn over it, so a silhouette pixel under a line stays a feature (session 8: line pixels
// over the background were painted as a tone of their own, so a silhouette pixel under the
// line saw "the same tone" beside it and stopped being a feature; on fandisk every lined
// error came out as one constant).
TEST(OptimizeLightForDepth, ASilhouettePixelUnderALineStaysAFeature) {
  const SphereFixture f(128);
  const Eigen::Vector3d light = SideLight(30);
  const std::span<const std::uint8_t> object = f.toon.object();
  // Object pixels within `r` pixels (in x) of the background.
  auto near_background = [&](int p, int r) {
    const int x = p % 128;
    for (int d = 1; d <= r; ++d)
      if ((x - d >= 0 && !object[p - d]) || (x + d < 128 && !object[p + d])) return true;
    return false;
  };
  std::vector<std::uint8_t> lines(128 * 128, 0);
  std::vector<int> rim;
  for (int p = 0; p < 128 * 128; ++p) {
    if (object[p] && near_background(p, 1)) rim.push_back(p);
    // A 2-px line inside the silhouette and the background beside it under the line.
    lines[p] = !object[p] || near_background(p, 2);
  }
  ASSERT_GT(rim.size(), 100u);
  DepthErrorField field;
  DepthScratch scratch;
  scratch.lines = lines;
  scratch.field = &field;
  f.toon.Depth(light, {}, 0.0, scratch);
  int lost = 0;
  for (int p : rim) lost += field.nearest[p] != p;
  EXPECT_EQ(lost, 0) << "of " << rim.size() << " silhouette pixels";
}

// A dented sphere with its two eyes (a wide rig), the depth problem on it with the matcher,
// and a grazing start with the ratio solution off to the side: the acceptance rule's scene.
struct DentedStereo {
  static constexpr int kSize = 160;
  DentedScene d;
  StereoRig rig = d.rig;
  GBuffer g;
  Segmentation seg;
  std::unique_ptr<ToonEvaluator> toon;
  std::unique_ptr<LightProblem> problem;
  StereoEyes eyes;
  DepthLightProblem p;
  DepthObjectiveOptions o;
  LightSolution ratio = StartAt(SideLight(80));  // a grazing start: a poor one
  DentedStereo() {
    rig.ipd = 0.3;
    rig.convergence = 3.0;
    g = Render(Eye::kCenter);
    seg = SegmentGBuffer(g, {}, d.mesh.triangles);
    toon = std::make_unique<ToonEvaluator>(d.mesh, g, seg, ToonParams{});
    problem = std::make_unique<LightProblem>(*toon);
    eyes.rig = rig;
    eyes.left = std::make_shared<const ToonEvaluator>(
        EyeToonEvaluator(d.mesh, Render(Eye::kLeft), ToonParams{}));
    eyes.right = std::make_shared<const ToonEvaluator>(
        EyeToonEvaluator(d.mesh, Render(Eye::kRight), ToonParams{}));
    p.mesh = &d.mesh;
    p.light_problem = problem.get();
    p.center = rig.View(Eye::kCenter, 1.0);
    p.scene_radius = 1.0;
    p.eyes = &eyes;
    o.objective = LightObjective::kDepth;
    o.prior_weight = 0;
    o.size = 80;
    o.aggressiveness_factors.clear();
    o.offsets_against_none = true;  // the rule under test here (off by default)
    ratio.light = Eigen::Vector3d(1.6, 1.4, 2.2);
  }
  GBuffer Render(Eye e) const {
    Result<GBuffer> r =
        RenderGBuffer(d.mesh, d.curv.normal, d.curv.K_smooth, rig.View(e, 1.0), kSize, kSize);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return std::move(*r);
  }
  // The final-image field of a light with offsets × a (no line features), measured here.
  DepthErrorField Field(const Eigen::Vector3d& light, std::span<const double> offsets,
                        double a) const {
    DepthErrorField f;
    DepthScratch sc;
    sc.field = &f;
    toon->Depth(light, offsets, a, sc);
    return f;
  }
  // Drawn lines that leave the images of the shading whose field is `keep` as they are and
  // blacken every other's (every pixel a line pixel: the matcher finds nothing there).
  std::function<EyeLineMasks(const DepthErrorField&)> LinesKeeping(const DepthErrorField& keep,
                                                                   int* calls, int* kept) const {
    return [keep, calls, kept](const DepthErrorField& field) {
      ++*calls;
      const bool is_kept = field.error == keep.error;
      *kept += is_kept;
      EyeLineMasks m;
      m.left.assign(static_cast<std::size_t>(kSize) * kSize, is_kept ? 0 : 1);
      m.right = m.left;
      return m;
    };
  }
};

// The acceptance rule with each candidate's own drawn lines (issue 23): without lines the
// solver leaves the grazing start; given lines that leave the start's image as it is but
// blacken a candidate's, the same solve must keep the start, with the candidates' with-lines
// changes measured, and the start's with-lines score equal to the matcher on its images
// measured here.
TEST(OptimizeLightForDepth, AcceptanceTestsEachCandidateWithItsOwnLines) {
  DentedStereo s3;
  const DepthLightSolution plain = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  for (const DepthCandidate& c : plain.candidates)
    std::printf("without lines: %s %s (harmonic %+.1f%%, matcher %+.1f%%)\n", c.name.c_str(),
                c.verdict.c_str(), 100 * c.harmonic_change, 100 * c.matcher_change);
  ASSERT_NE(plain.chosen, plain.start) << "the scene must leave the start without lines";
  // Here the offsets help on every model: the start is the initial light with them, and the
  // initial light without them is only the reference (no light is tried without offsets).
  EXPECT_EQ(plain.start, 0);
  // (They lower the matcher's RMSE at full size: no loss above its step, no grids needed.)
  EXPECT_EQ(plain.offsets_verdict, "accepted: no loss above the matcher's step");
  EXPECT_LT(plain.offsets_matcher_loss_px, 0);
  EXPECT_FALSE(plain.candidates[plain.start_plain].matched_grids);
  ASSERT_GE(plain.start_plain, 0);
  EXPECT_EQ(plain.candidates[plain.start_plain].name, "initial_a0");
  EXPECT_EQ(plain.candidates[plain.start_plain].verdict, "reference: without offsets");
  for (const DepthCandidate& c : plain.candidates)
    EXPECT_TRUE(c.name != "ratio_a0" && c.name != "refined_a0") << c.name;

  // The start's final-image field, measured here (its own offsets, no line features).
  const OffsetResult start_off =
      ComputeOffsets(s3.d.mesh, *s3.toon, s3.p.center, s3.ratio.light_initial);
  const DepthErrorField start_field =
      s3.Field(s3.ratio.light_initial, start_off.offset, s3.toon->toon().aggressiveness);
  int calls = 0, start_calls = 0;
  s3.p.eye_lines = s3.LinesKeeping(start_field, &calls, &start_calls);
  const DepthLightSolution lined = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_TRUE(lined.matcher_lines_checked);
  EXPECT_EQ(lined.chosen, lined.start);
  EXPECT_EQ(lined.start, 0);  // the start without offsets is blackened: the offsets pass
  EXPECT_EQ(start_calls, 1);
  EXPECT_GE(calls, 3);
  const DepthCandidate& s = lined.candidates[lined.start];
  ASSERT_TRUE(s.matched_lines);
  const MatcherShading shading{s.light, s.offset_result.offset, s.aggressiveness, nullptr};
  const std::vector<StereoMatchScore> here = MatchToonStereo(s3.eyes, std::span(&shading, 1));
  EXPECT_EQ(s.matcher_lines.rmse_px, here[0].rmse_px);
  int rejected = 0;
  for (const DepthCandidate& c : lined.candidates) {
    if (!c.matched_lines || &c == &s || c.name == "initial_a0") continue;
    std::printf("%s: matcher %+.1f%%, with lines %+.1f%% (%.3f vs %.3f px), %s\n", c.name.c_str(),
                100 * c.matcher_change, 100 * c.matcher_lines_change, c.matcher_lines.rmse_px,
                s.matcher_lines.rmse_px, c.verdict.c_str());
    EXPECT_GT(c.matcher_lines.rmse_px, 2 * s.matcher_lines.rmse_px) << c.name;
    // The candidate the rule accepted without lines is now rejected by the lines alone.
    if (c.name == plain.best().name) {
      EXPECT_GT(c.matcher_lines_change, s3.o.matcher_lines_tolerance) << c.name;
      EXPECT_EQ(c.verdict, "rejected: matcher with lines") << c.name;
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, 1);
}

// "No offsets" as a choice (issue 23, session 8): when the initial light's offsets make a
// model worse than the same light without them — here the drawn lines keep only the image of
// the initial light WITHOUT offsets and blacken every other — the start becomes the initial
// light without offsets, every light is also tried without its offsets, and the bake keeps
// no offsets (aggressiveness 0). The chosen shading's scores equal the matcher run here on the
// plain initial light, and its in-range share is the plain initial light's, measured here.
TEST(OptimizeLightForDepth, DropsTheOffsetsWhereTheyMakeTheMatcherWorse) {
  DentedStereo s3;
  const DepthErrorField plain_field = s3.Field(s3.ratio.light_initial, {}, 0.0);
  int calls = 0, plain_calls = 0;
  s3.p.eye_lines = s3.LinesKeeping(plain_field, &calls, &plain_calls);
  const DepthLightSolution r = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  for (const DepthCandidate& c : r.candidates)
    std::printf("%s a %.2f: %s (with lines %+.1f%%, %.3f px)\n", c.name.c_str(),
                c.aggressiveness, c.verdict.c_str(), 100 * c.matcher_lines_change,
                c.matcher_lines.rmse_px);
  ASSERT_GE(r.start_plain, 0);
  EXPECT_EQ(r.start, r.start_plain);
  EXPECT_EQ(r.offsets_verdict, "rejected: matcher with lines");
  EXPECT_GT(r.offsets_matcher_lines_change, s3.o.matcher_lines_tolerance);
  EXPECT_EQ(r.candidates[0].verdict, "rejected: matcher with lines");
  // Every light was tried without its offsets, and every one with lines blackened lost.
  int plain_variants = 0;
  for (const DepthCandidate& c : r.candidates) {
    if (c.name == "ratio_a0" || c.name == "refined_a0") {
      ++plain_variants;
      EXPECT_EQ(c.aggressiveness, 0.0);
      EXPECT_NE(c.verdict, "accepted") << c.name;
    }
  }
  EXPECT_GE(plain_variants, 1);
  EXPECT_EQ(plain_calls, 1);
  const DepthCandidate& chosen = r.best();
  EXPECT_EQ(chosen.name, "initial_a0");
  EXPECT_EQ(r.aggressiveness, 0.0);
  EXPECT_EQ(r.light(), s3.ratio.light_initial);
  // The offsets stay in the record (the bake stores them, shown at 0).
  EXPECT_EQ(chosen.offset_result.offset.size(), s3.d.mesh.vertex_count());
  const MatcherShading shading{s3.ratio.light_initial, {}, 0.0, nullptr};
  const std::vector<StereoMatchScore> here = MatchToonStereo(s3.eyes, std::span(&shading, 1));
  ASSERT_TRUE(chosen.matched && chosen.matched_lines);
  EXPECT_EQ(chosen.matcher.rmse_px, here[0].rmse_px);
  EXPECT_EQ(chosen.matcher_lines.rmse_px, here[0].rmse_px);  // its lines are empty
  EXPECT_EQ(chosen.offsets.mse_harmonic,
            s3.toon->Depth(s3.ratio.light_initial, {}, 0.0).mse_harmonic);
  EXPECT_EQ(r.in_range_offsets,
            s3.toon->InRange(s3.toon->Ratios(s3.ratio.light_initial, {}, 0.0).ratio));
}

// The absolute floor of the offsets' test (issue 23, session 9): the same scene as above, where
// the lines make the offsets lose with lines by several pixels; with a floor above that loss
// the offsets are kept without the polyphase grids, no light is tried without offsets, and the
// losses recorded are the full-size differences of the two shadings' scores.
TEST(OptimizeLightForDepth, AMatcherLossBelowTheFloorKeepsTheOffsets) {
  DentedStereo s3;
  const DepthErrorField plain_field = s3.Field(s3.ratio.light_initial, {}, 0.0);
  int calls = 0, plain_calls = 0;
  s3.p.eye_lines = s3.LinesKeeping(plain_field, &calls, &plain_calls);
  s3.o.offsets_floor_px = 100;  // above any RMSE of this scene
  const DepthLightSolution r = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_GE(r.start_plain, 0);
  EXPECT_EQ(r.start, 0);
  EXPECT_EQ(r.offsets_verdict, "accepted: no loss above the matcher's step");
  const DepthCandidate& none = r.candidates[r.start_plain];
  const DepthCandidate& with = r.candidates[0];
  ASSERT_TRUE(none.matched_lines && with.matched_lines);
  EXPECT_FALSE(none.matched_grids);
  EXPECT_EQ(r.offsets_matcher_lines_loss_px, with.matcher_lines.rmse_px - none.matcher_lines.rmse_px);
  EXPECT_EQ(r.offsets_matcher_loss_px, with.matcher.rmse_px - none.matcher.rmse_px);
  EXPECT_GT(r.offsets_matcher_lines_loss_px, 1.0);  // the loss the default floor rejects
  for (const DepthCandidate& c : r.candidates)
    EXPECT_TRUE(c.name != "ratio_a0" && c.name != "refined_a0") << c.name;
  EXPECT_GT(r.aggressiveness, 0.0);
}

// verify's bound (issue 23, session 10): every candidate, the start included, keeps its
// center-eye E_h without lines at most the initial light's without offsets × (1 + tolerance).
// With the tolerance just below the start's own change, the start with offsets fails and the
// initial light without offsets becomes the start; the chosen shading, re-measured here (its
// offsets recomputed by ComputeOffsets), is within the bound of the initial light measured
// here.
TEST(OptimizeLightForDepth, EveryChoiceKeepsVerifysBound) {
  DentedStereo s3;
  s3.o.offsets_against_none = false;  // the default
  const DepthLightSolution a = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  const double front = s3.toon->Depth(s3.ratio.light_initial, {}, 0.0).mse_harmonic;
  const OffsetResult initial_offsets =
      ComputeOffsets(s3.d.mesh, *s3.toon, s3.p.center, s3.ratio.light_initial, s3.p.offset);
  const double aggressiveness = s3.toon->toon().aggressiveness;
  const double with =
      s3.toon->Depth(s3.ratio.light_initial, initial_offsets.offset, aggressiveness).mse_harmonic;
  ASSERT_EQ(a.start, 0);
  EXPECT_DOUBLE_EQ(a.candidates[0].front_harmonic_change, with / front - 1);
  s3.o.front_harmonic_tolerance = with / front - 1 - 0.01;
  const DepthLightSolution b = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_GE(b.start_plain, 0);
  EXPECT_EQ(b.start, b.start_plain);
  EXPECT_EQ(b.candidates[b.start].name, "initial_a0");
  EXPECT_EQ(b.candidates[0].verdict, "rejected: harmonic against front");
  EXPECT_EQ(b.offsets_verdict, "rejected: harmonic against front");
  const DepthCandidate& c = b.best();
  const std::vector<double> offsets =
      c.aggressiveness > 0
          ? ComputeOffsets(s3.d.mesh, *s3.toon, s3.p.center, c.light, s3.p.offset).offset
          : std::vector<double>{};
  const double chosen = s3.toon->Depth(c.light, offsets, c.aggressiveness).mse_harmonic;
  EXPECT_LE(chosen, front * (1 + s3.o.front_harmonic_tolerance)) << c.name;
  EXPECT_EQ(b.candidates[b.start].front_harmonic_change, 0.0);  // front itself
  for (const DepthCandidate& k : b.candidates)
    if (k.verdict == "accepted") {
      EXPECT_LE(k.front_harmonic_change, s3.o.front_harmonic_tolerance) << k.name;
    }
  s3.o.front_harmonic_tolerance = -1;
  EXPECT_NE(ValidateDepthObjectiveOptions(s3.o), "");
}

// A start chosen with no candidate tested against it is matched at full resolution only (issue
// 20: only a verdict reads the polyphase grids), with the same full-resolution score as when a
// test matched its grids, and as the matcher run here on its images.
TEST(OptimizeLightForDepth, AnUntestedStartIsMatchedAtFullResolutionOnly) {
  DentedStereo s3;
  s3.o.offsets_against_none = false;  // the default: the start is the initial light with offsets
  const DepthLightSolution tested = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_NE(tested.chosen, tested.start) << "the scene must leave the start";
  const DepthCandidate& a = tested.candidates[tested.start];
  ASSERT_TRUE(a.matched && a.matched_grids);
  const std::size_t grids = 1 + static_cast<std::size_t>(s3.o.check_stride * s3.o.check_stride);
  EXPECT_EQ(a.matcher_grids.size(), grids);
  EXPECT_EQ(tested.best().matcher_grids.size(), grids);
  // Every turn's prior now outweighs any gain of the error and the distance steps are off: the
  // start ranks first.
  s3.o.prior_weight = 1e4;
  s3.o.distance_step = 1.0;
  const DepthLightSolution untested = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_EQ(untested.chosen, untested.start);
  // (the front light without offsets is measured for the bound, not tested: header "The front
  // light bounds the choice")
  for (const DepthCandidate& c : untested.candidates)
    EXPECT_TRUE(c.verdict == "start" || c.verdict == "not tested" ||
                (c.name == "initial_a0" && c.verdict == "reference: without offsets"))
        << c.name << " " << c.verdict;
  const DepthCandidate& b = untested.best();
  ASSERT_TRUE(b.matched);
  EXPECT_FALSE(b.matched_grids);
  EXPECT_EQ(b.matcher_grids.size(), 1u);
  EXPECT_EQ(b.matcher.rmse_px, a.matcher.rmse_px);
  const MatcherShading shading{b.light, b.offset_result.offset, b.aggressiveness, nullptr};
  EXPECT_EQ(b.matcher.rmse_px, MatchToonStereo(s3.eyes, std::span(&shading, 1))[0].rmse_px);
}

// Ties on J (issue 23, session 12): candidates whose J is within the harmonic verdict's
// tolerance of the first passing one's are tested too, and the one with the lowest pooled
// matcher change against the start is chosen. With a wide tolerance every passing candidate is
// a tie here; the pooled change of each accepted candidate against the start is re-measured
// in the test (MatchToonStereoGrids on the full resolution and its polyphase grids, exp of the
// mean log ratio of the RMSEs): the chosen one's is the lowest of them, and strictly lower than
// that of the first passing candidate by J (the choice without ties).
TEST(OptimizeLightForDepth, TiesOnJAreBrokenByTheMatcher) {
  DentedStereo s3;
  s3.o.offsets_against_none = false;  // the default
  s3.o.harmonic_tolerance = s3.o.nearest_tolerance = 0.9;
  const DepthLightSolution r = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  const DepthCandidate& start = r.candidates[r.start];
  auto grids = [&](const DepthCandidate& c) {
    const MatcherShading sh{c.light, c.offset_result.offset, c.aggressiveness, nullptr};
    return MatchToonStereoGrids(s3.eyes, std::span(&sh, 1), s3.o.check_stride)[0];
  };
  const std::vector<StereoMatchScore> s = grids(start);
  auto pooled = [&](const DepthCandidate& c) {
    const std::vector<StereoMatchScore> g = grids(c);
    double sum = 0;
    for (std::size_t i = 0; i < g.size(); ++i) sum += std::log(g[i].rmse_px / s[i].rmse_px);
    return std::expm1(sum / static_cast<double>(g.size()));
  };
  // The first passing candidate by J (ranked by the record's J; its verdict names the tie).
  int first = -1;
  double chosen_change = 0, first_change = 0;
  const double chosen_j = r.best().objective;
  int accepted = 0;
  for (int k = 0; k < static_cast<int>(r.candidates.size()); ++k) {
    const DepthCandidate& c = r.candidates[k];
    const bool passed = k == r.start || c.verdict.rfind("accepted", 0) == 0;
    std::printf("%s J %.4f %s\n", c.name.c_str(), c.objective, c.verdict.c_str());
    if (!passed) continue;
    ++accepted;
    const double change = k == r.start ? 0.0 : pooled(c);
    std::printf("  pooled matcher change (here) %+.2f%%\n", 100 * change);
    if (k == r.chosen) chosen_change = change;
    if (first < 0 || c.objective < r.candidates[first].objective) first = k, first_change = change;
  }
  ASSERT_GE(accepted, 2) << "the scene must have a tie";
  ASSERT_NE(first, r.chosen) << "the first by J must not be the matcher's best here";
  EXPECT_LT((1 + chosen_change) * (1 + s3.o.matcher_tolerance), 1 + first_change);
  for (int k = 0; k < static_cast<int>(r.candidates.size()); ++k) {
    const DepthCandidate& c = r.candidates[k];
    if (k == r.chosen || (k != r.start && c.verdict.rfind("accepted", 0) != 0)) continue;
    EXPECT_LE(chosen_change, k == r.start ? 0.0 : pooled(c)) << c.name;
  }
  EXPECT_GE(chosen_j, r.candidates[first].objective);
}

// The full-resolution matcher before a candidate other than the start is accepted (issue 23,
// session 14): the pooled five-grid verdict can pass a candidate that the bake's own images
// show worse than the start. Each shading's full-resolution RMSE is re-measured here
// (MatchToonStereo on its own offsets, recomputed by ComputeOffsets). With the default
// tolerance the chosen one is no worse than the start; with a tolerance just below the chosen
// one's own change (negative: it must be better by more) the same solve rejects it on that
// test alone and chooses a shading within the new bound; off (infinity), the pooled verdicts
// alone choose as with the default here.
TEST(OptimizeLightForDepth, AcceptanceComparesTheFullResolutionMatcher) {
  DentedStereo s3;
  s3.o.offsets_against_none = false;  // the default
  auto full = [&](const DepthCandidate& c) {
    const std::vector<double> offsets =
        c.aggressiveness > 0
            ? ComputeOffsets(s3.d.mesh, *s3.toon, s3.p.center, c.light, s3.p.offset).offset
            : std::vector<double>{};
    const MatcherShading sh{c.light, offsets, c.aggressiveness, nullptr};
    return MatchToonStereo(s3.eyes, std::span(&sh, 1))[0].rmse_px;
  };
  const DepthLightSolution a = OptimizeLightForDepth(s3.p, s3.ratio, {}, s3.o);
  ASSERT_NE(a.chosen, a.start) << "the scene must leave the start";
  const double start_px = full(a.candidates[a.start]);
  const double chosen_px = full(a.best());
  std::printf("default: %s %.4f px against the start's %.4f px (pooled %+.1f%%)\n",
              a.best().name.c_str(), chosen_px, start_px, 100 * a.best().matcher_change);
  EXPECT_LE(chosen_px, start_px * (1 + s3.o.full_matcher_tolerance));
  EXPECT_DOUBLE_EQ(a.best().matcher_full_change,
                   a.best().matcher.rmse_px / a.candidates[a.start].matcher.rmse_px - 1);
  ASSERT_GT(chosen_px, s3.o.offsets_floor_px);  // (the step would pass it)

  DepthObjectiveOptions tight = s3.o;
  tight.full_matcher_tolerance = chosen_px / start_px - 1 - 1e-3;
  ASSERT_EQ(ValidateDepthObjectiveOptions(tight), "");
  const DepthLightSolution b = OptimizeLightForDepth(s3.p, s3.ratio, {}, tight);
  for (const DepthCandidate& c : b.candidates)
    std::printf("tight: %s %s (full %+.2f%%, pooled %+.1f%%)\n", c.name.c_str(), c.verdict.c_str(),
                100 * c.matcher_full_change, 100 * c.matcher_change);
  int rejected = 0;
  for (const DepthCandidate& c : b.candidates)
    if (c.name == a.best().name) {
      EXPECT_EQ(c.verdict, "rejected: matcher at full resolution");
      EXPECT_LE(c.matcher_change, tight.matcher_tolerance);  // the pooled verdict passed it
      ++rejected;
    }
  EXPECT_EQ(rejected, 1);
  if (b.chosen != b.start) {
    EXPECT_LE(full(b.best()), start_px * (1 + tight.full_matcher_tolerance)) << b.best().name;
  }

  DepthObjectiveOptions off = s3.o;
  off.full_matcher_tolerance = std::numeric_limits<double>::infinity();
  const DepthLightSolution c = OptimizeLightForDepth(s3.p, s3.ratio, {}, off);
  EXPECT_EQ(c.best().name, a.best().name);
  for (const DepthCandidate& k : c.candidates) EXPECT_TRUE(std::isnan(k.matcher_full_change));
  off.full_matcher_tolerance = -1;
  EXPECT_NE(ValidateDepthObjectiveOptions(off).find("full-resolution"), std::string::npos);
}

TEST(OptimizeLightForDepth, ValidatesOptions) {
  DepthObjectiveOptions o;
  EXPECT_EQ(ValidateDepthObjectiveOptions(o), "");
  o.weight = 1.5;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("--objective-weight"), std::string::npos);
  o = {};
  o.front_matcher_tolerance = 1.0;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("front light bound"), std::string::npos);
  o = {};
  o.size = 8;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("--objective-size"), std::string::npos);
  o = {};
  o.objective = static_cast<LightObjective>(7);
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("unknown light objective"), std::string::npos);
  LightObjective obj;
  EXPECT_TRUE(ParseLightObjective("both", &obj));
  EXPECT_EQ(obj, LightObjective::kBoth);
  EXPECT_FALSE(ParseLightObjective("Depth", &obj));
  o = {};
  o.matcher_lines_tolerance = 1.0;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("matcher-with-lines"), std::string::npos);
}

}  // namespace
}  // namespace st
