// Issue 13's sanity check of both perceived-depth models (thesis §4.4; docs/depth.md): on a
// sphere, the concentric-ring light (front light whose bright disc covers half the sphere's
// image) reads in depth better than a side light with a bright share of 0.35. The issue
// measured 0.042 vs 0.127 (nearest) and 0.025 vs 0.130 (harmonic) with a numpy prototype.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/cpu_gbuffer.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

double BrightShare(const GBuffer& g, const Eigen::Vector3d& light) {
  std::size_t on = 0, all = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) continue;
    ++all;
    const Eigen::Vector3d p = g.position[i].cast<double>();
    on += (light - p).normalized().dot(g.normal[i].cast<double>()) > 0.5;
  }
  return double(on) / double(all);
}

// Bisection on a monotone one-parameter family of lights for a bright share.
template <typename F>
Eigen::Vector3d LightWithShare(const GBuffer& g, double share, double lo, double hi, F light_at) {
  const bool increasing = BrightShare(g, light_at(hi)) > BrightShare(g, light_at(lo));
  for (int i = 0; i < 50; ++i) {
    const double m = 0.5 * (lo + hi);
    ((BrightShare(g, light_at(m)) < share) == increasing ? lo : hi) = m;
  }
  return light_at(0.5 * (lo + hi));
}

struct Both {
  double nearest, harmonic;
};

// Both metrics through the toon evaluator (lib/toon), the path every stage measures with.
Both Measure(const test::CpuScene& scene, const Eigen::Vector3d& light) {
  const ToonEvaluator ev(Mesh{}, scene.gbuffer, scene.segmentation, ToonParams{});
  const DepthMetrics m = ev.Depth(light, {}, 0.0);
  return {m.mse, m.mse_harmonic};
}

TEST(SphereLighting, ConcentricRingBeatsSideLightUnderBothModels) {
  const test::CpuScene scene = test::SphereScene(256);
  const GBuffer& g = scene.gbuffer;
  // Ring: a light on the view axis; its distance sets the bright disc's size.
  const Eigen::Vector3d ring =
      LightWithShare(g, 0.50, 1.05, 50.0, [](double d) { return Eigen::Vector3d(0, 0, d); });
  // Side: at distance 3 (the eye's), turned about the vertical axis.
  const Eigen::Vector3d side = LightWithShare(g, 0.35, 0.0, M_PI / 2, [](double a) {
    return Eigen::Vector3d(3 * std::sin(a), 0, 3 * std::cos(a));
  });
  ASSERT_NEAR(BrightShare(g, ring), 0.50, 0.01);
  ASSERT_NEAR(BrightShare(g, side), 0.35, 0.01);
  const Both r = Measure(scene, ring), s = Measure(scene, side);
  std::printf("ring: nearest %.4f harmonic %.4f; side: nearest %.4f harmonic %.4f\n", r.nearest,
              r.harmonic, s.nearest, s.harmonic);
  // Approximately the numbers (a different rasterization and feature rule).
  EXPECT_NEAR(r.nearest, 0.042, 0.02);
  EXPECT_NEAR(s.nearest, 0.127, 0.05);
  EXPECT_NEAR(r.harmonic, 0.025, 0.015);
  EXPECT_NEAR(s.harmonic, 0.130, 0.05);
  // The ordering with a margin: the ring's error is less than half the side light's.
  EXPECT_LT(r.nearest, 0.5 * s.nearest) << r.nearest << " vs " << s.nearest;
  EXPECT_LT(r.harmonic, 0.5 * s.harmonic) << r.harmonic << " vs " << s.harmonic;
}

}  // namespace
}  // namespace st
