// Apparent ridges (lib/lines/apparent_ridges.h): analytic sphere and ellipsoid, the
// derivative against finite differences, thread-count invariance on a shared mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "core/parallel.h"
#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "lines/view_dependent_curvature.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

// On a sphere of radius R, q1 = 1/(R² (n·w)²) exactly (JDA07 eq. 3 with S = I/R).
TEST(ViewDependentCurvature, SphereMatchesClosedForm) {
  const Mesh m = test::Icosphere(2.0, 4);
  const CurvatureField c = ComputeCurvature(m);
  const Eigen::Vector3d eye(0, 0, 7);
  const ViewDependentCurvature v = ComputeViewDependentCurvature(m, c, eye);
  int checked = 0;
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const Eigen::Vector3d p = m.positions[i];
    const double ndotv = (p / p.norm()).dot((eye - p).normalized());
    if (ndotv < 0.2) continue;
    const double expect = 1.0 / (4.0 * ndotv * ndotv);
    EXPECT_NEAR(v.q1[i], expect, 0.03 * expect) << i;
    EXPECT_NEAR(v.ndotv[i], ndotv, 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

// The analytic derivative of q1 (curvature derivative tensor + change of the view) agrees
// with a finite difference of q1 along t1 evaluated through the mesh's own q1 field on a
// smooth, anisotropic surface.
TEST(ViewDependentCurvature, DerivativeMatchesFiniteDifferences) {
  const Mesh m = test::Ellipsoid(1.0, 0.7, 0.45, 5);
  const CurvatureField c = ComputeCurvature(m);
  const Eigen::Vector3d eye(0.3, 0.4, 4.0);
  const ViewDependentCurvature v = ComputeViewDependentCurvature(m, c, eye);
  // Reference: the one-sided difference of the mesh's own q1 towards the one-ring
  // neighbour best aligned with ±t1 (rtsc's estimator), divided by |n·w| as Dt1q1 is.
  std::vector<std::vector<std::uint32_t>> ring(m.vertex_count());
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) ring[t[k]].push_back(t[(k + 1) % 3]);
  int agree = 0, total = 0;
  std::vector<double> ratio;
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    if (v.ndotv[i] < 0.3) continue;
    double best = 0;
    std::uint32_t bj = 0;
    for (std::uint32_t j : ring[i]) {
      const Eigen::Vector3d d = m.positions[j] - m.positions[i];
      const double a = d.normalized().dot(v.t1[i]);
      if (std::abs(a) > std::abs(best)) {
        best = a;
        bj = j;
      }
    }
    if (std::abs(best) < 0.9) continue;
    const Eigen::Vector3d d = m.positions[bj] - m.positions[i];
    const double fd = (v.q1[bj] - v.q1[i]) / (d.dot(v.t1[i]) * std::abs(v.ndotv[i]));
    if (std::abs(fd) < 0.2 * (std::abs(v.Dt1q1[i]) + 1e-9) || std::abs(v.Dt1q1[i]) < 0.05) continue;
    ++total;
    agree += (fd > 0) == (v.Dt1q1[i] > 0);
    ratio.push_back(fd / v.Dt1q1[i]);
  }
  ASSERT_GT(total, 200);
  EXPECT_GT(agree, 0.95 * total) << agree << " of " << total;
  std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
  const double median = ratio[ratio.size() / 2];
  EXPECT_GT(median, 0.8);
  EXPECT_LT(median, 1.25);
  std::cout << "sign agreement " << agree << "/" << total << ", median fd/analytic " << median
            << "\n";
}

// Sphere: q1 grows monotonically towards the silhouette, so with no threshold at all the
// only maxima are at the silhouette (JDA07 §3: apparent ridges include the contours).
TEST(ApparentRidges, SphereOnlyAtSilhouette) {
  const Mesh m = test::Icosphere(1.0, 5);
  const CurvatureField c = ComputeCurvature(m);
  const Eigen::Vector3d eye(0, 0, 4);
  RidgeOptions o;
  o.threshold = 0;  // every maximum passes
  const ApparentRidges r = FindApparentRidges(m, c, eye, o);
  ASSERT_GT(r.segments.size(), 50u);
  double worst = 0;
  for (const RidgeSegment& s : r.segments)
    for (const Eigen::Vector3d& p : {s.p0, s.p1}) {
      const double ndotv = p.normalized().dot((eye - p).normalized());
      EXPECT_LT(std::abs(ndotv), 0.12) << p.transpose();
      worst = std::max(worst, std::abs(ndotv));
    }
  std::cout << r.segments.size() << " segments, max |n.w| at an end " << worst << "\n";
  // The default threshold (rtsc): feature size = min(0.01 / 1, 0.05 · 1) = 0.01.
  const ApparentRidges d = FindApparentRidges(m, c, eye);
  EXPECT_NEAR(d.feature_size, 0.01, 1e-3);
  EXPECT_NEAR(d.T, 0.1 / (d.feature_size * d.feature_size), 1e-6);
  for (const RidgeSegment& s : d.segments) {
    EXPECT_GE(s.s0, 0);
    EXPECT_LT(s.s0, 1);
    EXPECT_TRUE(s.s0 > 0 || s.s1 > 0);
  }
}

