// Light stage (lib/light): evaluation, the four solvers, coherent keyframes, the report.
// Scenes are CPU ray casts with exact normals (tests/support/cpu_gbuffer.h), no GL.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "core/parallel.h"
#include "light/ceres_light.h"
#include "light/light_problem.h"
#include "light/light_report.h"
#include "light/optimize_light.h"
#include "support/cpu_gbuffer.h"

namespace st {
namespace {

using test::CpuScene;
const std::vector<const ceres::Manifold*>* const kNoManifolds = nullptr;

// The mesh-level scene scale the CLI passes (bounding sphere of the unit sphere).
LightOptions SphereOptions(const std::string& solver) {
  LightOptions o;
  EXPECT_TRUE(ParseLightSolver(solver, &o.solver)) << solver;
  o.scene_center = Eigen::Vector3d::Zero();
  o.scene_radius = 1.0;
  return o;
}

const CpuScene& Sphere() {
  static const CpuScene s = test::SphereScene(160);
  return s;
}
const CpuScene& Dented() {
  static const CpuScene s = test::DentedSphereScene(200);
  return s;
}
const CpuScene& ThreeSpheres() {
  static const CpuScene s = test::ThreeSpheresScene(200);
  return s;
}

int InRangeCount(const LightSolution& s, const ToonParams& t = {}) {
  int n = 0;
  for (const auto& g : s.segments) n += RatioInRange(g.ratio, t) ? 1 : 0;
  return n;
}

// --- the CPU G-buffer the tests stand on ---------------------------------------------------

TEST(CpuGBuffer, SphereHasExactNormalsAndOneSegment) {
  const CpuScene& s = Sphere();
  ASSERT_EQ(s.segmentation.count(), 1u);
  std::int64_t covered = 0;
  for (std::size_t i = 0; i < s.gbuffer.pixel_count(); ++i) {
    if (!s.gbuffer.covered(i)) continue;
    ++covered;
    const Eigen::Vector3f& p = s.gbuffer.position[i];
    EXPECT_NEAR(p.norm(), 1.0f, 1e-5f);
    EXPECT_NEAR((s.gbuffer.normal[i] - p).norm(), 0.0f, 1e-5f);
  }
  EXPECT_EQ(covered, s.segmentation.sizes[0]);
  // Disk of radius tan(asin(1/3))/tan(20°) · 80 px ≈ 77.7 px: area ≈ 18960 px.
  EXPECT_NEAR(static_cast<double>(covered), 18960, 200);
}

TEST(CpuGBuffer, DentedSphereHasBodyRingAndBowl) {
  const CpuScene& s = Dented();
  ASSERT_EQ(s.segmentation.count(), 3u);
  // Body first (top rows), then ring, then bowl; bowl is the smallest.
  EXPECT_GT(s.segmentation.sizes[0], s.segmentation.sizes[1]);
  EXPECT_GT(s.segmentation.sizes[1], s.segmentation.sizes[2]);
  EXPECT_GT(s.segmentation.sizes[2], 1000);
}

// --- evaluation -----------------------------------------------------------------------------

TEST(LightProblem, GradientIsEquation42) {
  // Two pixels in one segment: the summed gradient must equal the finite difference of
  // Σ L·N (unclamped) with respect to the light position.
  GBuffer g;
  g.Resize(2, 1);
  g.position = {Eigen::Vector3f(0.1f, 0.2f, 0.9f), Eigen::Vector3f(-0.3f, 0.1f, 0.5f)};
  g.normal = {Eigen::Vector3f(0.2f, 0.1f, 1.f).normalized(),
              Eigen::Vector3f(-0.5f, 0.3f, 0.7f).normalized()};
  g.triangle = {0, 1};
  Segmentation seg;
  seg.width = 2;
  seg.height = 1;
  seg.label = {0, 0};
  seg.sizes = {2};
  LightProblem p(g, seg);
  const Eigen::Vector3d light(0.7, 1.1, 2.3);
  LightEvaluation e;
  p.Evaluate(light, &e);
  auto sum_ln = [&](const Eigen::Vector3d& l) {
    double s = 0;
    for (int i = 0; i < 2; ++i)
      s += (l - g.position[i].cast<double>()).normalized().dot(g.normal[i].cast<double>());
    return s;
  };
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-5;
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * h;
    EXPECT_NEAR(e.gradient[0][j], (sum_ln(light + d) - sum_ln(light - d)) / (2 * h), 1e-5);
  }
}

TEST(LightProblem, SphereLitFromCameraIsMostlyBright) {
  LightProblem p(Sphere().gbuffer, Sphere().segmentation);
  LightEvaluation e;
  p.Evaluate(Sphere().gbuffer.eye, &e);
  // Light at the eye (0,0,3): a point at polar angle θ is bright while
  // 3cosθ − 1 > 0.5·√(10 − 6cosθ), i.e. cosθ > 0.73, of the visible cap cosθ > 1/3: the
  // projected share is 0.726 (measured 0.7264).
  EXPECT_NEAR(e.ratio[0], 0.726, 0.01);
  EXPECT_LT(e.ratio[0], 1.0);
  // The summed gradient of a front-lit sphere points along the view axis, by symmetry.
  EXPECT_LT(std::hypot(e.gradient[0].x(), e.gradient[0].y()), 1e-3 * std::abs(e.gradient[0].z()));
  // Smooth pass: same hard count, and a fraction approaching the hard one as width shrinks.
  SmoothLightEvaluation s;
  p.EvaluateSmooth(Sphere().gbuffer.eye, 0.01, &s);
  EXPECT_EQ(s.bright[0], e.bright[0]);
  EXPECT_NEAR(s.fraction[0], e.ratio[0], 0.02);
}

TEST(LightProblem, BitIdenticalForAnyThreadCount) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  const Eigen::Vector3d light(0.4, -0.7, 2.5);
  LightEvaluation a, b;
  SmoothLightEvaluation sa, sb;
  SetThreadCount(1);
  p.Evaluate(light, &a);
  p.EvaluateSmooth(light, 0.1, &sa);
  SetThreadCount(2);
  p.Evaluate(light, &b);
  p.EvaluateSmooth(light, 0.1, &sb);
  SetThreadCount(0);
  EXPECT_EQ(a.bright, b.bright);
  for (std::size_t s = 0; s < a.gradient.size(); ++s) {
    EXPECT_EQ(std::memcmp(a.gradient[s].data(), b.gradient[s].data(), sizeof(double) * 3), 0);
    EXPECT_EQ(std::memcmp(sa.d_fraction[s].data(), sb.d_fraction[s].data(), sizeof(double) * 3), 0);
    EXPECT_EQ(sa.fraction[s], sb.fraction[s]);
  }
}

