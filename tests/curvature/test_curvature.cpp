// Curvature stage on analytic surfaces (docs/curvature.md): the numbers a correct
// Rusinkiewicz estimator reaches at ~20k-80k faces, asserted with tight tolerances.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "core/parallel.h"
#include "curvature/curvature.h"
#include "support/shapes.h"

namespace st {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool AllFinite(const CurvatureField& c) {
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    if (!std::isfinite(c.k1[v]) || !std::isfinite(c.k2[v]) || !std::isfinite(c.K[v]) ||
        !std::isfinite(c.K_smooth[v]) || !std::isfinite(c.area[v]) || !c.normal[v].allFinite() ||
        !c.d1[v].allFinite() || !c.d2[v].allFinite() || !c.dcurv[v].allFinite())
      return false;
  }
  return true;
}

// Frame conventions of interfaces.md, at every referenced vertex.
void ExpectConventions(const CurvatureField& c) {
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    if (c.area[v] == 0) continue;
    ASSERT_GE(std::abs(c.k1[v]), std::abs(c.k2[v])) << v;
    ASSERT_NEAR(c.normal[v].norm(), 1, 1e-12) << v;
    ASSERT_NEAR(c.d1[v].norm(), 1, 1e-12) << v;
    ASSERT_NEAR(c.d1[v].dot(c.normal[v]), 0, 1e-12) << v;
    ASSERT_LT((c.d2[v] - c.normal[v].cross(c.d1[v])).norm(), 1e-12) << v;
    ASSERT_EQ(c.K[v], c.k1[v] * c.k2[v]) << v;
  }
}

TEST(Curvature, SphereIsUmbilicWithZeroDerivative) {
  const double r = 2.0;
  Mesh m = test::Icosphere(r, 5);  // 20480 faces
  CurvatureField c = ComputeCurvature(m);
  ASSERT_TRUE(AllFinite(c));
  ExpectConventions(c);
  double max_err = 0, max_dc = 0, area = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    max_err = std::max({max_err, std::abs(c.k1[v] * r - 1), std::abs(c.k2[v] * r - 1)});
    max_dc = std::max(max_dc, c.dcurv[v].cwiseAbs().maxCoeff() * r * r);
    area += c.area[v];
    // Normals from Max's weights are exact on a sphere.
    ASSERT_LT((c.normal[v] - m.positions[v] / r).norm(), 1e-12);
  }
  EXPECT_LT(max_err, 1e-9);
  EXPECT_LT(max_dc, 1e-6);
  // Voronoi areas tile the (polyhedral) surface: sum = 4πr² up to the discretisation.
  EXPECT_NEAR(area / (4 * kPi * r * r), 1, 2e-3);
  EXPECT_EQ(c.report.faces_skipped, 0u);
  EXPECT_EQ(c.report.values_sanitized, 0u);
}

