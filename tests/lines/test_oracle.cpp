// The curvature and apparent-ridge stages against the reference data of the original
// authors' code (../shared/oracle/README.md): trimesh2's curvature and rtsc 1.6's apparent
// ridges on the eight shared meshes. Issue 19's targets:
// - curvature (default, trimesh2 corner areas), from the oracle's mesh with its normals:
//   k1, k2 median relative error < 1e-3 and p99 < 2%, derivative tensor median < 1%,
//   areas equal to 1e-6;
// - apparent ridges with the oracle's view, threshold and feature size: precision and recall
//   of the segments (sampled every ¼ mean edge length, matched within ½) ≥ 0.99 fed the
//   oracle's curvature and ≥ 0.95 with ours.
// Without the shared folder every test here is skipped with the reason (CI=true: failure).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "lines/view_dependent_curvature.h"
#include "mesh/read_mesh.h"
#include "support/oracle.h"
#include "support/shared_data.h"

namespace st {
namespace {

using test::OraclePath;

struct Case {
  Mesh mesh;
  test::OracleCurvature ref;
  double mean_edge = 0;
};

// The oracle's mesh (with its reference normals, read unrepaired: trimesh2 keeps every
// triangle, duplicates included) and its curvature rows.
bool LoadCase(const std::string& name, Case& c) {
  const auto obj = test::ReadGzip(OraclePath("meshes-vn/" + name + ".obj.gz"));
  if (!obj) return false;
  auto mesh = ReadMeshFromMemory(*obj, MeshFormat::kObj, name + ".obj");
  if (!mesh.ok()) {
    ADD_FAILURE() << mesh.status().message();
    return false;
  }
  c.mesh = std::move(*mesh);
  // trimesh2 and rtsc read the coordinates into float32: the oracle was computed on the
  // float-rounded positions (and normals), so compare on those (on CAD meshes far from the
  // origin the rounding alone moves short edges by ~1e-5 of their length).
  for (auto& p : c.mesh.positions) p = p.cast<float>().cast<double>();
  for (auto& n : c.mesh.normals) n = n.cast<float>().cast<double>();
  auto ref = test::ReadOracleCurvature(OraclePath(name + ".curv.csv.gz"));
  if (!ref) return false;
  c.ref = std::move(*ref);
  double sum = 0;
  for (const Tri& t : c.mesh.triangles)
    for (int k = 0; k < 3; ++k)
      sum += (c.mesh.positions[t[k]] - c.mesh.positions[t[(k + 1) % 3]]).norm();
  c.mean_edge = sum / (3.0 * static_cast<double>(c.mesh.triangle_count()));
  return true;
}

std::vector<char> Referenced(const Mesh& m) {
  std::vector<char> used(m.vertex_count(), 0);
  for (const Tri& t : m.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  return used;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + i, v.end());
  return v[i];
}

// C in the frame (f1, f2) given in coordinates of the frame it is expressed in (e1, e2):
// C'_abc = C(f_a, f_b, f_c), f_a = (u_a, v_a).
Eigen::Vector4d ToFrame(const Eigen::Vector4d& C, double u1, double v1, double u2, double v2) {
  auto c = [&](double a1, double b1, double a2, double b2, double a3, double b3) {
    // Symmetric cubic form C(x, y, z) with x = (a1, b1) etc.
    return C[0] * a1 * a2 * a3 + C[1] * (a1 * a2 * b3 + a1 * b2 * a3 + b1 * a2 * a3) +
           C[2] * (a1 * b2 * b3 + b1 * a2 * b3 + b1 * b2 * a3) + C[3] * b1 * b2 * b3;
  };
  return {c(u1, v1, u1, v1, u1, v1), c(u1, v1, u1, v1, u2, v2), c(u1, v1, u2, v2, u2, v2),
          c(u2, v2, u2, v2, u2, v2)};
}

double CubicNorm(const Eigen::Vector4d& c) {
  return std::sqrt(c[0] * c[0] + 3 * c[1] * c[1] + 3 * c[2] * c[2] + c[3] * c[3]);
}

CurvatureField FromOracle(const test::OracleCurvature& r) {
  CurvatureField f;
  f.normal = r.normal;
  f.k1 = r.k1;
  f.k2 = r.k2;
  f.d1 = r.d1;
  f.d2 = r.d2;
  f.dcurv = r.dcurv;
  f.area = r.area;
  return f;
}

class Oracle : public ::testing::TestWithParam<std::string> {};

TEST_P(Oracle, CurvatureMatchesTrimesh2) {
  const std::string name = GetParam();
  ST_REQUIRE_FILE(OraclePath(name + ".curv.csv.gz"));
  Case c;
  ASSERT_TRUE(LoadCase(name, c)) << name;
  ASSERT_EQ(c.ref.size(), c.mesh.vertex_count());
  ASSERT_TRUE(c.mesh.has_normals());
  const CurvatureField f = ComputeCurvature(c.mesh);
  const std::vector<char> used = Referenced(c.mesh);
  std::vector<double> abs_k1;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) abs_k1.push_back(std::abs(c.ref.k1[v]));
  const double k_floor = std::max(1e-3 * Quantile(abs_k1, 0.5), 1e-30);
  std::vector<double> c_norms;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) c_norms.push_back(CubicNorm(c.ref.dcurv[v]));
  const double c_floor = std::max(1e-3 * Quantile(c_norms, 0.5), 1e-30);