// --- solvers on a front-lit sphere ----------------------------------------------------------

class SphereSolver : public ::testing::TestWithParam<const char*> {};

TEST_P(SphereSolver, EndsInRangeAndKeepsTheStartSide) {
  const LightOptions o = SphereOptions(GetParam());
  LightProblem p(Sphere().gbuffer, Sphere().segmentation);
  const LightSolution s = OptimizeLight(p, o);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.in_range_initial, 0.0);
  EXPECT_NEAR(s.segments[0].ratio_initial, 0.726, 0.01);
  EXPECT_GE(s.segments[0].ratio, ToonParams{}.ratio_lo);
  EXPECT_LE(s.segments[0].ratio, ToonParams{}.ratio_hi);
  EXPECT_EQ(s.in_range, 1.0);
  // Artist control: the light stays on the side of the sphere it started on.
  EXPECT_GT(s.light.dot(s.light_initial), 0.0);
  EXPECT_EQ(s.light_initial, Sphere().gbuffer.eye);
  // Trace: the start first, then one entry per recorded iterate.
  ASSERT_FALSE(s.trace.empty());
  EXPECT_EQ(s.trace.front()[0], s.segments[0].ratio_initial);
  EXPECT_EQ(s.trace.size(), s.trace_light.size());
}

INSTANTIATE_TEST_SUITE_P(Light, SphereSolver, ::testing::Values("anneal", "thesis", "ceres"));

TEST(Solvers, RandomRespectsItsCap) {
  LightOptions o = SphereOptions("random");
  o.random_iterations = 7;
  LightProblem p(Sphere().gbuffer, Sphere().segmentation);
  const LightSolution s = OptimizeLight(p, o);
  EXPECT_LE(s.iterations, 7);
  EXPECT_EQ(s.evaluations, s.iterations + 1);
  // The returned light is the best sample: never worse than the start.
  EXPECT_GE(s.in_range, s.in_range_initial);
}

