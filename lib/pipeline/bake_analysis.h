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

// The lines a keyframe's baked file draws (the one rule BakedAssetFromAnalysis stores and the
// matcher's eye images draw, draw_eye_lines.h): its strokes (world space, float; a closed
// stroke repeats its first point), contours and borders (each edge a 2-point polyline on
// `surface`, the keyframe's posed mesh or the analysis mesh).
struct KeyframeLines {
  BakedPolylines strokes, contours, borders;
};
KeyframeLines BakedKeyframeLines(const KeyframeAnalysis& ka, const Mesh& surface);
// The same from strokes and contour lines not (yet) in a keyframe's record (the depth
// objective's lines of a candidate light, issue 23).
KeyframeLines BakedKeyframeLines(const StrokeSet& strokes, const ContourLines& contours,
                                 const Mesh& surface);

}  // namespace st