  // The scale of float32 rounding in trimesh2's areas: its cross products and dot products
  // err by ~1e-7 of (edge length)², which on a sliver is far more than its area. So the
  // area error is measured against the sum over the vertex's triangles of their longest
  // edge² (a tiny corner of an obtuse sliver can carry a large relative error that says
  // nothing about the rule; the rule itself is checked by the median).
  std::vector<double> fan(c.mesh.vertex_count(), 0);
  for (const Tri& t : c.mesh.triangles) {
    double l2 = 0;
    for (int k = 0; k < 3; ++k)
      l2 = std::max(l2, (c.mesh.positions[t[k]] - c.mesh.positions[t[(k + 1) % 3]]).squaredNorm());
    for (std::uint32_t v : t) fan[v] += l2;
  }
  std::vector<double> ek, eten, ec, ea, ef;
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (!used[v]) continue;
    const double s = std::max(std::abs(c.ref.k1[v]), k_floor);
    // Principal curvatures as a set (sorted by value: a near-tie may swap k1 and k2).
    const double a0 = std::min(f.k1[v], f.k2[v]), a1 = std::max(f.k1[v], f.k2[v]);
    const double b0 = std::min(c.ref.k1[v], c.ref.k2[v]), b1 = std::max(c.ref.k1[v], c.ref.k2[v]);
    ek.push_back(std::abs(a0 - b0) / s);
    ek.push_back(std::abs(a1 - b1) / s);
    // The whole tensor in world space.
    const Eigen::Matrix3d II = f.k1[v] * f.d1[v] * f.d1[v].transpose() +
                               f.k2[v] * f.d2[v] * f.d2[v].transpose();
    const Eigen::Matrix3d IIr = c.ref.k1[v] * c.ref.d1[v] * c.ref.d1[v].transpose() +
                                c.ref.k2[v] * c.ref.d2[v] * c.ref.d2[v].transpose();
    eten.push_back((II - IIr).norm() / s);
    // Derivative tensor: ours expressed in the oracle's (d1, d2) frame.
    const Eigen::Vector4d C = ToFrame(f.dcurv[v], c.ref.d1[v].dot(f.d1[v]), c.ref.d1[v].dot(f.d2[v]),
                                      c.ref.d2[v].dot(f.d1[v]), c.ref.d2[v].dot(f.d2[v]));
    ec.push_back(CubicNorm(C - c.ref.dcurv[v]) / std::max(CubicNorm(c.ref.dcurv[v]), c_floor));
    ea.push_back(c.ref.area[v] > 0 ? std::abs(f.area[v] - c.ref.area[v]) / c.ref.area[v]
                                   : std::abs(f.area[v]));
    ef.push_back(fan[v] > 0 ? std::abs(f.area[v] - c.ref.area[v]) / fan[v] : 0.0);
  }
  const double k_med = Quantile(ek, 0.5), k_p99 = Quantile(ek, 0.99);
  const double t_med = Quantile(eten, 0.5), t_p99 = Quantile(eten, 0.99);
  const double c_med = Quantile(ec, 0.5), c_p99 = Quantile(ec, 0.99);
  const double a_med = Quantile(ea, 0.5), a_p99 = Quantile(ea, 0.99);
  const double f_p99 = Quantile(ef, 0.99), f_max = *std::max_element(ef.begin(), ef.end());
  std::printf("oracle-curvature %s: k median %.3g p99 %.3g | tensor median %.3g p99 %.3g | "
              "dcurv median %.3g p99 %.3g | area median %.3g p99 %.3g, error / fan edge² p99 %.3g max %.3g\n",
              name.c_str(), k_med, k_p99, t_med, t_p99, c_med, c_p99, a_med, a_p99, f_p99, f_max);
  EXPECT_LT(k_med, 1e-3);
  EXPECT_LT(k_p99, 0.02);
  EXPECT_LT(c_med, 0.01);
  // Areas: equal up to trimesh2's float32 rounding: median relative error ~4e-8 (an ulp of
  // float), p99 within 1e-6 of the fan's edge² scale, and nowhere beyond 1e-5 of it (the
  // worst are slivers of the CAD robot).
  EXPECT_LT(a_med, 1e-6);
  EXPECT_LT(f_p99, 1e-6);
  EXPECT_LT(f_max, 1e-5);
}