TEST(Solvers, ThesisStepScheduleIsOneEighthTimes31Over32) {
  // With a range no point light can reach (the rim is never lit at L·N > 0.5), the walk
  // takes all 64 steps; consecutive recorded lights are radius/8·(31/32)^i apart.
  LightOptions o = SphereOptions("thesis");
  ToonParams t;
  t.ratio_lo = 0.99;
  t.ratio_hi = 1.0;
  o.return_best = false;
  LightProblem p(Sphere().gbuffer, Sphere().segmentation, t);
  const LightSolution s = OptimizeLight(p, o);
  ASSERT_EQ(s.iterations, 64);
  ASSERT_EQ(s.trace_light.size(), 65u);
  for (int i = 0; i < 64; ++i)
    EXPECT_NEAR((s.trace_light[i + 1] - s.trace_light[i]).norm(), 0.125 * std::pow(31.0 / 32, i),
                1e-12);
  EXPECT_EQ(s.light, s.light_last);
}

TEST(Solvers, DeterministicAcrossRunsAndThreads) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  for (const char* solver : {"random", "anneal", "thesis", "ceres"}) {
    LightOptions o = SphereOptions(solver);
    SetThreadCount(1);
    const LightSolution a = OptimizeLight(p, o);
    SetThreadCount(2);
    const LightSolution b = OptimizeLight(p, o);
    const LightSolution c = OptimizeLight(p, o);
    SetThreadCount(0);
    EXPECT_EQ(std::memcmp(a.light.data(), b.light.data(), sizeof(double) * 3), 0) << solver;
    EXPECT_EQ(std::memcmp(b.light.data(), c.light.data(), sizeof(double) * 3), 0) << solver;
    EXPECT_EQ(a.evaluations, b.evaluations) << solver;
    EXPECT_EQ(LightSolutionToJson(a, 0, true).dump(), LightSolutionToJson(c, 0, true).dump())
        << solver;
  }
}

TEST(Solvers, SeedChangesRandomButNotThesis) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  LightOptions o = SphereOptions("random");
  const LightSolution a = OptimizeLight(p, o);
  o.seed = 2;
  const LightSolution b = OptimizeLight(p, o);
  EXPECT_NE(a.trace_light[1], b.trace_light[1]);
  o.solver = LightSolver::kThesis;
  const LightSolution c = OptimizeLight(p, o);
  o.seed = 1;
  EXPECT_EQ(c.light, OptimizeLight(p, o).light);
}

// --- dented sphere (thesis Fig. 5.9) --------------------------------------------------------

TEST(Solvers, DentEndsInRangeWithConstantWeights) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  for (const char* solver : {"thesis", "ceres"}) {
    const LightOptions o = SphereOptions(solver);
    const LightSolution s = OptimizeLight(p, o);
    ASSERT_EQ(s.segments.size(), 3u);
    // Front light leaves the dent (ring 1, bowl 2) almost fully bright.
    EXPECT_GT(s.segments[1].ratio_initial, 0.9) << solver;
    EXPECT_GT(s.segments[2].ratio_initial, 0.9) << solver;
    for (int seg : {1, 2}) {
      EXPECT_GE(s.segments[seg].ratio, ToonParams{}.ratio_lo) << solver << " segment " << seg;
      EXPECT_LE(s.segments[seg].ratio, ToonParams{}.ratio_hi) << solver << " segment " << seg;
    }
    EXPECT_GT(s.light.dot(s.light_initial), 0.0) << solver;
  }
}

TEST(Solvers, ReturnBestIsNeverWorseThanLast) {
  LightProblem p(ThreeSpheres().gbuffer, ThreeSpheres().segmentation);
  for (const char* solver : {"anneal", "thesis", "ceres"}) {
    const LightSolution s = OptimizeLight(p, SphereOptions(solver));
    EXPECT_GE(s.in_range, s.in_range_last) << solver;
    EXPECT_GE(s.in_range, s.in_range_initial) << solver;
  }
}

TEST(Solvers, CeresPutsAtLeastAsManySegmentsInRangeAsThesis) {
  const std::vector<const CpuScene*> scenes = {&Sphere(), &Dented(), &ThreeSpheres()};
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    LightProblem p(scenes[i]->gbuffer, scenes[i]->segmentation);
    for (SegmentWeight w : {SegmentWeight::kConstant, SegmentWeight::kArea}) {
      LightOptions o;  // scene scale from the G-buffer, as for an unknown mesh
      o.weight = w;
      o.solver = LightSolver::kThesis;
      const LightSolution t = OptimizeLight(p, o);
      o.solver = LightSolver::kCeres;
      const LightSolution c = OptimizeLight(p, o);
      EXPECT_GE(InRangeCount(c), InRangeCount(t)) << "scene " << i;
      EXPECT_EQ(c.in_range, 1.0) << "scene " << i;
    }
  }
}

