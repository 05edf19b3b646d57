#pragma once
// Command-line options of the analysis pipeline, shared by `bake`, `light`, `lines`,
// `segments` and `compare` (one definition and one set of defaults, so the commands cannot
// drift apart: the same options give the same analysis). interfaces.md lists the bake options.

#include <string>

#include "cli.h"
#include "pipeline/analyze_mesh.h"

namespace st::cli {

struct AnalysisSettings {
  std::string views;
  std::string size = "1024x1024";
  std::string ratio = "0.375,0.625";
  std::string weight = "constant";
  std::string solver = "ceres";
  std::string objective = "depth";  // docs/depth.md: lowest harmonic error on all 8 meshes
  double objective_weight = DepthObjectiveOptions{}.weight;
  int objective_size = DepthObjectiveOptions{}.size;
  int objective_evaluations = DepthObjectiveOptions{}.max_evaluations;
  bool objective_line_features = DepthObjectiveOptions{}.line_features;
  bool objective_offsets_test = DepthObjectiveOptions{}.offsets_against_none;
  bool objective_front_bound = DepthObjectiveOptions{}.front_bound;
  double threshold = 0.5;
  double aggressiveness = 0.5;
  int subdivide = 0;
  int smooth_iterations = 1;
  std::string areas = "trimesh2";  // CurvatureOptions::areas
  bool strict = false;
  bool no_weld = false;         // --no-weld
  double weld_tolerance = 0.0;  // --weld-tolerance (fraction of the bbox diagonal)
  double coherent = 0;
  unsigned seed = 1;
  double prior_weight = LightOptions{}.prior_weight;
  bool last = false;
  double depth_threshold = SegmentOptions{}.depth_threshold;
  std::int64_t min_segment_pixels = SegmentOptions{}.min_segment_pixels;
  bool depth_only = false;
  bool no_offsets = false;
  std::string offset_target = "nearest";
  std::string offset_method = "solve";
  double offset_smoothing = OffsetOptions{}.smoothing;
  std::string offset_borders = "adaptive";
  int offset_cut_band = OffsetOptions{}.cut_band;
  double ridge_threshold = RidgeOptions{}.threshold;
  double feature_size = 0;
  double adaptive_strength = AdaptiveThresholdOptions{}.strength;
  int min_stroke_vertices = StrokeOptions{}.min_vertices;
  double join_px = StrokeOptions{}.join_distance_px;
  int stroke_smooth = StrokeOptions{}.smooth_iterations;
};

void AddAnalysisOptions(CLI::App& sub, AnalysisSettings& s);
// Usage errors (Code::kUsage) name the option.
Status ToAnalysisOptions(const AnalysisSettings& s, AnalysisOptions* o);

}  // namespace st::cli
