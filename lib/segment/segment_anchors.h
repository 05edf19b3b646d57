#pragma once
// One anchor pixel per segment: the pixel of the segment farthest from its border, so that a
// reader who segments the same view again (`verify` on a decoded bake, another renderer) can
// tell which of its segments is which even when its labels come in another order or its count
// differs by a few small segments (match_segments.h).
//
// Distance: city-block (4-neighbour) steps to the nearest pixel outside the segment, where
// outside is another label, background (−1) or beyond the image edge; a pixel on the
// segment's border is at distance 1. The anchor of segment s is the pixel of largest
// distance, ties to the first in row-major order (row 0 = top), as `y · width + x`. It is a
// pixel of s (label[anchor] == s), and a shift of the border by a pixel moves the distance
// field by at most 1, so the anchor of a segment that is reproduced up to its border pixels
// lies inside the reproduction. Deterministic; two passes over the image.

#include <cstdint>
#include <vector>

#include "segment/segmentation.h"

namespace st {

// anchors[s] for s in 0..seg.count()−1. Precondition: seg.label has width × height entries
// and every kept segment has at least one pixel.
std::vector<std::int64_t> SegmentAnchors(const Segmentation& seg);

}  // namespace st
