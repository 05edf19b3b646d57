// Hoshen–Kopelman against a brute-force flood fill on random images (many seeds).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "segment/hoshen_kopelman.h"
#include "segment/segment_gbuffer.h"

namespace st {
namespace {

// Breadth-first flood fill over the same 8-neighbour graph; returns the lowest pixel index
// of each component (the HK root convention), -1 for inactive pixels.
template <class Join>
std::vector<std::int32_t> FloodFill(int w, int h, const std::vector<std::uint8_t>& active,
                                    Join join) {
  std::vector<std::int32_t> comp(active.size(), -1);
  std::vector<std::int32_t> queue;
  for (int start = 0; start < w * h; ++start) {
    if (!active[start] || comp[start] >= 0) continue;
    comp[start] = start;  // scanning in order: the first unvisited pixel is the lowest index
    queue.assign(1, start);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int i = queue[q], x = i % w, y = i / w;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const int j = ny * w + nx;
          if (!active[j] || comp[j] >= 0) continue;
          if (!(j < i ? join(i, j) : join(j, i))) continue;
          comp[j] = start;
          queue.push_back(j);
        }
    }
  }
  return comp;
}

TEST(HoshenKopelman, MatchesFloodFillOnRandomClassImages) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    const int w = 1 + int(rng() % 40), h = 1 + int(rng() % 40);
    const int classes = 1 + int(rng() % 4);
    const double p_background = (rng() % 5) / 10.0;
    std::vector<std::uint8_t> active(std::size_t(w) * h);
    std::vector<int> cls(active.size());
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t i = 0; i < active.size(); ++i) {
      active[i] = u(rng) >= p_background;
      cls[i] = int(rng() % classes);
    }
    auto join = [&](std::int32_t i, std::int32_t j) { return cls[i] == cls[j]; };
    const auto hk = HoshenKopelman(w, h, active, join);
    const auto ff = FloodFill(w, h, active, join);
    ASSERT_EQ(hk, ff) << "seed " << seed << " size " << w << "x" << h;
  }
}

// A non-transitive join (depth steps below a threshold, as the segmentation uses): the
// components are still the connected sets of accepted edges.
TEST(HoshenKopelman, MatchesFloodFillWithThresholdJoin) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(1000 + seed);
    const int w = 2 + int(rng() % 50), h = 2 + int(rng() % 50);
    std::vector<std::uint8_t> active(std::size_t(w) * h);
    std::vector<float> depth(active.size());
    std::uniform_real_distribution<float> u(0, 1);
    for (std::size_t i = 0; i < active.size(); ++i) {
      active[i] = u(rng) > 0.15f;
      depth[i] = u(rng);
    }
    const float t = 0.2f + 0.4f * u(rng);
    auto join = [&](std::int32_t i, std::int32_t j) { return std::fabs(depth[i] - depth[j]) < t; };
    ASSERT_EQ(HoshenKopelman(w, h, active, join), FloodFill(w, h, active, join)) << "seed " << seed;
  }
}

TEST(HoshenKopelman, DiagonalsConnectAndRootIsLowestIndex) {
  // 0 . . 0
  // . 0 0 .     one 8-connected component (4 of its pixels only touch diagonally)
  // 0 . . 0
  const std::vector<std::uint8_t> a = {1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1};
  const auto r = HoshenKopelman(4, 3, a, [](auto, auto) { return true; });
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(r[i], a[i] ? 0 : -1) << i;
  // A "U" whose arms meet only at the bottom row: the later arm's provisional root must be
  // merged into the lower index.
  const std::vector<std::uint8_t> u = {1, 0, 1, 1, 0, 1, 1, 1, 1};
  const auto ru = HoshenKopelman(3, 3, u, [](auto, auto) { return true; });
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_EQ(ru[i], u[i] ? 0 : -1) << i;
}

TEST(CompactSegments, RemovesSmallAndRenumbersByFirstAppearance) {
  // Roots as HK returns them: components with roots 0 (2 px), 2 (5 px), 4 (1 px).
  const std::vector<std::int32_t> roots = {0, 0, 2, 2, 4, 2, 2, -1, 2};
  const Segmentation s = CompactSegments(3, 3, roots, 2);
  ASSERT_EQ(s.count(), 2u);
  EXPECT_EQ(s.sizes, (std::vector<std::int64_t>{2, 5}));
  EXPECT_EQ(s.label, (std::vector<std::int32_t>{0, 0, 1, 1, -1, 1, 1, -1, 1}));
  EXPECT_EQ(CompactSegments(3, 3, roots, 6).count(), 0u);
}

}  // namespace
}  // namespace st
