// Exact welding (weld_vertices.h, issue 20's linear-time version): the groups and
// representatives of an independent reference (every vertex against every earlier one, by
// sorting on the coordinates), for one and two threads, on a mesh large enough to run in
// parallel, with -0.0 joining 0.0.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mesh/weld_vertices.h"

namespace st {
namespace {

// Reference: the lowest index with an equal position (== per coordinate), by a stable sort.
std::vector<std::uint32_t> ReferenceRepresentatives(const std::vector<Eigen::Vector3d>& p) {
  std::vector<std::uint32_t> order(p.size()), rep(p.size());
  std::iota(order.begin(), order.end(), 0u);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (p[a][k] != p[b][k]) return p[a][k] < p[b][k];
    return false;
  };
  std::stable_sort(order.begin(), order.end(), less);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && p[order[j]] == p[order[i]]) rep[order[j++]] = order[i];
    i = j;
  }
  return rep;
}

TEST(WeldVertices, ExactGroupsMatchTheReferenceForAnyThreadCount) {
  std::mt19937 rng(7);
  Mesh m;
  for (std::size_t i = 0; i < 120000; ++i) {
    // Coordinates from a small set, so that many vertices coincide; some zeros negative.
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      const int c = static_cast<int>(rng() % 20) - 10;
      q[k] = c == 0 && rng() % 2 ? -0.0 : 0.125 * c;
    }
    m.positions.push_back(q);
    if (i % 1000 == 0) m.positions.emplace_back(1000.0 + i, 0, 0);  // alone: a group of one
  }
  const std::size_t n = m.positions.size();
  for (std::uint32_t i = 0; i + 2 < n; i += 3) m.triangles.push_back({i, i + 1, i + 2});
  const std::vector<std::uint32_t> want = ReferenceRepresentatives(m.positions);
  const std::size_t joined =
      n - static_cast<std::size_t>(std::count_if(
              want.begin(), want.end(), [i = 0u](std::uint32_t r) mutable { return r == i++; }));
  ASSERT_GT(joined, n / 2);
  // Groups of two or more: the representatives that some other vertex points to.
  std::vector<char> has_copy(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (want[i] != i) has_copy[want[i]] = 1;
  const auto groups = static_cast<std::size_t>(std::count(has_copy.begin(), has_copy.end(), 1));
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    Mesh w = m;
    const WeldResult r = WeldVertices(w, {});
    EXPECT_EQ(r.representative, want) << threads << " threads";
    EXPECT_EQ(r.copies_joined, joined);
    EXPECT_EQ(r.groups_welded, groups);
    for (std::size_t t = 0; t < w.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(w.triangles[t][k], want[m.triangles[t][k]]);
  }
  omp_set_num_threads(saved);
}

// Nothing to weld (distinct positions): no copies, no groups, every vertex its own, the
// triangles untouched.
TEST(WeldVertices, DistinctPositionsWeldNothing) {
  Mesh m;
  for (int i = 0; i < 60000; ++i) m.positions.emplace_back(0.5 * i, 0.25 * (i % 7), -1.0 * (i % 3));
  for (std::uint32_t i = 0; i + 2 < 60000; i += 3) m.triangles.push_back({i, i + 2, i + 1});
  const std::vector<Tri> before = m.triangles;
  const WeldResult r = WeldVertices(m, {});
  EXPECT_EQ(r.copies_joined, 0u);
  EXPECT_EQ(r.groups_welded, 0u);
  ASSERT_EQ(r.representative.size(), 60000u);
  for (std::uint32_t i = 0; i < 60000; ++i) ASSERT_EQ(r.representative[i], i);
  EXPECT_EQ(m.triangles, before);
}

// positions_distinct (the STL reader's word) skips only the exact weld's look: a weld within a
// tolerance still joins the two vertices 1e-9 apart.
TEST(WeldVertices, DistinctPositionsSkipOnlyTheExactLook) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-9, 0, 0}};
  m.triangles = {{0, 1, 2}, {3, 2, 1}};
  Mesh exact = m;
  const WeldResult e = WeldVertices(exact, {}, true);
  EXPECT_EQ(e.copies_joined, 0u);
  EXPECT_EQ(e.representative, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(exact.triangles, m.triangles);
  const WeldResult t = WeldVertices(m, {true, 1e-6}, true);
  EXPECT_EQ(t.copies_joined, 1u);
  EXPECT_EQ(t.representative, (std::vector<std::uint32_t>{0, 1, 2, 0}));
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 1}));
}

}  // namespace
}  // namespace st
