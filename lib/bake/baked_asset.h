#pragma once
// The bake stage's manual, part 1: BakedAsset, everything a baked file holds
// (issue 8; file layout in docs/format.md). The pipeline fills one BakedAsset; the writer
// (write_baked.h) turns it into .glb / .drc bytes, the reader (read_baked.h) gives it back.
//
// Units and conventions are those of the stages that produce the values:
// - positions in the units of the input mesh; normals unit length (thesis §3.3 toon rule
//   L·N uses them as stored);
// - curvature as lib/curvature (Rusinkiewicz 2004; thesis §3.4, §4.5.1): k1, k2 in 1/length,
//   |k1| >= |k2|, positive where convex; d1 unit, d2 = n × d1 is not stored; dcurv =
//   (C111, C112, C122, C222) in the (d1, d2) frame, 1/length²; K_smooth 1/length²;
// - per keyframe (thesis §4.3, §4.2): the shading offset O_v added to L·N at full strength
//   (the renderer multiplies by the aggressiveness), and the apparent-ridge threshold T
//   compared with q1 (interfaces.md "Ridges CSV": T = threshold / feature_size²).
//
// Every per-vertex array is empty (absent from the file) or has exactly one entry per
// position. Values are float32 because that is what the file stores; an asset read back from
// a file has the codec's vertex order (Draco's Edgebreaker renumbers vertices, docs/format.md
// "Vertex order"), with every per-vertex array permuted consistently.
// No timestamps: the same asset gives byte-identical files.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "mesh/mesh.h"
#include "stereotoon/version.h"

namespace st {

// Incremented on every incompatible change of docs/format.md. The reader refuses others.
inline constexpr int kBakedFormatVersion = 1;

// Polylines (strokes, contours or border lines) in world space. Polyline i is
// points[offsets[i] .. offsets[i+1]); offsets is empty (no polylines) or starts at 0, never
// decreases and ends at points.size(). Every polyline has >= 2 points; a closed loop
// repeats its first point at its end.
struct BakedPolylines {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> offsets;

  std::size_t polyline_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t segment_count() const { return points.size() - polyline_count(); }
  bool empty() const { return polyline_count() == 0; }
  // Appends one polyline (precondition: >= 2 points).
  void Add(const std::vector<Eigen::Vector3f>& polyline);
};

// The center-eye camera of a keyframe (views file, interfaces.md).
struct BakedCamera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 3);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  double fov_y_deg = 40.0;
};

struct BakedKeyframe {
  double time = 0.0;
  // The animation whose pose at `time` this keyframe was analysed on (index in the glTF
  // asset's animations; -1: the rest pose). Issue 22, docs/animation.md.
  int animation = -1;
  BakedCamera camera;
  double ipd = 0.0;             // world units between the eyes
  double convergence = 1.0;     // world units, center eye -> zero-disparity plane
  double toon_threshold = 0.5;  // bright where L·N + a·O > this
  Eigen::Vector3d bright_color = Eigen::Vector3d(1.0, 1.0, 1.0);  // linear RGB in [0, 1]
  Eigen::Vector3d dark_color = Eigen::Vector3d(0.35, 0.35, 0.35);
  double ratio_min = 0.375;  // acceptable bright fraction per segment (--ratio)
  double ratio_max = 0.625;
  Eigen::Vector3d light_initial = Eigen::Vector3d(0, 0, 3);  // starting light position
  Eigen::Vector3d light = Eigen::Vector3d(0, 0, 3);          // solved light position
  double aggressiveness = 0.5;         // default strength the renderer applies to the offsets
  std::vector<float> shading_offset;   // per vertex or empty
  std::vector<float> ridge_threshold;  // per vertex or empty
  BakedPolylines strokes;              // clustered apparent ridges (§4.2.1)
  BakedPolylines contours;             // silhouette/contour edges (§4.2.2)
  BakedPolylines borders;              // boundary edges of open meshes
  // The analysis record: every parameter a reader needs to reproduce the analysis of this
  // keyframe, and what it measured (docs/format.md "Analysis record"), so `verify` can
  // re-measure and compare. The toon parameters are the fields above (toon_threshold,
  // ratio_min/max, aggressiveness, colours). Zero / empty when unknown (files written before
  // the record existed): `verify` then fails with the reason instead of skipping.
  int analysis_width = 0;   // center-eye G-buffer size
  int analysis_height = 0;
  double segment_depth_threshold = 0;        // SegmentOptions::depth_threshold (fraction)
  double segment_depth_threshold_world = 0;  // SegmentOptions::depth_threshold_world (0: relative)
  std::int64_t segment_min_pixels = 0;       // SegmentOptions::min_segment_pixels (0: unknown)
  double segment_flat_k = -1;                // SegmentOptions::flat_k (< 0: unknown)
  std::string segment_rule;    // "mesh" (through mesh adjacency) | "depth_only" | "" unknown
  std::string objective;       // light objective: "ratio" | "depth" | "both" | "" unknown
  std::string solver;          // ratio solver: "random" | "anneal" | "thesis" | "ceres"
  bool offsets = true;         // offsets were computed (false: --no-offsets, zeros stored)
  // Each segment's bright fraction with the solved light and the offsets at the default
  // aggressiveness, as the bake measured it (the toon evaluator on the G-buffer).
  std::vector<float> segment_ratio;
  // Per segment, in segment_ratio's order: its pixel count in the analysis G-buffer and its
  // anchor pixel (segment/segment_anchors.h: the pixel farthest from the segment's border,
  // y · analysis_width + x, row 0 = top), so that a reader who segments the view again finds
  // each segment by place, whatever its new label (segment/match_segments.h). Both empty in
  // files written before they existed: readers then compare by index and need the same count.
  std::vector<std::int64_t> segment_pixels;
  std::vector<std::int64_t> segment_anchor;
};

