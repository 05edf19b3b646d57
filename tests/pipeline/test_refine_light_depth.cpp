// The depth objective (lib/pipeline/refine_light_depth.h) on an analytic sphere: from a side
// light it moves toward the concentric-ring lighting (which both depth models prefer,
// tests/depth/test_sphere_lighting.cpp), never returns a worse light than its start, and is
// identical for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>

#include "core/parallel.h"
#include "pipeline/refine_light_depth.h"
#include "support/cpu_gbuffer.h"

namespace st {
namespace {

struct Fixture {
  test::CpuScene scene = test::SphereScene(128);
  LightProblem problem{scene.gbuffer, scene.segmentation};
  Mesh mesh;  // no offsets: the CPU scene has no mesh
  DepthProblem Problem() const {
    DepthProblem p;
    p.mesh = &mesh;
    p.gbuffer = &scene.gbuffer;
    p.reduced = &scene.gbuffer;
    p.segments = &scene.segmentation;
    p.light_problem = &problem;
    p.camera_up = Eigen::Vector3d::UnitY();
    p.scene_center = Eigen::Vector3d::Zero();
    p.scene_radius = 1.0;
    p.offsets = false;
    return p;
  }
};

LightSolution SideLight(double angle_deg) {
  const double a = angle_deg * M_PI / 180;
  LightSolution s;
  s.light_initial = s.light = Eigen::Vector3d(3 * std::sin(a), 0, 3 * std::cos(a));
  return s;
}

TEST(RefineLightForDepth, MovesASideLightTowardTheRingAndNeverGetsWorse) {
  const Fixture f;
  DepthObjectiveOptions o;
  o.objective = LightObjective::kDepth;
  const LightSolution start = SideLight(70);
  const DepthRefinement r = RefineLightForDepth(f.Problem(), start, {}, o);
  ASSERT_EQ(r.candidates.size(), 3u);
  EXPECT_EQ(r.best().name, "refined");
  EXPECT_LE(r.evaluations, o.max_evaluations);
  for (const DepthCandidate& c : r.candidates) EXPECT_LE(r.best().objective, c.objective);
  // The side light's harmonic error is several times the ring's; the refined one is well
  // below the start, and the light turned toward the view axis.
  EXPECT_LT(r.best().plain.mse_harmonic, 0.7 * r.candidates[1].plain.mse_harmonic);
  EXPECT_LT(std::abs(r.light.x() / r.light.norm()), std::sin(70 * M_PI / 180) - 0.1);
  EXPECT_LT(r.objective_reduced_end, r.objective_reduced_start);
}

TEST(RefineLightForDepth, KeepsTheStartWhenNothingIsBetterAndIsThreadInvariant) {
  const Fixture f;
  DepthObjectiveOptions o;
  o.objective = LightObjective::kBoth;
  o.weight = 0.5;
  o.max_evaluations = 12;
  const LightSolution start = SideLight(30);
  SetThreadCount(1);
  const DepthRefinement a = RefineLightForDepth(f.Problem(), start, {}, o);
  SetThreadCount(2);
  const DepthRefinement b = RefineLightForDepth(f.Problem(), start, {}, o);
  SetThreadCount(0);
  EXPECT_EQ(a.light, b.light);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k)
    EXPECT_EQ(a.candidates[k].objective, b.candidates[k].objective);
  EXPECT_LE(a.best().objective, a.candidates[0].objective);
  EXPECT_LE(a.best().objective, a.candidates[1].objective);
  // Weight 0: only the ratio cost (and the prior) counts; still the best candidate is kept.
  o.weight = 0;
  const DepthRefinement c = RefineLightForDepth(f.Problem(), start, {}, o);
  for (const DepthCandidate& k : c.candidates) EXPECT_LE(c.best().objective, k.objective);
}

TEST(RefineLightForDepth, ValidatesOptions) {
  DepthObjectiveOptions o;
  EXPECT_EQ(ValidateDepthObjectiveOptions(o), "");
  o.weight = 1.5;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("--objective-weight"), std::string::npos);
  o = {};
  o.size = 8;
  EXPECT_NE(ValidateDepthObjectiveOptions(o).find("--objective-size"), std::string::npos);
  LightObjective obj;
  EXPECT_TRUE(ParseLightObjective("both", &obj));
  EXPECT_EQ(obj, LightObjective::kBoth);
  EXPECT_FALSE(ParseLightObjective("Depth", &obj));
}

}  // namespace
}  // namespace st
