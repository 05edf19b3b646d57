// A baked keyframe's analysis reproduced from the file: see reanalyze_keyframe.h.
#include "render/reanalyze_keyframe.h"

#include <cassert>

#include "gbuffer/render_gbuffer.h"
#include "segment/segment_gbuffer.h"

namespace st {
namespace {

void CopyBakedMesh(const BakedAsset& asset, KeyframeReanalysis& r) {
  const std::size_t n = asset.positions.size();
  r.mesh.positions.reserve(n);
  r.normals.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    r.mesh.positions.push_back(asset.positions[v].cast<double>());
    r.normals.push_back(asset.normals[v].cast<double>());
  }
  r.mesh.triangles = asset.triangles;
  r.gauss.assign(asset.gauss_smooth.begin(), asset.gauss_smooth.end());
}

SegmentOptions StoredSegmentOptions(const BakedKeyframe& bk) {
  SegmentOptions so;
  so.depth_threshold = bk.segment_depth_threshold;
  so.depth_threshold_world = bk.segment_depth_threshold_world;
  so.min_segment_pixels = bk.segment_min_pixels;
  so.flat_k = bk.segment_flat_k;
  return so;
}

ToonParams StoredToonParams(const BakedKeyframe& bk) {
  ToonParams toon;
  toon.threshold = bk.toon_threshold;
  toon.ratio_lo = bk.ratio_min;
  toon.ratio_hi = bk.ratio_max;
  toon.aggressiveness = bk.aggressiveness;
  toon.bright = bk.bright_color;
  toon.dark = bk.dark_color;
  return toon;
}

}  // namespace

Result<KeyframeReanalysis> ReanalyzeBakedKeyframe(const BakedAsset& asset, std::size_t k,
                                                  const StereoRig& rig) {
  assert(k < asset.keyframes.size());
  assert(asset.gauss_smooth.size() == asset.vertex_count());
  const BakedKeyframe& bk = asset.keyframes[k];
  KeyframeReanalysis r;
  CopyBakedMesh(asset, r);
  const int w = bk.analysis_width, h = bk.analysis_height;
  r.eye = rig.View(Eye::kCenter, double(w) / h);
  Result<GBuffer> g = RenderGBuffer(r.mesh, r.normals, r.gauss, r.eye, w, h);
  if (!g.ok()) return g.status();
  r.g = std::move(*g);
  const SegmentOptions so = StoredSegmentOptions(bk);
  r.seg = bk.segment_rule == "depth_only" ? SegmentGBuffer(r.g, so)
                                          : SegmentGBuffer(r.g, so, r.mesh.triangles);
  r.toon = StoredToonParams(bk);
  return r;
}

}  // namespace st