struct BakedAsset {
  int format_version = kBakedFormatVersion;
  std::string tool_version = kVersion;

  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // unit, one per vertex (required)
  std::vector<Tri> triangles;            // counter-clockwise from outside

  std::vector<Eigen::Vector2f> curvature;        // (k1, k2)
  std::vector<Eigen::Vector3f> principal_dir;    // d1
  std::vector<Eigen::Vector4f> curvature_deriv;  // (C111, C112, C122, C222)
  std::vector<float> gauss_smooth;               // K_smooth
  // The bits K_smooth was stored with (the root record's informative `quantization_bits`;
  // 0 = unquantized or not recorded). A reader that segments again needs it to tell the
  // decoded value of an exact 0 from a small curvature (render/reanalyze_keyframe.h).
  int gauss_smooth_bits = 0;

  std::vector<BakedKeyframe> keyframes;

  std::size_t vertex_count() const { return positions.size(); }
};

// The analysis record of a keyframe is complete: every field `verify` needs to reproduce the
// segmentation and re-measure the ratios is known. Empty when complete, else the names of
// the missing fields (for the message).
std::string MissingAnalysisFields(const BakedKeyframe& keyframe);

// Attribute names in the files (docs/format.md "Attributes"). Per-keyframe names carry the
// keyframe index: "_SHADING_OFFSET_0".
inline constexpr const char* kAttrPosition = "POSITION";
inline constexpr const char* kAttrNormal = "NORMAL";
inline constexpr const char* kAttrCurvature = "_CURVATURE";
inline constexpr const char* kAttrPrincipalDir = "_PRINCIPAL_DIR";
inline constexpr const char* kAttrCurvatureDeriv = "_CURVATURE_DERIV";
inline constexpr const char* kAttrGaussSmooth = "_GAUSS_SMOOTH";
inline constexpr const char* kAttrShadingOffsetPrefix = "_SHADING_OFFSET_";
inline constexpr const char* kAttrRidgeThresholdPrefix = "_RIDGE_THRESHOLD_";

// Checks the invariants above (counts, finiteness, unit normals within 1e-3, triangle
// indices in range, polyline offsets, format version). Code::kProcessing with a message
// naming the array, element and keyframe: an asset the pipeline got wrong.
Status ValidateBakedAsset(const BakedAsset& asset);

// Drops vertices that no triangle references (Draco's Edgebreaker cannot store them, so the
// writer applies this itself) and renumbers triangles, keeping the order of the others.
// Returns the number of vertices removed.
std::size_t RemoveUnreferencedVertices(BakedAsset& asset);

}  // namespace st
