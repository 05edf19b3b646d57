// `verify` on an animated bake (verify_poses.h).
#include "render/verify_poses.h"

namespace st {

Result<Verification> VerifyBakedPoses(const BakedAsset& rest, const KeyframePoseFn& pose,
                                      const VerifyOptions& o, const SurfaceAlbedo* albedo) {
  Verification out;
  for (std::size_t k = 0; k < rest.keyframes.size(); ++k) {
    Result<BakedAsset> posed = pose(k);
    if (!posed.ok()) return posed.status();
    posed->keyframes = {rest.keyframes[k]};
    VerifyOptions ok = o;
    ok.keyframe_number = k;  // messages and golden names DIR/<name>_k<K>.png as for a static bake
    Result<Verification> v = VerifyBaked(*posed, ok, albedo);
    if (!v.ok()) return v.status();
    for (KeyframeVerification& kv : v->keyframes) out.keyframes.push_back(std::move(kv));
    if (k == 0) out.report = v->report;  // metric, size
    else out.report["keyframes"].push_back(v->report["keyframes"][0]);
    out.report["keyframes"].back()["failures"] = out.keyframes.back().failures;
    out.passed = out.passed && v->passed;
    out.written.insert(out.written.end(), v->written.begin(), v->written.end());
  }
  out.report["passed"] = out.passed;
  return out;
}

}  // namespace st
