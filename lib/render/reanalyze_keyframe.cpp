// A baked keyframe's analysis reproduced from the file: see reanalyze_keyframe.h.
#include "render/reanalyze_keyframe.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include "bake/analysis_record.h"
#include "gbuffer/render_gbuffer.h"
#include "segment/segment_gbuffer.h"

namespace st {
namespace {

// The stored K_smooth with the flat class restored (see reanalyze_keyframe.h): when the
// quantization bin holding 0 holds many times more vertices than the bins beside it, those
// vertices had K = 0 exactly (flat faces: a point mass the bake's flat test classified as 0)
// and are set back to 0. A bin of a smooth distribution (a parabolic line crossing) holds
// about as many as its neighbours and keeps its decoded values.
void RestoreFlatGauss(const BakedAsset& asset, std::vector<double>& k) {
  const int bits = asset.gauss_smooth_bits;
  if (bits <= 0 || k.empty()) return;
  const auto [lo_it, hi_it] = std::minmax_element(k.begin(), k.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(lo < 0 && hi > 0)) return;
  const double step = (hi - lo) / static_cast<double>((std::uint64_t(1) << bits) - 1);
  // Bin of a decoded value: lo + bin · step up to float rounding of Draco's dequantization.
  auto bin = [&](double v) { return std::llround((v - lo) / step); };
  const long long zero = bin(0.0);
  std::int64_t count[5] = {0, 0, 0, 0, 0};  // bins zero−2 … zero+2
  for (double v : k) {
    const long long d = bin(v) - zero;
    if (d >= -2 && d <= 2) ++count[d + 2];
  }
  const std::int64_t beside = std::max({count[0], count[1], count[3], count[4], std::int64_t(1)});
  constexpr std::int64_t kPointMass = 8;  // a point mass, not the density's share
  if (count[2] < kPointMass * beside) return;
  for (double& v : k)
    if (bin(v) == zero) v = 0.0;
}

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
  RestoreFlatGauss(asset, r.gauss);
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
