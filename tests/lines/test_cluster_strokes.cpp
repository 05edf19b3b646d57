// Stroke clustering (lib/lines/cluster_strokes.h, thesis §4.2.1 Listing 4.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lines/cluster_strokes.h"

namespace st {
namespace {

// With view_projection = identity a world point (x, y, 0) lands on pixel
// ((x + 1)/2 · W, (1 − y)/2 · H).
StrokeOptions IdentityView() {
  StrokeOptions o;
  o.view_projection.setIdentity();
  o.width = 1000;
  o.height = 1000;
  return o;
}

RidgeSegment Seg(double x0, double y0, double x1, double y1) {
  RidgeSegment s;
  s.p0 = Eigen::Vector3d(x0, y0, 0);
  s.p1 = Eigen::Vector3d(x1, y1, 0);
  s.s0 = s.s1 = 0.5;
  return s;
}

TEST(ClusterStrokes, ShuffledCircleBecomesOneClosedStroke) {
  const int n = 240;
  const double r = 0.4;  // 200 px
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.0005, 0.0005);  // ±0.25 px
  std::vector<RidgeSegment> segs;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, b = 2 * M_PI * (i + 1) / n;
    RidgeSegment s = Seg(r * std::cos(a) + jitter(rng), r * std::sin(a) + jitter(rng),
                         r * std::cos(b) + jitter(rng), r * std::sin(b) + jitter(rng));
    if (rng() & 1) std::swap(s.p0, s.p1);
    segs.push_back(s);
  }
  std::shuffle(segs.begin(), segs.end(), rng);
  StrokeOptions o = IdentityView();
  o.join_distance_px = 2.0;
  const StrokeSet set = ClusterStrokes(segs, o);
  ASSERT_EQ(set.strokes.size(), 1u);
  EXPECT_EQ(set.removed, 0u);
  EXPECT_EQ(set.closed, 1u);
  const Stroke& s = set.strokes[0];
  EXPECT_TRUE(s.closed);
  EXPECT_EQ(s.points.size(), static_cast<std::size_t>(n));
  // Consecutive vertices are neighbours on the circle; smoothing keeps them on it.
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d& p = s.points[i];
    const Eigen::Vector3d& q = s.points[(i + 1) % s.points.size()];
    EXPECT_NEAR(p.norm(), r, 0.002);
    EXPECT_LT((p - q).norm(), 2.5 * r * M_PI / n);
  }
}

TEST(ClusterStrokes, ShortStrokesAreRemoved) {
  std::vector<RidgeSegment> segs;
  // Five separate chains of 5 segments (6 vertices), far apart.
  for (int c = 0; c < 5; ++c)
    for (int k = 0; k < 5; ++k)
      segs.push_back(Seg(-0.8 + 0.3 * c + 0.01 * k, 0.5, -0.8 + 0.3 * c + 0.01 * (k + 1), 0.5));
  // One chain of 12 segments (13 vertices).
  for (int k = 0; k < 12; ++k)
    segs.push_back(Seg(-0.5 + 0.02 * k, -0.5, -0.5 + 0.02 * (k + 1), -0.5));
  StrokeOptions o = IdentityView();
  const StrokeSet set = ClusterStrokes(segs, o);
  EXPECT_EQ(set.removed, 5u);
  ASSERT_EQ(set.strokes.size(), 1u);
  EXPECT_EQ(set.strokes[0].points.size(), 13u);
  EXPECT_FALSE(set.strokes[0].closed);
  // The thesis value is an option: with 6 all six short ones stay.
  o.min_vertices = 6;
  EXPECT_EQ(ClusterStrokes(segs, o).strokes.size(), 6u);
}

// Fig. 4.9: a segment whose ends touch two snakes joins them into one.
TEST(ClusterStrokes, SegmentJoinsTwoSnakes) {
  std::vector<RidgeSegment> segs;
  for (int k = 0; k < 6; ++k) segs.push_back(Seg(-0.5 + 0.02 * k, 0, -0.5 + 0.02 * (k + 1), 0));
  for (int k = 0; k < 6; ++k) segs.push_back(Seg(0.5 - 0.02 * k, 0, 0.5 - 0.02 * (k + 1), 0));
  // Gap from x = -0.38 to x = 0.38: too far to join until the bridge arrives.
  StrokeOptions o = IdentityView();
  o.min_vertices = 1;
  o.smooth_iterations = 0;
  EXPECT_EQ(ClusterStrokes(segs, o).strokes.size(), 2u);
  segs.push_back(Seg(0.38, 0.0005, -0.38, -0.0005));  // ends within 0.3 px of both tails
  const StrokeSet set = ClusterStrokes(segs, o);
  ASSERT_EQ(set.strokes.size(), 1u);
  EXPECT_EQ(set.strokes[0].points.size(), 14u);
  EXPECT_FALSE(set.strokes[0].closed);
  // Walk order: monotone in x from one end to the other.
  const auto& p = set.strokes[0].points;
  const double dir = p.back().x() > p.front().x() ? 1 : -1;
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_GT(dir * (p[i].x() - p[i - 1].x()), 0);
}

TEST(ClusterStrokes, SmoothingAveragesInteriorVertices) {
  // A zig-zag: interior vertices move to the mean of their neighbours, the ends stay.
  std::vector<RidgeSegment> segs;
  for (int k = 0; k < 10; ++k)
    segs.push_back(Seg(0.01 * k, (k % 2) * 0.01, 0.01 * (k + 1), ((k + 1) % 2) * 0.01));
  StrokeOptions o = IdentityView();
  o.min_vertices = 1;
  o.smooth_iterations = 1;
  const StrokeSet set = ClusterStrokes(segs, o);
  ASSERT_EQ(set.strokes.size(), 1u);
  const auto& p = set.strokes[0].points;
  ASSERT_EQ(p.size(), 11u);
  EXPECT_EQ(p.front().y(), 0.0);  // both ends (k = 0, 10) have y = 0 and do not move
  EXPECT_EQ(p.back().y(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i)
    EXPECT_NEAR(p[i].y(), (i % 2) ? 0.0 : 0.01, 1e-12) << i;  // swapped parity after averaging
}

}  // namespace
}  // namespace st
