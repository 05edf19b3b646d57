#pragma once
// The analysis pipeline in one call (docs/architecture.md): load + repair → [subdivide] →
// curvature → per keyframe: stereo rig → center-eye G-buffer → segments → light → offsets.
// (Lines and the depth-error field join here as their stage lands.) `bake`, `light` and
// the debug commands all run it, so they agree by construction.
//
// Keyframes are analysed one after another with one GL context (the G-buffer renderer keeps
// the compiled shaders); the stages inside are parallel. With a coherent weight > 0 and the
// ceres solver, the lights of all keyframes are solved jointly (lib/light).
// Deterministic: same inputs and options give identical results at any thread count.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "curvature/curvature.h"
#include "gbuffer/gbuffer.h"
#include "light/optimize_light.h"
#include "mesh/load_mesh.h"
#include "segment/segment_gbuffer.h"
#include "shading/compute_offsets.h"
#include "view/camera.h"
#include "view/views_file.h"

namespace st {

struct AnalysisOptions {
  LoadOptions load;
  int subdivide = 0;  // Loop steps before processing (--subdivide)
  CurvatureOptions curvature;
  int width = 1024;  // analysis resolution (--size)
  int height = 1024;
  SegmentOptions segment;
  LightOptions light;          // start_light is taken from each keyframe
  double coherent_weight = 0;  // --coherent W
  bool offsets = true;         // compute per-vertex offsets
  OffsetOptions offset;
  double aggressiveness = 0.5;  // stored default (--aggressiveness)
  // Stop after this stage (for the debug commands): "segments" skips light and offsets.
  std::string last_stage = "offsets";
};

std::string ValidateAnalysisOptions(const AnalysisOptions& o);

struct StageTimings {
  double load = 0, curvature = 0, gbuffer = 0, segments = 0, light = 0, offsets = 0;
};

struct KeyframeAnalysis {
  Keyframe keyframe;
  StereoRig rig;
  EyeView center;
  GBuffer gbuffer;
  Segmentation segments;
  LightSolution light;
  OffsetResult offsets;
};

struct MeshAnalysis {
  LoadedMesh loaded;  // as read and repaired (before subdivision)
  Mesh mesh;          // what was processed (after subdivision)
  Bounds bounds;
  CurvatureField curvature;
  Views views;
  std::vector<KeyframeAnalysis> keyframes;
  StageTimings timings;  // seconds, summed over keyframes
};

// Progress callback: stage name and keyframe (−1 for per-mesh stages).
using ProgressFn = std::function<void(const std::string& stage, int keyframe)>;

// `views_path` empty: the default keyframe (interfaces.md). `only_keyframe` >= 0 analyses
// just that keyframe (debug commands). Errors: kInvalidInput for the mesh or views file,
// kProcessing when GL or a stage fails.
Result<MeshAnalysis> AnalyzeMesh(const std::filesystem::path& mesh_path,
                                 const std::filesystem::path& views_path,
                                 const AnalysisOptions& options, int only_keyframe = -1,
                                 const ProgressFn& progress = nullptr);

}  // namespace st