TEST(Solvers, StartLightIsTheArtistsChoice) {
  // A start from the upper left (ratio 0.30, too dark) ends in range on the front side; the
  // seed scan of the ceres solver may rotate it by up to 60° (docs/light.md).
  LightOptions o = SphereOptions("ceres");
  o.start_light = Eigen::Vector3d(-2, 2, 2);
  LightProblem p(Sphere().gbuffer, Sphere().segmentation);
  const LightSolution s = OptimizeLight(p, o);
  EXPECT_EQ(s.light_initial, *o.start_light);
  EXPECT_NEAR(s.segments[0].ratio_initial, 0.30, 0.01);
  EXPECT_EQ(s.in_range, 1.0);
  EXPECT_GE(s.light.normalized().dot(o.start_light->normalized()), 0.5 - 1e-9);
  // The thesis walk follows the gradient from the start and stays closer to it.
  o.solver = LightSolver::kThesis;
  const LightSolution t = OptimizeLight(p, o);
  EXPECT_EQ(t.in_range, 1.0);
  EXPECT_GT(t.light.normalized().dot(o.start_light->normalized()), 0.5);
}

TEST(Solvers, ValidateRejectsBadOptions) {
  LightOptions o;
  EXPECT_EQ(ValidateLightOptions(o), "");
  LightSolver solver;
  EXPECT_FALSE(ParseLightSolver("newton", &solver));
  EXPECT_TRUE(ParseLightSolver("anneal", &solver));
  EXPECT_EQ(solver, LightSolver::kAnneal);
  EXPECT_STREQ(LightSolverName(solver), "anneal");
  o.solver = static_cast<LightSolver>(11);
  EXPECT_NE(ValidateLightOptions(o).find("unknown solver"), std::string::npos);
  o = {};
  ToonParams t;
  EXPECT_EQ(ValidateToonParams(t), "");
  t.ratio_lo = 0.7;
  EXPECT_NE(ValidateToonParams(t).find("--ratio"), std::string::npos);
  t = {};
  t.threshold = 1.0;
  EXPECT_NE(ValidateToonParams(t).find("--threshold"), std::string::npos);
  o = {};
  o.ceres_widths = {0.1, 0.0};
  EXPECT_NE(ValidateLightOptions(o), "");
}

// --- the ceres cost functions' analytic Jacobians -------------------------------------------

TEST(CeresLight, SegmentJacobianMatchesNumericDifferences) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  std::vector<double> w(p.segment_count(), 1.0);
  // The pixel loop runs in float. GradientChecker differentiates with Ridders' method, whose
  // extrapolation to ever smaller steps ends in rounding noise (~1e-8 in a fraction): start
  // at 1e-3 and extrapolate only a few times.
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 1e-3;
  nd.max_num_ridders_extrapolations = 3;
  // Points where all three segments are outside the shrunk range (hinge active).
  for (double saturation : {0.0, 0.05}) {
    LightOptions o = SphereOptions("ceres");
    o.ceres_saturation = saturation;
    for (double width : {0.3, 0.1}) {
      for (const Eigen::Vector3d& x :
           {Eigen::Vector3d(0.05, 0.05, 3), Eigen::Vector3d(0.8, 0.5, 1.6),
            Eigen::Vector3d(-1.5, 0.3, 1)}) {
        LightSegmentsCost cost(p, o, Eigen::Vector3d::Zero(), 1.0, w);
        cost.set_width(width);
        ceres::GradientChecker checker(&cost, kNoManifolds, nd);
        ceres::GradientChecker::ProbeResults r;
        const double* params[] = {x.data()};
        // Components near zero need 2e-2 relative; a wrong formula is off by O(1).
        EXPECT_TRUE(checker.Probe(params, 2e-2, &r))
            << "saturation " << saturation << " width " << width << "\n"
            << r.error_log;
      }
    }
  }
}

