#pragma once
// Animated keyframes in the analysis (issue 22; docs/animation.md "Per-pose analysis").
// A keyframe that names an animation (views file, docs/views.md) is analysed on the scene
// posed at its time (gltf/pose_gltf_scene.h) and welded/repaired like the rest pose: the
// full per-keyframe analysis of analyze_mesh.h (curvature, G-buffer, segments, light,
// offsets, depth, lines) runs on that surface, exactly as if the pose had been written out as
// a static mesh. The posed surface keeps the rest vertices (same count and order), so the
// offsets and ridge thresholds of every keyframe are per rest vertex and ride on the skin.
//
// - the pose's own bounds drive the camera's near/far, the default ipd and the light's scene
//   radius (as for a static mesh of that pose);
// - the weld and repair of the pose must give the rest pose's triangles (they do unless a
//   pose makes distinct seam copies coincide or separate); otherwise the rest topology is
//   kept with the posed positions and computed normals, with a warning;
// - keyframes are analysed one by one (one AnalyzeMesh call per keyframe, the input re-read
//   each time): --coherent (a joint light solve) does not apply across poses (warned);
// - the MeshAnalysis keeps the rest mesh and its curvature (the baked curvature attributes);
//   each posed keyframe carries its posed mesh (KeyframeAnalysis::posed_mesh).

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/analyze_mesh.h"

namespace st {

struct KeyframePose {
  int animation = -1;  // index in the asset; -1: the rest pose
  double time = 0;     // animation clock (seconds), clamped into the clip
};

// The pose of every keyframe of a.views. Errors (Code::kInvalidInput, exit 2): an animation
// the asset does not have (named, with the asset's list), an animation on an input that is
// not glTF. Warnings (into a->views.warnings): a time outside the clip (clamped).
Result<std::vector<KeyframePose>> ResolveKeyframePoses(MeshAnalysis* a,
                                                       const std::string& views_name);

bool AnyAnimated(const std::vector<KeyframePose>& poses);

// Makes `a` (loaded at rest, views read) the analysis input of one posed keyframe: a->mesh
// and a->bounds of the pose, a->views re-read with those bounds.
Status PoseAnalysisInput(MeshAnalysis* a, const KeyframePose& pose,
                         const std::filesystem::path& views_path, const AnalysisOptions& o);

// Every keyframe on its own pose; `rest` is the input loaded at rest with its views.
Result<MeshAnalysis> AnalyzePoses(MeshAnalysis rest, const std::vector<KeyframePose>& poses,
                                  const std::filesystem::path& mesh_path,
                                  const std::filesystem::path& views_path,
                                  const AnalysisOptions& o, const ProgressFn& progress);

}  // namespace st
