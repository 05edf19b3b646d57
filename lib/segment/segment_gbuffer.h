#pragma once
// Curvature-sign segmentation of a G-buffer (thesis §4.1.3, §4.5.3): the "simple shapes"
// the light optimization balances one by one.
//
// Two 8-neighbouring covered pixels join when sign(K_smooth) is the same (−, 0, + are three
// classes; |K| below a small flatness tolerance counts as 0, so a flat region is one class and
// not sign noise) AND they lie on one continuous surface: |depth_i − depth_j| < threshold
// (thesis Fig. 4.6: objects that touch in image space but not in depth stay apart), or — when
// the mesh triangles are given — their triangles are the same or share a vertex. The mesh test
// is an addition to the thesis: near a silhouette the depth step between neighbouring pixels
// grows like sqrt(radius × pixel size), above any threshold small enough to separate touching
// objects, and would cut thin rings off every rim; neighbouring pixels on adjacent triangles
// are on one surface whatever their depth step (docs/segmentation.md).
// Background never joins. Segments with fewer than min_segment_pixels pixels are removed
// (label −1, treated as background, §4.5.3). Kept labels are renumbered 0..n−1 in order of
// first appearance in the row-major scan (row 0 = top); sizes are returned.
// Labelling: hoshen_kopelman.h. Deterministic (single-threaded scan).

#include <cstdint>
#include <span>

#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "segment/segmentation.h"

namespace st {

struct SegmentOptions {
  // Depth-jump threshold as a fraction of the object's depth extent in this view:
  // threshold = depth_threshold × max(depth range of covered pixels, 1e-3 × max depth).
  // Default 1% as the research prototype (findings.md: counts depend strongly on it).
  double depth_threshold = 0.01;
  // When > 0, an absolute threshold in world units instead of the relative one.
  double depth_threshold_world = 0.0;
  std::int64_t min_segment_pixels = 64;  // thesis §4.5.3
  // |K_smooth| · range² <= flat_k counts as K = 0 (range as above): makes K scale-free; a
  // unit sphere seen whole has K · range² ≈ 1. 0 gives the thesis' bare sign.
  double flat_k = 1e-6;
};

// `gbuffer` arrays must be filled (pixel_count() entries each). `triangles`: the mesh the
// G-buffer's triangle ids index (empty: depth test only, as the thesis).
Segmentation SegmentGBuffer(const GBuffer& gbuffer, const SegmentOptions& options = {},
                            std::span<const Tri> triangles = {});

// Removes components smaller than min_pixels and renumbers the rest by first appearance.
// `roots`: per-pixel root index as returned by HoshenKopelman (−1 = inactive).
Segmentation CompactSegments(int width, int height, const std::vector<std::int32_t>& roots,
                             std::int64_t min_pixels);

}  // namespace st