TEST(Curvature, TorusPrincipalCurvaturesDirectionsAndDerivative) {
  const double R = 1.0, r = 0.3;
  const int nu = 256, nv = 80;  // 40960 faces
  Mesh m = test::Torus(R, r, nu, nv);
  CurvatureField c = ComputeCurvature(m);
  ASSERT_TRUE(AllFinite(c));
  ExpectConventions(c);
  double max_k1 = 0, sum_k2 = 0, max_k2 = 0, max_dir = 0, max_dc = 0, max_dc_zero = 0;
  double sum_dc = 0;
  const double dc_scale = R / (r * (R - r) * (R - r));  // max |C122|
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const std::size_t v = static_cast<std::size_t>(i) * nv + j;
      const double u = 2 * kPi * i / nu, w = 2 * kPi * j / nv;
      const double k1 = 1 / r, k2 = std::cos(w) / (R + r * std::cos(w));
      max_k1 = std::max(max_k1, std::abs(c.k1[v] / k1 - 1));
      sum_k2 += std::abs(c.k2[v] - k2);
      max_k2 = std::max(max_k2, std::abs(c.k2[v] - k2));
      // d1 along the tube (∂/∂v), d2 along the parallels.
      const Eigen::Vector3d tv(-std::sin(w) * std::cos(u), -std::sin(w) * std::sin(u), std::cos(w));
      const double s = c.d1[v].dot(tv) > 0 ? 1 : -1;
      max_dir = std::max(max_dir, (c.d1[v] - s * tv).norm());
      // C = (C111, C112, C122, C222) = (e1 k1, e2 k1, e1 k2, e2 k2): only e1(k2) ≠ 0.
      const double c122 =
          s * (-R * std::sin(w)) / (r * (R + r * std::cos(w)) * (R + r * std::cos(w)));
      max_dc = std::max(max_dc, std::abs(c.dcurv[v][2] - c122));
      sum_dc += std::abs(c.dcurv[v][2] - c122);
      max_dc_zero = std::max(
          {max_dc_zero, std::abs(c.dcurv[v][0]), std::abs(c.dcurv[v][1]), std::abs(c.dcurv[v][3])});
    }
  const double n = nu * nv;
  RecordProperty("max_rel_err_k1", std::to_string(max_k1));
  EXPECT_LT(max_k1, 2e-4);
  // k2 ranges over ±1/(R∓r); mean abs error relative to 1/R.
  EXPECT_LT(sum_k2 / n * R, 2e-3);
  EXPECT_LT(max_k2 * R, 5e-3);
  EXPECT_LT(max_dir, 1e-3);
  // Measured: k1 1.5e-4, k2 mean 8.5e-4, C122 mean 5.8e-4 and max 1.2e-3 of its scale.
  EXPECT_LT(sum_dc / n / dc_scale, 1e-3);
  EXPECT_LT(max_dc / dc_scale, 3e-3);
  EXPECT_LT(max_dc_zero / dc_scale, 1e-3);
}

// Ellipsoid x²/a² + y²/b² + z²/c² = 1: K = 1 / (a²b²c² q²), q = x²/a⁴ + y²/b⁴ + z²/c⁴;
// H = (a² + b² + c² - |p|²) / (2 a²b²c² q^1.5). The scaled icosphere is irregular: Max's
// normals there are O(h) wrong at some vertices, which the normal-difference fit turns into
// an O(1) pointwise error that does not shrink with refinement (~5.5% max at levels 5, 6
// and 7) while the mean converges. With exact normals the estimator converges pointwise.
struct EllipsoidErrors {
  double max_K = 0, mean_K = 0, max_H = 0;
};
EllipsoidErrors EllipsoidRun(bool analytic_normals) {
  const double a = 1.0, b = 0.75, cc = 0.5;
  Mesh m = test::Ellipsoid(a, b, cc, 6);  // 81920 faces
  if (analytic_normals)
    for (const auto& p : m.positions)
      m.normals.push_back(
          Eigen::Vector3d(p.x() / (a * a), p.y() / (b * b), p.z() / (cc * cc)).normalized());
  CurvatureField c = ComputeCurvature(m, {.smooth_iterations = 0});
  EXPECT_TRUE(AllFinite(c));
  ExpectConventions(c);
  EllipsoidErrors e;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Eigen::Vector3d& p = m.positions[v];
    const double q = p.x() * p.x() / (a * a * a * a) + p.y() * p.y() / (b * b * b * b) +
                     p.z() * p.z() / (cc * cc * cc * cc);
    const double K = 1 / (a * a * b * b * cc * cc * q * q);
    const double H = (a * a + b * b + cc * cc - p.squaredNorm()) /
                     (2 * a * a * b * b * cc * cc * std::pow(q, 1.5));
    const double err = std::abs(c.K[v] / K - 1);
    e.max_K = std::max(e.max_K, err);
    e.mean_K += err / m.vertex_count();
    e.max_H = std::max(e.max_H, std::abs(0.5 * (c.k1[v] + c.k2[v]) / H - 1));
    EXPECT_GT(c.k2[v], 0);  // convex everywhere: both positive with outward normals
  }
  return e;
}

