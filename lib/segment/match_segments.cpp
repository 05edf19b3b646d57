// Stored segments found again by their anchors: see match_segments.h.
#include "segment/match_segments.h"

#include <algorithm>
#include <cassert>

namespace st {

SegmentMatch MatchSegmentsByAnchor(std::span<const std::int64_t> anchors,
                                   std::span<const std::int64_t> pixels, const Segmentation& seg,
                                   const SegmentMatchOptions& options) {
  assert(anchors.size() == pixels.size());
  SegmentMatch m;
  m.label.assign(anchors.size(), -1);
  // Step 1: the segment under each anchor: the groups, and their summed stored sizes.
  std::vector<std::int32_t> members(seg.count(), 0);
  std::vector<std::int64_t> group_pixels(seg.count(), 0);
  for (std::size_t s = 0; s < anchors.size(); ++s) {
    assert(anchors[s] >= 0 && static_cast<std::size_t>(anchors[s]) < seg.label.size());
    assert(pixels[s] > 0);
    m.pixels += pixels[s];
    m.label[s] = seg.label[static_cast<std::size_t>(anchors[s])];
    if (m.label[s] < 0) continue;
    ++members[m.label[s]];
    group_pixels[m.label[s]] += pixels[s];
  }
  // Step 2: keep the groups whose sizes agree.
  auto agrees = [&](std::int32_t r) {
    const double a = double(seg.sizes[r]), b = double(group_pixels[r]);
    return std::max(a, b) <= options.size_ratio_max * std::min(a, b);
  };
  for (std::size_t r = 0; r < seg.count(); ++r)
    if (members[r] > 1 && agrees(static_cast<std::int32_t>(r))) ++m.merged;
  for (std::size_t s = 0; s < anchors.size(); ++s) {
    const std::int32_t r = m.label[s];
    if (r < 0) continue;
    if (!agrees(r)) {
      m.label[s] = -1;
      continue;
    }
    ++m.reproduced;
    m.pixels_reproduced += pixels[s];
  }
  return m;
}

}  // namespace st
