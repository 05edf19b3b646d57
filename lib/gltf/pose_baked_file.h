#pragma once
// Animated bakes on the consumer side (issue 22; docs/animation.md "Rendering"): an
// enriched glTF keeps the input's skins, morph targets and animations, and each baked
// keyframe records the animation it was analysed on (BakedKeyframe::animation). The
// reference renderer and `verify` pose the asset on the CPU (lib/anim through
// pose_gltf_scene.h, the same function the analysis posed with) and feed the posed
// positions and normals to the existing GL path; every per-vertex array (offsets, ridge
// thresholds, curvature) stays on the rest vertices.
//
// The pose of a frame at time t: FrameState::animation (frame_state.h: the nearest
// keyframe's, whose lines are drawn) at t, clamped into that clip by the samplers; the rest
// pose when that keyframe has none.

#include <filesystem>
#include <memory>

#include "bake/baked_asset.h"
#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/read_mesh.h"
#include "toon/surface_albedo.h"

namespace st {

struct AnimatedBake {
  BakedAsset asset;                      // at rest (read_enriched_gltf.h)
  std::shared_ptr<const GltfAsset> gltf;  // the document (null: a baked .glb/.drc, never posed)
  SurfaceAlbedo albedo;  // the document's model colour per triangle (gltf_albedo.h), or empty
  bool animated() const;                  // some keyframe names an animation
};

// ReadAnyBakedFile, plus the glTF document when the file is an enriched glTF. Errors as
// ReadAnyBakedFile; Code::kInvalidInput when a keyframe names an animation the document
// does not have, or names one in a file that has no document.
Result<AnimatedBake> ReadAnimatedBake(const std::filesystem::path& path,
                                      const ReadOptions& limits = {});

// The asset with the positions and normals of `animation` at `time` (-1: the rest asset
// itself); normals posed from the document's NORMAL, else area-weighted as the reader does.
Result<BakedAsset> PoseBake(const AnimatedBake& bake, int animation, double time);

}  // namespace st
