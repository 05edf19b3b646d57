// Exact EDT with nearest-feature labels (lib/depth/distance_transform.h) against brute force.
#include <gtest/gtest.h>

#include <random>

#include "core/parallel.h"
#include "depth/distance_transform.h"

namespace st {
namespace {

// The documented rule: minimal squared distance, then smallest column, then smallest row.
DistanceTransform BruteForce(int w, int h, const std::vector<std::uint8_t>& f) {
  DistanceTransform d;
  d.width = w;
  d.height = h;
  d.nearest.assign(std::size_t(w) * h, -1);
  d.squared.assign(std::size_t(w) * h, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int best = -1, bx = 0, by = 0;
      std::int64_t bd = 0;
      for (int yy = 0; yy < h; ++yy)
        for (int xx = 0; xx < w; ++xx) {
          if (!f[std::size_t(yy) * w + xx]) continue;
          const std::int64_t dd = std::int64_t(x - xx) * (x - xx) + std::int64_t(y - yy) * (y - yy);
          if (best < 0 || dd < bd || (dd == bd && (xx < bx || (xx == bx && yy < by)))) {
            best = yy * w + xx;
            bd = dd;
            bx = xx;
            by = yy;
          }
        }
      d.nearest[std::size_t(y) * w + x] = best;
      d.squared[std::size_t(y) * w + x] = best < 0 ? -1 : static_cast<std::int32_t>(bd);
    }
  return d;
}

TEST(DistanceTransform, EqualsBruteForceOnRandomImages) {
  std::mt19937 rng(12345);
  int cases = 0, ties_seen = 0;
  for (double density : {0.0, 0.002, 0.02, 0.1, 0.4, 0.9})
    for (int k = 0; k < 12; ++k) {
      const int w = 1 + rng() % 45, h = 1 + rng() % 45;
      std::bernoulli_distribution bern(density);
      std::vector<std::uint8_t> f(std::size_t(w) * h);
      for (auto& v : f) v = bern(rng);
      const DistanceTransform got = ComputeDistanceTransform(w, h, f);
      const DistanceTransform ref = BruteForce(w, h, f);
      ASSERT_EQ(got.squared, ref.squared) << w << "x" << h << " density " << density;
      ASSERT_EQ(got.nearest, ref.nearest) << w << "x" << h << " density " << density;
      // Count pixels with a tie among nearest features, to be sure ties were exercised.
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::int32_t d2 = ref.squared[std::size_t(y) * w + x];
          if (d2 <= 0) continue;
          int n = 0;
          for (int yy = 0; yy < h; ++yy)
            for (int xx = 0; xx < w; ++xx)
              n += f[std::size_t(yy) * w + xx] && (x - xx) * (x - xx) + (y - yy) * (y - yy) == d2;
          ties_seen += n > 1;
        }
      ++cases;
    }
  EXPECT_EQ(cases, 72);
  EXPECT_GT(ties_seen, 1000);
}

TEST(DistanceTransform, TiesFollowTheDocumentedRule) {
  const int w = 11, h = 11;
  std::vector<std::uint8_t> f(w * h, 0);
  auto at = [&](int x, int y) { return y * w + x; };
  // Pixel (5,5): features at (3,5) and (7,5) (same row), and at (5,3), (5,7) (same column),
  // all at distance 2: the smallest column wins, (3,5).
  f[at(3, 5)] = f[at(7, 5)] = f[at(5, 3)] = f[at(5, 7)] = 1;
  DistanceTransform d = ComputeDistanceTransform(w, h, f);
  EXPECT_EQ(d.nearest[at(5, 5)], at(3, 5));
  EXPECT_EQ(d.squared[at(5, 5)], 4);
  // Only the column pair: the smaller row wins.
  f[at(3, 5)] = f[at(7, 5)] = 0;
  d = ComputeDistanceTransform(w, h, f);
  EXPECT_EQ(d.nearest[at(5, 5)], at(5, 3));
  // Features are their own nearest feature at distance 0.
  EXPECT_EQ(d.nearest[at(5, 7)], at(5, 7));
  EXPECT_EQ(d.squared[at(5, 7)], 0);
  // No feature at all: -1 everywhere.
  std::fill(f.begin(), f.end(), 0);
  d = ComputeDistanceTransform(w, h, f);
  for (std::size_t i = 0; i < f.size(); ++i) ASSERT_EQ(d.nearest[i], -1);
}

TEST(DistanceTransform, IdenticalAcrossThreadCounts) {
  const int w = 517, h = 389;
  std::mt19937 rng(3);
  std::vector<std::uint8_t> f(std::size_t(w) * h);
  for (auto& v : f) v = (rng() % 997) == 0;
  SetThreadCount(1);
  const DistanceTransform a = ComputeDistanceTransform(w, h, f);
  SetThreadCount(2);
  const DistanceTransform b = ComputeDistanceTransform(w, h, f);
  SetThreadCount(0);
  EXPECT_EQ(a.nearest, b.nearest);
  EXPECT_EQ(a.squared, b.squared);
  // Spot-check against brute force on a few pixels of the large image.
  for (int k = 0; k < 50; ++k) {
    const int x = rng() % w, y = rng() % h;
    std::int64_t best = -1;
    for (int yy = 0; yy < h; ++yy)
      for (int xx = 0; xx < w; ++xx)
        if (f[std::size_t(yy) * w + xx]) {
          const std::int64_t dd = std::int64_t(x - xx) * (x - xx) + std::int64_t(y - yy) * (y - yy);
          if (best < 0 || dd < best) best = dd;
        }
    EXPECT_EQ(a.squared[std::size_t(y) * w + x], best);
  }
}

}  // namespace
}  // namespace st
