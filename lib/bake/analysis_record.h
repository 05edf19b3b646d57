#pragma once
// The one mapping between the producer's analysis parameters and a baked keyframe's analysis
// record (docs/format.md "Analysis record"; baked_asset.h BakedKeyframe). The bake stores them
// with Store*; every reader that reproduces the analysis from the file (`verify`, the
// never-worse test: render/reanalyze_keyframe.h) reads them back with Stored*, so a field added
// to one side cannot be forgotten on the other (tests/bake/test_analysis_record.cpp round-trips
// every field).
//
// Sections:
// - toon: threshold, ratio range, aggressiveness, bright / dark colours (ToonParams). The bake
//   stores the keyframe's chosen aggressiveness (the depth objective's choice), not the option.
// - segmentation: the analysis G-buffer size, the depth-jump thresholds, the minimum segment
//   size, the flat-K band (SegmentOptions) and the rule ("mesh": components through mesh
//   adjacency; "depth_only": the thesis' depth test alone).

#include "bake/baked_asset.h"
#include "segment/segment_gbuffer.h"
#include "toon/toon_params.h"

namespace st {

// Writes the toon section of `keyframe`'s record.
void StoreToonParams(const ToonParams& toon, BakedKeyframe& keyframe);

// The toon parameters the bake of `keyframe` ran with.
ToonParams StoredToonParams(const BakedKeyframe& keyframe);

// The segmentation section: how the center-eye G-buffer of the analysis was segmented.
struct SegmentRecord {
  int width = 0;  // analysis G-buffer size, pixels
  int height = 0;
  SegmentOptions options;
  bool depth_only = false;  // true: depth test alone (SegmentGBuffer without triangles)
};

// Writes the segmentation section of `keyframe`'s record.
void StoreSegmentRecord(const SegmentRecord& record, BakedKeyframe& keyframe);

// The segmentation section as stored. Meaningful when MissingAnalysisFields(keyframe) is
// empty (files written before the record existed leave it unknown).
SegmentRecord StoredSegmentRecord(const BakedKeyframe& keyframe);

}  // namespace st
