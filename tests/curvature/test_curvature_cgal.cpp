// Independent check of the curvature stage on real shared meshes against CGAL's
// Monge_via_jet_fitting (Cazals & Pouget 2005): a degree-2 jet (Monge form of degree 2)
// fitted by least squares to each vertex's two-ring. The only translation unit that includes
// CGAL (it costs ~15 s and ~1 GB to compile).
//
// CGAL's Monge form is z = (k1 x² + k2 y²)/2 + ... in the basis (d1, d2, n): after
// comply_wrt_given_normal(our normal) it is negative where our convention is positive, so
// we compare ours with minus CGAL's, ordered by |k| as ours are.
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curvature/curvature.h"
#include "mesh/load_mesh.h"
#include "support/test_util.h"

namespace st {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Monge = CGAL::Monge_via_jet_fitting<Kernel>;

struct Agreement {
  std::size_t vertices = 0;
  double sign_K = 0;  // fraction with the same sign of K, where both |K| are significant
  double k1 = 0;      // fraction with |k1 - k1_cgal| <= 20% of max(|k1_cgal|, median |k1|)
  double k2 = 0;      // same for k2 (relative to the k1 scale)
};

double Median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

Agreement Compare(const std::string& name) {
  Agreement a;
  const auto path = test::SharedMeshPath(name);
  auto loaded = LoadMesh(path);
  EXPECT_TRUE(loaded.ok()) << loaded.status().message();
  if (!loaded.ok()) return a;
  const Mesh& m = loaded->mesh;
  const CurvatureField c = ComputeCurvature(m, {.smooth_iterations = 0});

  std::vector<std::vector<std::uint32_t>> nbr(m.vertex_count());
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      nbr[t[k]].push_back(t[(k + 1) % 3]);
      nbr[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }

  std::vector<double> ck1(m.vertex_count(), 0), ck2(m.vertex_count(), 0);
  std::vector<std::uint8_t> ok(m.vertex_count(), 0);
  std::vector<std::uint32_t> ring;
  std::vector<Kernel::Point_3> pts;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (c.area[v] == 0) continue;
    ring.assign(1, static_cast<std::uint32_t>(v));
    for (int k = 0; k < 2; ++k) {
      const std::size_t end = ring.size();
      for (std::size_t i = 0; i < end; ++i)
        ring.insert(ring.end(), nbr[ring[i]].begin(), nbr[ring[i]].end());
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    }
    if (ring.size() < 10) continue;
    pts.clear();
    // CGAL takes the first point as the fitting origin: the vertex itself.
    pts.emplace_back(m.positions[v].x(), m.positions[v].y(), m.positions[v].z());
    for (auto q : ring)
      if (q != v) pts.emplace_back(m.positions[q].x(), m.positions[q].y(), m.positions[q].z());
    Monge fit;
    Monge::Monge_form form = fit(pts.begin(), pts.end(), 2, 2);
    const Eigen::Vector3d& n = c.normal[v];
    form.comply_wrt_given_normal(Kernel::Vector_3(n.x(), n.y(), n.z()));
    double k1 = -form.principal_curvatures(0), k2 = -form.principal_curvatures(1);
    if (!std::isfinite(k1) || !std::isfinite(k2)) continue;
    if (std::abs(k2) > std::abs(k1)) std::swap(k1, k2);
    ck1[v] = k1;
    ck2[v] = k2;
    ok[v] = 1;
  }

  std::vector<double> abs_k1, abs_K;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    if (ok[v]) {
      abs_k1.push_back(std::abs(ck1[v]));
      abs_K.push_back(std::abs(ck1[v] * ck2[v]));
    }
  EXPECT_GT(abs_k1.size(), m.vertex_count() / 2);
  if (abs_k1.empty()) return a;
  const double k_scale = Median(abs_k1), K_scale = Median(abs_K);
  std::size_t n = 0, n_sign = 0, same_sign = 0, good1 = 0, good2 = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (!ok[v]) continue;
    ++n;
    const double scale = std::max(std::abs(ck1[v]), k_scale);
    good1 += std::abs(c.k1[v] - ck1[v]) <= 0.2 * scale;
    good2 += std::abs(c.k2[v] - ck2[v]) <= 0.2 * scale;
    const double K = c.k1[v] * c.k2[v], Kc = ck1[v] * ck2[v];
    if (std::abs(K) > 0.1 * K_scale && std::abs(Kc) > 0.1 * K_scale) {
      ++n_sign;
      same_sign += (K > 0) == (Kc > 0);
    }
  }
  a.vertices = n;
  a.sign_K = static_cast<double>(same_sign) / std::max<std::size_t>(n_sign, 1);
  a.k1 = static_cast<double>(good1) / n;
  a.k2 = static_cast<double>(good2) / n;
  std::printf(
      "%-22s %6zu vertices: sign(K) agrees %.4f (of %zu with |K| > 0.1 median), "
      "k1 %.4f, k2 %.4f within 20%%\n",
      name.c_str(), n, a.sign_K, n_sign, a.k1, a.k2);
  return a;
}

// Thresholds a little under the measured fractions (printed by the test; docs/curvature.md).
struct Expect {
  const char* mesh;
  double sign_K, k1, k2;
};

void PrintTo(const Expect& e, std::ostream* os) {
  *os << e.mesh;
}

class CurvatureVsCgal : public ::testing::TestWithParam<Expect> {};

TEST_P(CurvatureVsCgal, AgreesWithJetFitting) {
  const Expect e = GetParam();
  ST_REQUIRE_SHARED_MESH(e.mesh);
  const Agreement a = Compare(e.mesh);
  EXPECT_GE(a.sign_K, e.sign_K);
  EXPECT_GE(a.k1, e.k1);
  EXPECT_GE(a.k2, e.k2);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, CurvatureVsCgal,
                         // Measured (sign K, k1, k2): spot .998 .976 .991; knot1 1.000 .992
                         // 1.000; homer .959 .669 .806 (coarse, 12k faces, sharp creases:
                         // the two-ring jet is a larger stencil); steins-asteroid .969 .890
                         // .934; stanford-bunny (scan noise, open) .930 .820 .879.
                         ::testing::Values(Expect{"spot.obj", 0.99, 0.96, 0.98},
                                           Expect{"knot1.obj", 0.99, 0.98, 0.99},
                                           Expect{"homer.obj", 0.94, 0.64, 0.78},
                                           Expect{"steins-asteroid.obj", 0.95, 0.87, 0.91},
                                           Expect{"stanford-bunny.obj", 0.91, 0.80, 0.86}),
                         [](const auto& info) {
                           std::string s = info.param.mesh;
                           s = s.substr(0, s.find('.'));
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

}  // namespace
}  // namespace st
