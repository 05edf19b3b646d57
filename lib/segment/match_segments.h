#pragma once
// Which segments of a new segmentation reproduce the segments a bake stored (`verify`,
// issue 9): the stored record has, per segment, its pixel count and its anchor pixel
// (segment_anchors.h) in the same analysis image. Labels are numbered by first appearance in
// the row-major scan, so one small segment more or less above (a segment at the minimum size
// kept or dropped, a one-pixel bridge: what the file's quantized positions, normals and K do to
// a connectivity-based segmentation) renumbers everything after it: comparing by index, or
// requiring the same count, fails on bakes that are right. By anchor, each stored segment is
// found again where it is.
//
// The stored segments whose anchors lie in one kept segment r of `seg` (not −1) form r's
// group; the group is reproduced by r when the group's summed stored size is within a factor
// `size_ratio_max` of r's size either way. One stored segment per group is the usual case; a
// group of several is a merge (a one-pixel bridge joined them), and r's bright fraction is then
// the pixel-weighted mean of theirs, which is what a reader compares. A segment split in two
// keeps its anchor in one part, which is then too small: not reproduced. The share of the
// stored segments' pixels in reproduced groups says how much of the analysis the reader could
// compare.

#include <cstdint>
#include <span>
#include <vector>

#include "segment/segmentation.h"

namespace st {

struct SegmentMatchOptions {
  double size_ratio_max = 1.25;  // max(size, stored) / min(size, stored)
};

struct SegmentMatch {
  std::vector<std::int32_t> label;  // per stored segment: the label of its group in `seg`, or −1
  std::size_t reproduced = 0;       // stored segments with a label
  std::size_t merged = 0;           // segments of `seg` reproducing a group of two or more
  std::int64_t pixels = 0;          // Σ stored pixel counts
  std::int64_t pixels_reproduced = 0;  // Σ stored pixel counts of the reproduced segments
  // pixels_reproduced / pixels (1 when nothing was stored).
  double share() const { return pixels > 0 ? double(pixels_reproduced) / double(pixels) : 1.0; }
};

// Preconditions: anchors and pixels have one entry per stored segment, every anchor indexes
// seg.label (the reader checks the file's values against the analysis size), pixels > 0.
SegmentMatch MatchSegmentsByAnchor(std::span<const std::int64_t> anchors,
                                   std::span<const std::int64_t> pixels, const Segmentation& seg,
                                   const SegmentMatchOptions& options = {});

}  // namespace st
