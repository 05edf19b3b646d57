// Segment anchors (segment_anchors.h) against a brute-force distance, and stored segments
// found again by them (match_segments.h) after the changes a re-segmentation of a decoded bake
// makes: another label order, a segment more, a shifted border, a merge, a split.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "segment/match_segments.h"
#include "segment/segment_anchors.h"

namespace st {
namespace {

// A w × h segmentation from a label image (-1 background); sizes counted.
Segmentation FromLabels(int w, int h, std::vector<std::int32_t> label) {
  Segmentation s;
  s.width = w;
  s.height = h;
  s.label = std::move(label);
  std::int32_t n = 0;
  for (std::int32_t l : s.label) n = std::max(n, l + 1);
  s.sizes.assign(n, 0);
  for (std::int32_t l : s.label)
    if (l >= 0) ++s.sizes[l];
  return s;
}

void Fill(std::vector<std::int32_t>& label, int w, int x0, int y0, int x1, int y1, int value) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) label[y * w + x] = value;
}

// City-block distance of pixel i to the nearest pixel outside its segment, by brute force:
// other labels, background and the ring of pixels just beyond the image edge.
int BruteDistance(const Segmentation& s, int i) {
  const int w = s.width, h = s.height, x = i % w, y = i / w;
  int best = std::min({x + 1, y + 1, w - x, h - y});
  for (int j = 0; j < w * h; ++j)
    if (s.label[j] != s.label[i]) best = std::min(best, std::abs(j % w - x) + std::abs(j / w - y));
  return best;
}

TEST(SegmentAnchors, ARectanglesAnchorIsTheFirstPixelOfItsDeepestRow) {
  const int w = 20, h = 20;
  std::vector<std::int32_t> label(w * h, -1);
  Fill(label, w, 4, 5, 13, 12, 0);  // 9 × 7 at (4, 5): depth 4 at rows 8, columns 7..9
  const std::vector<std::int64_t> a = SegmentAnchors(FromLabels(w, h, label));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], 8 * w + 7);
}

TEST(SegmentAnchors, EqualBruteForceArgmaxOnRandomBlobs) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 24 + trial % 5, h = 17 + trial % 3;
    std::vector<std::int32_t> label(w * h, -1);
    std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), side(2, 12);
    const int segments = 1 + trial % 4;
    for (int s = 0; s < segments; ++s) {
      const int x0 = px(rng), y0 = py(rng);
      Fill(label, w, x0, y0, std::min(w, x0 + side(rng)), std::min(h, y0 + side(rng)), s);
    }
    // Labels of segments fully covered by later ones are gone: renumber 0..n−1.
    std::vector<std::int32_t> remap(segments, -1);
    std::int32_t n = 0;
    for (std::int32_t& l : label)
      if (l >= 0) l = remap[l] >= 0 ? remap[l] : (remap[l] = n++);
    const Segmentation seg = FromLabels(w, h, label);
    const std::vector<std::int64_t> a = SegmentAnchors(seg);
    for (std::size_t s = 0; s < seg.count(); ++s) {
      int best = 0, at = -1;
      for (int i = 0; i < w * h; ++i)
        if (seg.label[i] == static_cast<std::int32_t>(s) && BruteDistance(seg, i) > best)
          best = BruteDistance(seg, i), at = i;
      EXPECT_EQ(a[s], at) << "trial " << trial << " segment " << s;
      EXPECT_EQ(seg.label[a[s]], static_cast<std::int32_t>(s));
    }
  }
}

// Three segments of a stored analysis, and the ways a fresh segmentation differs from it.
class MatchSegments : public ::testing::Test {
 protected:
  static constexpr int w = 40, h = 30;
  void SetUp() override {
    std::vector<std::int32_t> label(w * h, -1);
    Fill(label, w, 2, 4, 18, 14, 0);
    Fill(label, w, 20, 4, 38, 14, 1);
    Fill(label, w, 2, 16, 38, 28, 2);
    stored_ = FromLabels(w, h, label);
    anchors_ = SegmentAnchors(stored_);
    pixels_ = stored_.sizes;
  }
  SegmentMatch Match(const Segmentation& fresh) const {
    return MatchSegmentsByAnchor(anchors_, pixels_, fresh);
  }
  Segmentation stored_;
  std::vector<std::int64_t> anchors_, pixels_;
};

TEST_F(MatchSegments, ASegmentMoreAboveAndShiftedBordersStillMatchEverySegment) {
  std::vector<std::int32_t> label(w * h, -1);
  Fill(label, w, 30, 0, 34, 2, 0);   // a new small segment first in the scan: labels move up
  Fill(label, w, 2, 4, 19, 14, 1);   // segment 0, one column wider
  Fill(label, w, 21, 5, 38, 14, 2);  // segment 1, a row and a column smaller
  Fill(label, w, 2, 16, 38, 28, 3);
  const SegmentMatch m = Match(FromLabels(w, h, label));
  EXPECT_EQ(m.label, (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(m.reproduced, 3u);
  EXPECT_DOUBLE_EQ(m.share(), 1.0);
}

TEST_F(MatchSegments, TwoSegmentsJoinedByABridgeAreReproducedAsAGroup) {
  std::vector<std::int32_t> label = stored_.label;
  label[8 * w + 18] = label[8 * w + 19] = 0;  // a two-pixel bridge joins segments 0 and 1
  Fill(label, w, 20, 4, 38, 14, 0);
  Fill(label, w, 2, 16, 38, 28, 1);
  const SegmentMatch m = Match(FromLabels(w, h, label));
  EXPECT_EQ(m.label, (std::vector<std::int32_t>{0, 0, 1}));
  EXPECT_EQ(m.merged, 1u);
  EXPECT_DOUBLE_EQ(m.share(), 1.0);
}

TEST_F(MatchSegments, AGroupMuchSmallerThanItsSegmentIsNotReproduced) {
  std::vector<std::int32_t> label(w * h, -1);
  Fill(label, w, 0, 0, 40, 15, 0);  // segments 0 and 1 inside a region twice their size
  Fill(label, w, 2, 16, 38, 28, 1);
  const SegmentMatch m = Match(FromLabels(w, h, label));
  EXPECT_EQ(m.label, (std::vector<std::int32_t>{-1, -1, 1}));
  EXPECT_EQ(m.merged, 0u);
  EXPECT_EQ(m.pixels_reproduced, pixels_[2]);
  EXPECT_EQ(m.pixels, pixels_[0] + pixels_[1] + pixels_[2]);
}

TEST_F(MatchSegments, ASplitSegmentIsNotReproducedByTheHalfThatHoldsItsAnchor) {
  std::vector<std::int32_t> label = stored_.label;
  Fill(label, w, 2, 16, 20, 28, 3);  // segment 2's left half becomes a segment of its own
  const SegmentMatch m = Match(FromLabels(w, h, label));
  EXPECT_EQ(m.label, (std::vector<std::int32_t>{0, 1, -1}));
  EXPECT_EQ(m.reproduced, 2u);
}

TEST_F(MatchSegments, AnAnchorOnBackgroundIsNotReproduced) {
  std::vector<std::int32_t> label = stored_.label;
  Fill(label, w, 2, 4, 18, 14, -1);  // segment 0 gone (below the minimum size, say)
  const SegmentMatch m = Match(FromLabels(w, h, label));
  EXPECT_EQ(m.label[0], -1);
  EXPECT_EQ(m.label[1], 1);
  EXPECT_NEAR(m.share(), 1.0 - double(pixels_[0]) / (pixels_[0] + pixels_[1] + pixels_[2]), 1e-12);
}

}  // namespace
}  // namespace st