TEST(Curvature, EllipsoidGaussianCurvature) {
  const EllipsoidErrors e = EllipsoidRun(false);
  EXPECT_LT(e.mean_K, 2e-3);  // measured 1.6e-3
  EXPECT_LT(e.max_K, 0.07);   // measured 0.056 (see above)
  EXPECT_LT(e.max_H, 0.05);
  const EllipsoidErrors exact = EllipsoidRun(true);
  EXPECT_LT(exact.mean_K, 5e-4);  // measured 3.0e-4
  EXPECT_LT(exact.max_K, 4e-3);   // measured 2.7e-3
  EXPECT_LT(exact.max_H, 4e-3);
}

TEST(Curvature, CylinderHasZeroMinorCurvature) {
  const double r = 0.5;
  Mesh m = test::Cylinder(r, 2.0, 200, 100);  // 40000 faces, open at both ends
  CurvatureField c = ComputeCurvature(m);
  ASSERT_TRUE(AllFinite(c));
  ExpectConventions(c);
  EXPECT_EQ(c.report.boundary_vertices, 400u);
  double max_k1 = 0, max_k2 = 0, max_dir = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const int ring = static_cast<int>(v / 200);
    if (ring == 0 || ring == 100) continue;  // boundary rows: checked below
    max_k1 = std::max(max_k1, std::abs(c.k1[v] * r - 1));
    max_k2 = std::max(max_k2, std::abs(c.k2[v] * r));
    max_dir = std::max(max_dir, 1 - std::abs(c.d2[v].z()));
  }
  EXPECT_LT(max_k1, 1e-5);   // measured 1.0e-6
  EXPECT_LT(max_k2, 2e-4);   // measured 8.9e-5 (next to the rims)
  EXPECT_LT(max_dir, 1e-6);  // d2 along the axis
}

TEST(Curvature, JitteredSphereErrorIsBounded) {
  const double r = 1.0;
  Mesh m = test::Icosphere(r, 5);
  const double edge = (m.positions[m.triangles[0][0]] - m.positions[m.triangles[0][1]]).norm();
  test::Jitter(m, 0.05 * edge, 7);
  CurvatureField c = ComputeCurvature(m, {.smooth_iterations = 2});
  ASSERT_TRUE(AllFinite(c));
  ExpectConventions(c);
  double sum_err = 0, sum_ks = 0;
  std::size_t positive_k = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    sum_err += std::abs(0.5 * (c.k1[v] + c.k2[v]) - 1);
    sum_ks += std::abs(c.K_smooth[v] - 1);
    positive_k += c.K[v] > 0;
  }
  const double n = m.vertex_count();
  // Measured: 0.237, 0.116, 0.987. Noise of 5% of an edge is curvature noise ~ noise / edge²
  // (here ±0.24 in mean |H - 1|): bounded, and two smoothing passes halve it for K.
  EXPECT_LT(sum_err / n, 0.3);
  EXPECT_LT(sum_ks / n, 0.15);
  EXPECT_GT(positive_k / n, 0.95);
}

TEST(Curvature, OpenPatchIsFiniteAndRightInside) {
  // z = 0.5 (x² - y²)·... a saddle h(x,y) = (x² - y²)/2: at the origin k = ±1, K = -1.
  const int n = 100;
  Mesh m = test::Grid(0.4, n, [](double x, double y) { return 0.5 * (x * x - y * y); });
  CurvatureField c = ComputeCurvature(m);
  ASSERT_TRUE(AllFinite(c));
  ExpectConventions(c);
  EXPECT_EQ(c.report.boundary_vertices, 4u * n);
  const std::size_t center = (n / 2) * (n + 1) + n / 2;
  // Grid triangles wind counter-clockwise seen from +z: normal up, so k along x is +1.
  EXPECT_NEAR(std::abs(c.k1[center]), 1, 1e-3);
  EXPECT_NEAR(std::abs(c.k2[center]), 1, 1e-3);
  EXPECT_NEAR(c.K[center], -1, 2e-3);
  // Analytic K of the saddle: -1 / (1 + x² + y²)². Interior vertices (two rows off the
  // boundary) close; boundary vertices one-sided, with fitted normals.
  double max_in = 0, max_b = 0;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const std::size_t v = static_cast<std::size_t>(j) * (n + 1) + i;
      const double x = m.positions[v].x(), y = m.positions[v].y();
      const double K = -1 / ((1 + x * x + y * y) * (1 + x * x + y * y));
      const bool bnd = i == 0 || j == 0 || i == n || j == n;
      const bool inner = i >= 2 && j >= 2 && i <= n - 2 && j <= n - 2;
      if (inner) max_in = std::max(max_in, std::abs(c.K[v] / K - 1));
      if (bnd) max_b = std::max(max_b, std::abs(c.K[v] / K - 1));
    }
  // Measured 1.2e-3 and 6e-3 thanks to the fitted boundary normals (with one-sided Max
  // normals the boundary row was off by 50%, the next row by 25%).
  EXPECT_LT(max_in, 3e-3);
  EXPECT_LT(max_b, 1e-2);
}

