#pragma once
// Filling a BakedAsset from the stages' own structs: the mesh and curvature part, and a
// keyframe's view part (camera, ipd, convergence, starting light) from the views file.
// The pipeline then sets what later stages compute (solved light, offsets, thresholds,
// lines) directly in the struct.

#include "bake/baked_asset.h"
#include "curvature/curvature.h"
#include "mesh/mesh.h"
#include "view/views_file.h"

namespace st {

// Positions, triangles, and every per-vertex curvature attribute; normals are the curvature
// stage's (the vertex normals everything was computed with). Values converted to float.
// Precondition: c was computed on `mesh`.
BakedAsset BakedAssetFromMesh(const Mesh& mesh, const CurvatureField& c);

// Keyframe k of `views` (precondition: k < views.keyframes.size()): time, camera, ipd,
// convergence (the views file's, or |eye − target|), light_initial = light = the keyframe's
// starting light. Everything else keeps the BakedKeyframe defaults.
BakedKeyframe BakedKeyframeFromViews(const Views& views, std::size_t k);

}  // namespace st