TEST(CeresLight, PriorAndCoherenceJacobians) {
  ceres::NumericDiffOptions nd;
  {
    LightPriorCost cost(Eigen::Vector3d(0.3, 0.4, 1).normalized(), 0.2, 2.5);
    ceres::GradientChecker checker(&cost, kNoManifolds, nd);
    ceres::GradientChecker::ProbeResults r;
    const Eigen::Vector3d x(0.5, -0.7, 1.4);  // |x| < 2.5: distance term active
    const double* params[] = {x.data()};
    EXPECT_TRUE(checker.Probe(params, 1e-6, &r)) << r.error_log;
  }
  {
    const CameraFrame a = CameraFrame::LookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0});
    const CameraFrame b = CameraFrame::LookAt({2, 0.5, 2}, {0, 0, 0}, {0, 1, 0});
    LightCoherenceCost cost(3.0, a, {0.1, 0, 0}, 1.2, b, {0, 0.2, 0}, 0.9, 1.05);
    ceres::GradientChecker checker(&cost, kNoManifolds, nd);
    ceres::GradientChecker::ProbeResults r;
    const Eigen::Vector3d xa(0.5, -0.7, 1.4), xb(-0.2, 0.9, 2.0);
    const double* params[] = {xa.data(), xb.data()};
    EXPECT_TRUE(checker.Probe(params, 1e-6, &r)) << r.error_log;
  }
}

TEST(CameraFrame, LookAtMapsTheEyeToTheOriginAndTheTargetToMinusZ) {
  const CameraFrame f = CameraFrame::LookAt({1, 2, 3}, {1, 2, 0}, {0, 1, 0});
  EXPECT_NEAR(f.ToCamera({1, 2, 3}).norm(), 0, 1e-12);
  EXPECT_NEAR((f.ToCamera({1, 2, 0}) - Eigen::Vector3d(0, 0, -3)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.ToCamera({2, 2, 3}) - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-12);
}

// --- keyframes ------------------------------------------------------------------------------

TEST(Keyframes, CoherentWeightPullsTheCameraFrameLightsTogether) {
  // Two keyframes orbiting the dented sphere by 25°; each starts front-lit.
  test::CpuCamera c0, c1;
  c1.eye = Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d::UnitY()) * c0.eye;
  const CpuScene s0 = test::DentedSphereScene(128, c0);
  const CpuScene s1 = test::DentedSphereScene(128, c1);
  LightProblem p0(s0.gbuffer, s0.segmentation), p1(s1.gbuffer, s1.segmentation);
  const std::vector<CameraFrame> frames = {CameraFrame::LookAt(c0.eye, c0.target, c0.up),
                                           CameraFrame::LookAt(c1.eye, c1.target, c1.up)};
  const LightOptions o = SphereOptions("ceres");
  auto gap = [&](const std::vector<LightSolution>& s) {
    return (frames[0].ToCamera(s[0].light) - frames[1].ToCamera(s[1].light)).norm();
  };
  const auto alone = OptimizeLightKeyframes({&p0, &p1}, frames, {o, o}, 0.0);
  const auto joint = OptimizeLightKeyframes({&p0, &p1}, frames, {o, o}, 10.0);
  ASSERT_EQ(joint.size(), 2u);
  EXPECT_EQ(alone[0].light, OptimizeLight(p0, o).light);  // W = 0: each keyframe alone
  EXPECT_LT(gap(joint), 0.5 * gap(alone));
  for (const auto& s : joint) EXPECT_GT(s.in_range, 0.5);
}

// --- report ---------------------------------------------------------------------------------

TEST(LightReport, KeyframeFragmentHasTheBakeReportFields) {
  LightProblem p(Dented().gbuffer, Dented().segmentation);
  const LightSolution s = OptimizeLight(p, SphereOptions("thesis"));
  const nlohmann::json j = LightSolutionToJson(s, 1.5);
  for (const char* key : {"time", "solver", "iterations", "light_initial", "light", "segments",
                          "in_range_initial", "in_range"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["solver"], "thesis");
  EXPECT_EQ(j["time"], 1.5);
  ASSERT_EQ(j["segments"].size(), 3u);
  EXPECT_EQ(j["segments"][2]["id"], 2);
  EXPECT_EQ(j["segments"][2]["pixels"], s.segments[2].pixels);
  EXPECT_EQ(j["segments"][2]["ratio"], s.segments[2].ratio);
  EXPECT_FALSE(j.contains("trace"));
  EXPECT_EQ(LightSolutionToJson(s, 0, true)["trace"].size(), s.trace.size());
}

}  // namespace
}  // namespace st