// One obtuse triangle (0,0), (4,0), (2,1): area 2, obtuse at corner 2, tan of the angles at
// corners 0 and 1 is 1/2, the edges to the obtuse corner have length² 5.
Mesh ObtuseTriangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {2, 1, 0}};
  m.triangles = {{0, 1, 2}};
  return m;
}

TEST(Curvature, Trimesh2CornerAreasInAnObtuseTriangle) {
  // trimesh2: each acute corner keeps the right triangle cut off by the perpendicular
  // bisector of its edge to the obtuse corner, |e|² tan(angle) / 8 = 5 · 0.5 / 8; the obtuse
  // corner the rest.
  const CurvatureField c = ComputeCurvature(ObtuseTriangle());
  EXPECT_NEAR(c.area[0], 0.3125, 1e-14);
  EXPECT_NEAR(c.area[1], 0.3125, 1e-14);
  EXPECT_NEAR(c.area[2], 2 - 0.625, 1e-14);
}

TEST(Curvature, MeyerMixedAreasInAnObtuseTriangle) {
  CurvatureOptions o;
  o.areas = CornerAreas::kMeyer;
  const CurvatureField c = ComputeCurvature(ObtuseTriangle(), o);
  EXPECT_NEAR(c.area[0], 0.5, 1e-14);  // a quarter
  EXPECT_NEAR(c.area[1], 0.5, 1e-14);
  EXPECT_NEAR(c.area[2], 1.0, 1e-14);  // half at the obtuse corner
}

TEST(Curvature, BothAreaRulesAreVoronoiInAcuteTriangles) {
  // (0,0), (2,0), (0.8,1.5): acute; Voronoi corner areas (|PR|² cot Q + |PQ|² cot R) / 8.
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0.8, 1.5, 0}};
  m.triangles = {{0, 1, 2}};
  auto cot = [&](int k) {
    const Eigen::Vector3d a = m.positions[(k + 1) % 3] - m.positions[k],
                          b = m.positions[(k + 2) % 3] - m.positions[k];
    return a.dot(b) / a.cross(b).norm();
  };
  auto l2 = [&](int i, int j) { return (m.positions[i] - m.positions[j]).squaredNorm(); };
  const double expect[3] = {(l2(0, 1) * cot(2) + l2(0, 2) * cot(1)) / 8,
                            (l2(1, 2) * cot(0) + l2(1, 0) * cot(2)) / 8,
                            (l2(2, 0) * cot(1) + l2(2, 1) * cot(0)) / 8};
  for (CornerAreas rule : {CornerAreas::kTrimesh2, CornerAreas::kMeyer}) {
    CurvatureOptions o;
    o.areas = rule;
    const CurvatureField c = ComputeCurvature(m, o);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.area[k], expect[k], 1e-14) << CornerAreasName(rule);
  }
}

TEST(Curvature, UnreferencedVertexIsAllZeros) {
  Mesh m = test::Icosphere(1.0, 2);
  m.positions.push_back({5, 5, 5});
  CurvatureField c = ComputeCurvature(m);
  const std::size_t v = m.vertex_count() - 1;
  EXPECT_EQ(c.report.unreferenced_vertices, 1u);
  EXPECT_EQ(c.k1[v], 0);
  EXPECT_EQ(c.area[v], 0);
  EXPECT_EQ(c.normal[v], Eigen::Vector3d::Zero());
  EXPECT_EQ(c.d1[v], Eigen::Vector3d::Zero());
  EXPECT_EQ(c.dcurv[v], Eigen::Vector4d::Zero());
  EXPECT_EQ(c.K_smooth[v], 0);
}

