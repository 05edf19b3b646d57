#pragma once
// `verify` on an animated bake (issue 22; docs/animation.md): keyframe k is verified on its
// own pose — the asset posed at the keyframe's animation and time (gltf/pose_baked_file.h,
// passed in as `pose` so this stage stays free of glTF) — with every check of VerifyBaked
// (verify_baked.h). Each keyframe is verified as a one-keyframe asset; results, report
// entries and failure messages keep the keyframe's own index (VerifyOptions::keyframe_number).
// Golden images of keyframe k are DIR/<name>_k<K>.png, the names of a static bake.

#include <functional>

#include "render/verify_baked.h"

namespace st {

// The asset (all keyframes, rest vertices) with the positions and normals of keyframe k's
// pose.
using KeyframePoseFn = std::function<Result<BakedAsset>(std::size_t keyframe)>;

// `albedo` as in VerifyBaked (per rest triangle: posing keeps the triangles).
Result<Verification> VerifyBakedPoses(const BakedAsset& rest, const KeyframePoseFn& pose,
                                      const VerifyOptions& options,
                                      const SurfaceAlbedo* albedo = nullptr);

}  // namespace st
