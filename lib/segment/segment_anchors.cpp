// Anchor pixel per segment: see segment_anchors.h.
#include "segment/segment_anchors.h"

#include <algorithm>
#include <cassert>

namespace st {
namespace {

// City-block distance to the nearest pixel outside the own segment (two-pass chamfer with
// unit steps): the forward pass takes the upper and left neighbours, the backward pass the
// lower and right ones. Background pixels get 0.
std::vector<std::int32_t> DistanceToBorder(const Segmentation& seg) {
  const int w = seg.width, h = seg.height;
  const std::vector<std::int32_t>& l = seg.label;
  std::vector<std::int32_t> d(l.size(), 0);
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = at(x, y);
      if (l[i] < 0) continue;
      const std::int32_t up = y > 0 && l[i - w] == l[i] ? d[i - w] : 0;
      const std::int32_t left = x > 0 && l[i - 1] == l[i] ? d[i - 1] : 0;
      d[i] = std::min(up, left) + 1;
    }
  for (int y = h - 1; y >= 0; --y)
    for (int x = w - 1; x >= 0; --x) {
      const std::size_t i = at(x, y);
      if (l[i] < 0) continue;
      const std::int32_t down = y + 1 < h && l[i + w] == l[i] ? d[i + w] : 0;
      const std::int32_t right = x + 1 < w && l[i + 1] == l[i] ? d[i + 1] : 0;
      d[i] = std::min(d[i], std::min(down, right) + 1);
    }
  return d;
}

}  // namespace

std::vector<std::int64_t> SegmentAnchors(const Segmentation& seg) {
  assert(seg.label.size() == static_cast<std::size_t>(seg.width) * seg.height);
  const std::vector<std::int32_t> d = DistanceToBorder(seg);
  std::vector<std::int64_t> anchor(seg.count(), -1);
  std::vector<std::int32_t> best(seg.count(), 0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::int32_t s = seg.label[i];
    if (s < 0 || d[i] <= best[s]) continue;  // strictly larger: ties keep the first pixel
    best[s] = d[i];
    anchor[s] = static_cast<std::int64_t>(i);
  }
  for ([[maybe_unused]] std::int64_t a : anchor) assert(a >= 0);
  return anchor;
}

}  // namespace st
