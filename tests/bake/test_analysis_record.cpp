// The analysis record's one mapping (bake/analysis_record.h): every toon and segmentation
// parameter the bake stores comes back equal after a .glb and a .drc round trip, and a record
// written by it is complete (MissingAnalysisFields empty). Each parameter gets a value unlike
// its default and unlike the others, so a field dropped or swapped on either side fails.
#include <gtest/gtest.h>

#include "bake/analysis_record.h"
#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "bake_test_util.h"
#include "support/shapes.h"

namespace st {
namespace {

ToonParams UnusualToon() {
  ToonParams t;
  t.threshold = 0.41;
  t.ratio_lo = 0.3;
  t.ratio_hi = 0.7;
  t.aggressiveness = 0.625;
  t.bright = {0.9, 0.8, 0.7};
  t.dark = {0.2, 0.25, 0.3};
  return t;
}

SegmentRecord UnusualSegments(bool depth_only) {
  SegmentRecord r;
  r.width = 320;
  r.height = 240;
  r.options.depth_threshold = 0.02;
  r.options.depth_threshold_world = 0.5;
  r.options.min_segment_pixels = 17;
  r.options.flat_k = 3e-5;
  r.depth_only = depth_only;
  return r;
}

void ExpectSameToon(const ToonParams& a, const ToonParams& b) {
  EXPECT_EQ(a.threshold, b.threshold);
  EXPECT_EQ(a.ratio_lo, b.ratio_lo);
  EXPECT_EQ(a.ratio_hi, b.ratio_hi);
  EXPECT_EQ(a.aggressiveness, b.aggressiveness);
  EXPECT_EQ(a.bright, b.bright);
  EXPECT_EQ(a.dark, b.dark);
}

void ExpectSameSegments(const SegmentRecord& a, const SegmentRecord& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.options.depth_threshold, b.options.depth_threshold);
  EXPECT_EQ(a.options.depth_threshold_world, b.options.depth_threshold_world);
  EXPECT_EQ(a.options.min_segment_pixels, b.options.min_segment_pixels);
  EXPECT_EQ(a.options.flat_k, b.options.flat_k);
  EXPECT_EQ(a.depth_only, b.depth_only);
}

TEST(AnalysisRecord, EveryFieldSurvivesTheFiles) {
  for (bool depth_only : {false, true}) {
    BakedAsset asset = test::MakeAsset(test::Icosphere(1.0, 2), 1);
    BakedKeyframe& f = asset.keyframes[0];
    StoreToonParams(UnusualToon(), f);
    StoreSegmentRecord(UnusualSegments(depth_only), f);
    EXPECT_EQ(MissingAnalysisFields(f), "");
    Result<std::vector<std::uint8_t>> glb = EncodeGlb(asset);
    Result<std::vector<std::uint8_t>> drc = EncodeDrc(asset);
    ASSERT_TRUE(glb.ok()) << glb.status().message();
    ASSERT_TRUE(drc.ok()) << drc.status().message();
    for (const std::vector<std::uint8_t>* bytes : {&*glb, &*drc}) {
      Result<BakedAsset> back =
          ReadBaked({reinterpret_cast<const char*>(bytes->data()), bytes->size()}, "record");
      ASSERT_TRUE(back.ok()) << back.status().message();
      ExpectSameToon(StoredToonParams(back->keyframes[0]), UnusualToon());
      ExpectSameSegments(StoredSegmentRecord(back->keyframes[0]), UnusualSegments(depth_only));
    }
  }
}

TEST(AnalysisRecord, DefaultsAreNotTheUnusualValues) {
  // Guards the test above: it proves the mapping only if no unusual value equals a default.
  const ToonParams d;
  const ToonParams u = UnusualToon();
  EXPECT_NE(d.threshold, u.threshold);
  EXPECT_NE(d.ratio_lo, u.ratio_lo);
  EXPECT_NE(d.ratio_hi, u.ratio_hi);
  EXPECT_NE(d.aggressiveness, u.aggressiveness);
  EXPECT_NE(d.bright, u.bright);
  EXPECT_NE(d.dark, u.dark);
  const SegmentOptions s;
  const SegmentRecord r = UnusualSegments(false);
  EXPECT_NE(s.depth_threshold, r.options.depth_threshold);
  EXPECT_NE(s.depth_threshold_world, r.options.depth_threshold_world);
  EXPECT_NE(s.min_segment_pixels, r.options.min_segment_pixels);
  EXPECT_NE(s.flat_k, r.options.flat_k);
}

}  // namespace
}  // namespace st
