#include "segment/segment_gbuffer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "segment/hoshen_kopelman.h"

namespace st {
namespace {
bool ShareVertex(const Tri& a, const Tri& b) {
  for (std::uint32_t u : a)
    for (std::uint32_t v : b)
      if (u == v) return true;
  return false;
}
}  // namespace

Segmentation CompactSegments(int width, int height, const std::vector<std::int32_t>& roots,
                             std::int64_t min_pixels) {
  const std::size_t n = std::size_t(width) * height;
  assert(roots.size() == n);
  std::vector<std::int64_t> count(n, 0);  // pixels per root index
  for (std::size_t i = 0; i < n; ++i)
    if (roots[i] >= 0) ++count[roots[i]];
  Segmentation seg;
  seg.width = width;
  seg.height = height;
  seg.label.assign(n, -1);
  std::vector<std::int32_t> renamed(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t r = roots[i];
    if (r < 0 || count[r] < min_pixels) continue;
    // The root is the lowest index of its set, so the first pixel met is the root itself:
    // numbering by first appearance.
    if (renamed[r] < 0) {
      renamed[r] = std::int32_t(seg.sizes.size());
      seg.sizes.push_back(count[r]);
    }
    seg.label[i] = renamed[r];
  }
  return seg;
}

Segmentation SegmentGBuffer(const GBuffer& g, const SegmentOptions& o,
                            std::span<const Tri> triangles) {
  const std::size_t n = g.pixel_count();
  assert(g.triangle.size() == n && g.depth.size() == n && g.k_smooth.size() == n);
  std::vector<std::uint8_t> active(n);
  float dmin = INFINITY, dmax = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    active[i] = g.covered(i) ? 1 : 0;
    if (active[i]) {
      dmin = std::min(dmin, g.depth[i]);
      dmax = std::max(dmax, g.depth[i]);
    }
  }
  const double range = dmax >= dmin ? std::max(double(dmax - dmin), 1e-3 * dmax) : 0.0;
  double threshold = o.depth_threshold_world;
  if (threshold <= 0) threshold = o.depth_threshold * range;
  // Sign classes once per pixel, with the flatness tolerance (K has units 1/length²).
  const float flat = range > 0 ? float(o.flat_k / (range * range)) : 0.f;
  std::vector<std::int8_t> sign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const float k = g.k_smooth[i];
    sign[i] = std::fabs(k) <= flat ? 0 : k > 0 ? 1 : -1;
  }
  const float t = float(threshold);
  const float* depth = g.depth.data();
  const std::int32_t* tri = g.triangle.data();
  const bool use_mesh = !triangles.empty();
  std::vector<std::int32_t> roots =
      HoshenKopelman(g.width, g.height, active, [&](std::int32_t i, std::int32_t j) {
        if (sign[i] != sign[j]) return false;
        if (std::fabs(depth[i] - depth[j]) < t) return true;
        if (!use_mesh) return false;
        assert(std::size_t(tri[i]) < triangles.size() && std::size_t(tri[j]) < triangles.size());
        return tri[i] == tri[j] || ShareVertex(triangles[tri[i]], triangles[tri[j]]);
      });
  Segmentation seg = CompactSegments(g.width, g.height, roots, o.min_segment_pixels);
  seg.depth_threshold = threshold;
  return seg;
}

}  // namespace st
