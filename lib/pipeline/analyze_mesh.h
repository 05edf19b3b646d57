#pragma once
// The analysis pipeline in one call (docs/architecture.md): load + repair → [subdivide] →
// curvature → per keyframe: stereo rig → center-eye G-buffer → segments → light → offsets →
// toon images and perceived-depth error (nearest and harmonic; initial light, solved light,
// solved light + offsets) → depth-adaptive ridge threshold → apparent ridges, contours,
// borders → strokes. `bake`, `light`, `lines` and the debug commands all run it, so they
// agree by construction.
//
// Keyframes are analysed one after another with one GL context (the G-buffer renderer keeps
// the compiled shaders); the stages inside are parallel. With a coherent weight > 0 and the
// ceres solver, the lights of all keyframes are solved jointly (lib/light).
// Deterministic: same inputs and options give identical results at any thread count.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "curvature/curvature.h"
#include "depth/adaptive_threshold.h"
#include "depth/depth_error.h"
#include "gltf/gltf_scene_mesh.h"
#include "gbuffer/gbuffer.h"
#include "light/optimize_light.h"
#include "light/optimize_light_depth.h"
#include "lines/apparent_ridges.h"
#include "lines/cluster_strokes.h"
#include "lines/contours.h"
#include "mesh/load_mesh.h"
#include "pipeline/render_stereo_eyes.h"
#include "segment/segment_gbuffer.h"
#include "shading/compute_offsets.h"
#include "toon/toon_evaluator.h"
#include "toon/toon_params.h"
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
  bool segment_by_depth_only = false;  // thesis rule: no mesh adjacency (docs/segmentation.md)
  // The toon model (threshold, ratio range, aggressiveness = the stored default strength of
  // the offsets, colours): the one copy every stage's evaluator is built with.
  ToonParams toon;
  LightOptions light;  // start_light is taken from each keyframe
  double coherent_weight = 0;          // --coherent W
  // What the light optimizes (--objective, light/optimize_light_depth.h): ratio = the light
  // solver alone; depth / both then run the depth solver from its solution per keyframe.
  DepthObjectiveOptions objective;
  bool offsets = true;  // compute per-vertex offsets
  OffsetOptions offset;
  RidgeOptions ridges;                // threshold (--ridge-threshold), feature size
  AdaptiveThresholdOptions adaptive;  // strength 0 disables the depth-adaptive threshold
  StrokeOptions strokes;              // join distance, smoothing, minimum vertices
  // The stereo-matcher depth model (match_toon_stereo.h) in the depth stage: both eyes'
  // G-buffers (rendered by the view stage, render_stereo_eyes.h), toon-shaded without lines,
  // matched for the initial light, the solved light and the solved light + offsets (report
  // `depth_matcher*`), and after the lines stage the same three with the keyframe's lines
  // drawn into both eyes (draw_eye_lines.h, `depth_matcher_lines*`). The depth objective's
  // acceptance rule matches on the same eyes (they are rendered for it even with matcher =
  // false).
  bool matcher = true;
  StereoMatcherOptions matcher_options;
  // Stop after this stage (for the debug commands): "segments" skips everything after the
  // segmentation, "light" everything after the light, "offsets" the lines and depth.
  std::string last_stage = "lines";
  // false (the bake): each keyframe's image-sized records — center G-buffer, toon evaluator,
  // eyes, depth field, the depth solver's field — are released right after its lines step,
  // so that what the bake keeps (offsets, lines, numbers) is all that outlives the analysis
  // (peak memory, issue 20). The debug commands keep them (they draw from them).
  bool keep_images = true;
  // true (the bake with two or more threads): the last keyframe's stereo-matcher measures of
  // the depth and lines-matcher steps — report-only, nothing baked reads them — are left to
  // MeasurePendingReportMetrics, so that the caller runs them beside its serial encode (stage
  // overlap, issue 20). The numbers are the same either way; that keyframe's eyes live until
  // then. AnalyzePoses' per-keyframe analyses never defer.
  bool defer_report_metrics = false;
};

std::string ValidateAnalysisOptions(const AnalysisOptions& o);

struct StageTimings {
  double load = 0, curvature = 0, gbuffer = 0, segments = 0, light = 0, offsets = 0, depth = 0,
         lines = 0;
  double light_depth = 0;  // the depth objective's refinement (search + full-size check)
  double matcher = 0;      // the stereo-matcher model (part of the depth stage)
  double matcher_lines = 0;  // the same with the drawn lines (after the lines stage)
};