struct RidgeRun {
  test::MatchScore score;
  std::size_t ours = 0, reference = 0;
};

RidgeRun CompareRidges(const Case& c, const CurvatureField& curv, const test::OracleView& view,
                       const std::vector<test::OracleSegment>& ref, Dt1q1Method method) {
  RidgeOptions ro;
  ro.threshold = view.ar_threshold;
  ro.feature_size = view.feature_size;
  ro.derivative = method;
  const ApparentRidges r = FindApparentRidges(c.mesh, curv, view.eye, ro);
  std::vector<test::Segment3> a, b;
  for (const RidgeSegment& s : r.segments) a.push_back({s.p0, s.p1});
  for (const test::OracleSegment& s : ref) b.push_back({s.p0, s.p1});
  RidgeRun run;
  run.score = test::MatchSegments(a, b, 0.25 * c.mean_edge, 0.5 * c.mean_edge);
  run.ours = a.size();
  run.reference = b.size();
  return run;
}

TEST_P(Oracle, ApparentRidgesMatchRtsc) {
  const std::string name = GetParam();
  ST_REQUIRE_FILE(OraclePath(name + ".ridges.csv.gz"));
  Case c;
  ASSERT_TRUE(LoadCase(name, c)) << name;
  const auto view = test::ReadOracleView(OraclePath("views/" + name + ".json"));
  ASSERT_TRUE(view) << name;
  const auto ref = test::ReadOracleRidges(OraclePath(name + ".ridges.csv.gz"));
  ASSERT_TRUE(ref) << name;
  const CurvatureField oracle = FromOracle(c.ref);
  const CurvatureField ours = ComputeCurvature(c.mesh);
  const RidgeRun a = CompareRidges(c, oracle, *view, *ref, Dt1q1Method::kFiniteDifference);
  const RidgeRun b = CompareRidges(c, ours, *view, *ref, Dt1q1Method::kFiniteDifference);
  const RidgeRun d = CompareRidges(c, oracle, *view, *ref, Dt1q1Method::kAnalytic);
  std::printf("oracle-ridges %s (%zu rtsc segments): oracle curvature P %.4f R %.4f (%zu) | "
              "our curvature P %.4f R %.4f (%zu) | analytic Dt1q1 on oracle curvature P %.4f "
              "R %.4f (%zu)\n",
              name.c_str(), a.reference, a.score.precision, a.score.recall, a.ours,
              b.score.precision, b.score.recall, b.ours, d.score.precision, d.score.recall,
              d.ours);
  EXPECT_GE(a.score.precision, 0.99);
  EXPECT_GE(a.score.recall, 0.99);
  EXPECT_GE(b.score.precision, 0.95);
  EXPECT_GE(b.score.recall, 0.95);
}

TEST_P(Oracle, FeatureSizeMatchesRtsc) {
  const std::string name = GetParam();
  ST_REQUIRE_FILE(OraclePath("views/" + name + ".json"));
  Case c;
  ASSERT_TRUE(LoadCase(name, c)) << name;
  const auto view = test::ReadOracleView(OraclePath("views/" + name + ".json"));
  ASSERT_TRUE(view) << name;
  const double fs = DefaultFeatureSize(c.mesh, FromOracle(c.ref));
  const double ours = DefaultFeatureSize(c.mesh, ComputeCurvature(c.mesh));
  std::printf("oracle-feature-size %s: rtsc %.9g, ours on its curvature %.9g, on ours %.9g\n",
              name.c_str(), view->feature_size, fs, ours);
  EXPECT_NEAR(fs, view->feature_size, 1e-6 * view->feature_size);
  EXPECT_NEAR(ours, view->feature_size, 1e-3 * view->feature_size);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, Oracle, ::testing::ValuesIn(test::OracleMeshNames()),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace st