// Lowering the threshold at some vertices only adds segments, and a uniform per-vertex
// array equals the scalar threshold.
TEST(ApparentRidges, PerVertexThreshold) {
  Mesh m = test::DentedSphere(1.0, 5,
                              {{Eigen::Vector3d(0, 0, 1), 0.6, 0.15},
                               {Eigen::Vector3d(0.6, 0.0, 0.8).normalized(), 0.4, 0.1}});
  const CurvatureField c = ComputeCurvature(m);
  const Eigen::Vector3d eye(0.5, 0.3, 4);
  RidgeOptions o;
  o.feature_size = 0.05;
  const ApparentRidges base = FindApparentRidges(m, c, eye, o);
  RidgeOptions u = o;
  u.vertex_threshold.assign(m.vertex_count(), o.threshold);
  const ApparentRidges same = FindApparentRidges(m, c, eye, u);
  ASSERT_EQ(same.segments.size(), base.segments.size());
  for (std::size_t i = 0; i < base.segments.size(); ++i) {
    EXPECT_EQ(same.segments[i].p0, base.segments[i].p0);
    EXPECT_EQ(same.segments[i].s1, base.segments[i].s1);
  }
  RidgeOptions lower = u;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    if (m.positions[v].z() > 0.5) lower.vertex_threshold[v] = 0.01;
  const ApparentRidges more = FindApparentRidges(m, c, eye, lower);
  EXPECT_GT(more.segments.size(), base.segments.size());
}

TEST(ApparentRidges, IdenticalAcrossThreadCounts) {
  Result<LoadedMesh> loaded = LoadMesh(test::SharedMeshPath("spot.obj"));
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const Mesh m = SubdivideLoop(loaded->mesh, 1);
  const Eigen::Vector3d eye(2.0, 0.8, 2.5);
  std::vector<ApparentRidges> runs;
  for (int threads : {1, 2, 3}) {
    SetThreadCount(threads);
    const CurvatureField c = ComputeCurvature(m);
    runs.push_back(FindApparentRidges(m, c, eye));
  }
  SetThreadCount(0);
  ASSERT_GT(runs[0].segments.size(), 100u);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].segments.size(), runs[0].segments.size());
    EXPECT_EQ(runs[r].feature_size, runs[0].feature_size);
    for (std::size_t i = 0; i < runs[0].segments.size(); ++i) {
      const RidgeSegment &a = runs[0].segments[i], &b = runs[r].segments[i];
      ASSERT_TRUE(a.p0 == b.p0 && a.p1 == b.p1 && a.s0 == b.s0 && a.s1 == b.s1 &&
                  a.triangle == b.triangle)
          << "segment " << i << " with " << r + 1 << " threads";
    }
    // Sorted by triangle.
    for (std::size_t i = 1; i < runs[r].segments.size(); ++i)
      ASSERT_LE(runs[r].segments[i - 1].triangle, runs[r].segments[i].triangle);
  }
}

// rtsc's feature size on a sphere of radius R: |k| = 1/R everywhere, so fs = min(0.01 R, 0.05 R).
TEST(FeatureSize, ScalesWithTheMesh) {
  for (double R : {0.5, 3.0}) {
    const Mesh m = test::Icosphere(R, 3);
    const CurvatureField c = ComputeCurvature(m);
    EXPECT_NEAR(DefaultFeatureSize(m, c), 0.01 * R, 0.02 * 0.01 * R);
    EXPECT_NEAR(BoundingSphereRadius(m), R, 1e-9 * R);
  }
  // A flat grid: curvature 0, the bounding-sphere bound applies.
  const Mesh g = test::Grid(2.0, 8);
  const CurvatureField cg = ComputeCurvature(g);
  EXPECT_NEAR(DefaultFeatureSize(g, cg), 0.05 * std::sqrt(2.0), 1e-9);
}

}  // namespace
}  // namespace st
