// A baked keyframe's analysis reproduced from the file: see reanalyze_keyframe.h.
#include "render/reanalyze_keyframe.h"

#include <cassert>

#include "bake/analysis_record.h"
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

}  // namespace

Result<KeyframeReanalysis> ReanalyzeBakedKeyframe(const BakedAsset& asset, std::size_t k,
                                                  const StereoRig& rig) {
  assert(k < asset.keyframes.size());
  assert(asset.gauss_smooth.size() == asset.vertex_count());
  const BakedKeyframe& bk = asset.keyframes[k];
  KeyframeReanalysis r;
  CopyBakedMesh(asset, r);
  const SegmentRecord sr = StoredSegmentRecord(bk);
  r.eye = rig.View(Eye::kCenter, double(sr.width) / sr.height);
  Result<GBuffer> g = RenderGBuffer(r.mesh, r.normals, r.gauss, r.eye, sr.width, sr.height);
  if (!g.ok()) return g.status();
  r.g = std::move(*g);
  r.seg = sr.depth_only ? SegmentGBuffer(r.g, sr.options)
                        : SegmentGBuffer(r.g, sr.options, r.mesh.triangles);
  r.toon = StoredToonParams(bk);
  return r;
}

}  // namespace st