TEST(Curvature, NeedleAndSliverTrianglesStayFinite) {
  // A sphere with a few vertices moved almost onto an edge of their neighbours.
  Mesh m = test::Icosphere(1.0, 4);
  for (std::size_t f = 0; f < m.triangle_count(); f += 97) {
    const Tri& t = m.triangles[f];
    m.positions[t[0]] = 0.5 * (m.positions[t[1]] + m.positions[t[2]]) +
                        1e-9 * (m.positions[t[0]] - m.positions[t[1]]);
  }
  CurvatureField c = ComputeCurvature(m);
  EXPECT_TRUE(AllFinite(c));
  EXPECT_EQ(c.report.values_sanitized, 0u);
  EXPECT_GT(c.report.faces_skipped, 0u);
}

TEST(Curvature, NormalsFromTheMeshAreUsed) {
  // Exact torus normals given: used as they are (normalised), and k1 = 1/r closely.
  const double R = 1.0, r = 0.3;
  const int nu = 128, nv = 48;
  Mesh m = test::Torus(R, r, nu, nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, w = 2 * kPi * j / nv;
      m.normals.emplace_back(std::cos(w) * std::cos(u), std::cos(w) * std::sin(u), std::sin(w));
    }
  CurvatureField c = ComputeCurvature(m);
  EXPECT_TRUE(c.report.normals_from_mesh);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    ASSERT_LT((c.normal[v] - m.normals[v]).norm(), 1e-15);
    ASSERT_NEAR(c.k1[v] * r, 1, 1e-3);
  }
}

std::vector<double> Flatten(const CurvatureField& c) {
  std::vector<double> x;
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    for (int i = 0; i < 3; ++i) x.insert(x.end(), {c.normal[v][i], c.d1[v][i], c.d2[v][i]});
    for (int i = 0; i < 4; ++i) x.push_back(c.dcurv[v][i]);
    x.insert(x.end(), {c.k1[v], c.k2[v], c.area[v], c.K[v], c.K_smooth[v]});
  }
  return x;
}

TEST(Curvature, BitIdenticalForAnyThreadCount) {
  Mesh m = test::DentedSphere(1.0, 5, {{{1, 0, 0}, 0.6, 0.2}, {{0, 1, 1}, 0.4, 0.15}});
  test::Jitter(m, 1e-3, 3);
  const int saved = ThreadCount();
  SetThreadCount(1);
  const std::vector<double> one = Flatten(ComputeCurvature(m, {.smooth_iterations = 3}));
  for (int threads : {2, 8}) {
    SetThreadCount(threads);
    ASSERT_EQ(omp_get_max_threads(), threads);
    const std::vector<double> many = Flatten(ComputeCurvature(m, {.smooth_iterations = 3}));
    ASSERT_EQ(one.size(), many.size());
    EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(double)), 0)
        << threads << " threads";
  }
  SetThreadCount(saved);
}

TEST(Curvature, SmoothingAveragesOverTheOneRing) {
  Mesh m = test::Icosphere(1.0, 3);
  test::Jitter(m, 0.01, 11);
  CurvatureField c0 = ComputeCurvature(m, {.smooth_iterations = 0});
  CurvatureField c1 = ComputeCurvature(m, {.smooth_iterations = 1});
  EXPECT_EQ(c0.K_smooth, c0.K);
  // Vertex 0's one ring from the triangles.
  std::vector<std::uint32_t> ring = {0};
  for (const Tri& t : m.triangles)
    if (t[0] == 0 || t[1] == 0 || t[2] == 0)
      for (auto x : t) ring.push_back(x);
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  double s = 0, w = 0;
  for (auto u : ring) {
    s += c0.area[u] * c0.K[u];
    w += c0.area[u];
  }
  EXPECT_NEAR(c1.K_smooth[0], s / w, 1e-12 * std::abs(s / w));
}

}  // namespace
}  // namespace st