struct KeyframeAnalysis {
  Keyframe keyframe;
  StereoRig rig;
  EyeView center;
  // The centre G-buffer. Without AnalysisOptions::keep_images only its sizes and matrices
  // outlive the view step (the evaluator holds the depth), and nothing of it the lines step.
  GBuffer gbuffer;
  Segmentation segments;
  // SegmentAnchors(segments) (segment/segment_anchors.h): the bake's `segment_anchor`, taken
  // before the label image is released.
  std::vector<std::int64_t> segment_anchors;
  // The keyframe's toon evaluator of (mesh, gbuffer, segments, options.toon): every light,
  // offsets and depth measurement of this keyframe goes through it. Shared so that its
  // address survives moves of the keyframe (the light problem refers to it).
  std::shared_ptr<const ToonEvaluator> toon;
  // The keyframe's left/right eyes at the analysis size (view stage, render_stereo_eyes.h),
  // when the matcher or the depth objective needs them; released after the lines matcher.
  std::shared_ptr<const StereoEyes> eyes;
  LightSolution light;  // the ratio solver's record (never modified afterwards)
  // --objective depth|both: the depth solver's own record, its candidates (initial, ratio,
  // refined) with their full-size metrics and offsets; the ratio light is candidates[1].
  std::optional<DepthLightSolution> refinement;
  // The keyframe's final light record: the depth solver's when it ran, else the ratio
  // solver's. Every later stage (offsets, depth, lines, bake, report) reads this one.
  const LightSolution& final_light() const { return refinement ? refinement->solution : light; }
  // The keyframe's aggressiveness (the baked `aggressiveness`): the depth solver's choice when
  // it ran (optimize_light_depth.h), else the toon params'.
  double final_aggressiveness() const {
    return refinement && refinement->acceptance && !refinement->best().offset_result.offset.empty()
               ? refinement->aggressiveness
               : toon_aggressiveness;
  }
  double toon_aggressiveness = 0.5;  // the toon params' (view stage), what offsets are solved for
  OffsetResult offsets;
  DepthMetrics depth_initial, depth_light, depth_offsets;  // initial light / solved / + offsets
  // Stereo-matcher model (AnalysisOptions::matcher), same three shadings; all 0 when off.
  StereoMatchScore matcher_initial, matcher_light, matcher_offsets;
  // The same three shadings with the keyframe's baked lines drawn into both eyes
  // (draw_eye_lines.h; report `depth_matcher_lines*`), and the line pixels of each eye.
  StereoMatchScore matcher_lines_initial, matcher_lines_light, matcher_lines_offsets;
  std::size_t line_pixels_left = 0, line_pixels_right = 0;
  // The matcher numbers above (and line_pixels_*) are not measured yet: the eyes are kept for
  // MeasurePendingReportMetrics (AnalysisOptions::defer_report_metrics).
  bool report_metrics_pending = false;
  DepthErrorField depth_field;        // of the final image (solved light + offsets), for -> lines
  // The initial light's own lines, for `depth_matcher_lines_initial` (the lines its bake would
  // draw: from its own field without offsets, DepthStep -> LinesStep, then released), when the
  // depth objective did not hand that score forward (its start without offsets).
  DepthErrorField depth_field_initial;
  std::optional<StrokeSet> strokes_initial;
  AdaptiveThreshold ridge_threshold;  // per-vertex ridge threshold (rtsc units)
  double feature_size = 0;
  std::size_t ridge_segments_uniform = 0;  // with the uniform threshold
  ApparentRidges ridges;                   // with the adaptive one
  ContourLines contours;
  StrokeSet strokes;
  // Animated keyframes (analyze_poses.h): the animation index (-1: rest pose), its clamped
  // time, and the posed surface every result above refers to (null: MeshAnalysis::mesh).
  int animation = -1;
  double animation_time = 0;
  std::shared_ptr<const Mesh> posed_mesh;
};

struct MeshAnalysis {
  // As read, welded and repaired (before subdivision). Without --subdivide its mesh is moved
  // into `mesh` below (one copy; loaded.mesh is then empty): read the mesh from `mesh`.
  LoadedMesh loaded;
  // glTF input (lib/gltf): the document and where each primitive's vertices are in `mesh`;
  // null / empty for mesh files.
  std::shared_ptr<const GltfAsset> gltf;
  std::vector<ScenePrimitiveRange> gltf_ranges;
  // Its model colour per triangle of `mesh` (gltf_albedo.h), null when none: every keyframe's
  // evaluator shows tone × albedo and counts texture edges as depth features.
  std::shared_ptr<const SurfaceAlbedo> albedo;
  Mesh mesh;          // what was processed (after subdivision)
  Bounds bounds;
  // The offsets stage's per-mesh record (compute_offsets.h PrepareOffsetMesh: its vertex
  // numbering and graph), made once before the first keyframe when offsets are computed and
  // read by every keyframe's offsets (the depth objective's and the offsets step's); released
  // when the keyframes are analysed (null after AnalyzeMesh returns).
  std::shared_ptr<const OffsetMesh> offset_mesh;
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

// AnalysisOptions::defer_report_metrics: whether some keyframe's matcher numbers are pending,
// and their measurement (the same `options` as the analysis). It writes only those numbers,
// line_pixels_*, the timings and the pending keyframes' eyes and initial-light strokes, and
// reads nothing that the bake's encode writes: it may run beside BakedAssetFromAnalysis and
// the encode of the same analysis (bake_batch.cpp). Once it returns, the analysis is complete.
bool HasPendingReportMetrics(const MeshAnalysis& a);
void MeasurePendingReportMetrics(const AnalysisOptions& options, MeshAnalysis& a);

}  // namespace st
