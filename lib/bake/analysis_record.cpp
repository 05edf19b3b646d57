// The analysis record's mapping to the producer's parameters: see analysis_record.h.
#include "bake/analysis_record.h"

namespace st {

namespace {
constexpr const char* kRuleMesh = "mesh";
constexpr const char* kRuleDepthOnly = "depth_only";
}  // namespace

void StoreToonParams(const ToonParams& toon, BakedKeyframe& f) {
  f.toon_threshold = toon.threshold;
  f.ratio_min = toon.ratio_lo;
  f.ratio_max = toon.ratio_hi;
  f.aggressiveness = toon.aggressiveness;
  f.bright_color = toon.bright;
  f.dark_color = toon.dark;
}

ToonParams StoredToonParams(const BakedKeyframe& f) {
  ToonParams toon;
  toon.threshold = f.toon_threshold;
  toon.ratio_lo = f.ratio_min;
  toon.ratio_hi = f.ratio_max;
  toon.aggressiveness = f.aggressiveness;
  toon.bright = f.bright_color;
  toon.dark = f.dark_color;
  return toon;
}

void StoreSegmentRecord(const SegmentRecord& r, BakedKeyframe& f) {
  f.analysis_width = r.width;
  f.analysis_height = r.height;
  f.segment_depth_threshold = r.options.depth_threshold;
  f.segment_depth_threshold_world = r.options.depth_threshold_world;
  f.segment_min_pixels = r.options.min_segment_pixels;
  f.segment_flat_k = r.options.flat_k;
  f.segment_rule = r.depth_only ? kRuleDepthOnly : kRuleMesh;
}

SegmentRecord StoredSegmentRecord(const BakedKeyframe& f) {
  SegmentRecord r;
  r.width = f.analysis_width;
  r.height = f.analysis_height;
  r.options.depth_threshold = f.segment_depth_threshold;
  r.options.depth_threshold_world = f.segment_depth_threshold_world;
  r.options.min_segment_pixels = f.segment_min_pixels;
  r.options.flat_k = f.segment_flat_k;
  r.depth_only = f.segment_rule == kRuleDepthOnly;
  return r;
}

}  // namespace st
