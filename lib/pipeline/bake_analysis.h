#pragma once
// Fills the baked file's struct (lib/bake/baked_asset.h) from a finished analysis: mesh,
// curvature attributes, and per keyframe the camera, stereo, toon parameters, solved light,
// offsets at full strength, the per-vertex ridge threshold T = threshold_v / feature_size²
// (what a runtime compares q1 with), strokes, contours and borders, and what verify needs to
// re-measure (analysis size, segmentation threshold, per-segment ratios).

#include "bake/baked_asset.h"
#include "pipeline/analyze_mesh.h"

namespace st {

BakedAsset BakedAssetFromAnalysis(const MeshAnalysis& analysis, const AnalysisOptions& options);

}  // namespace st
