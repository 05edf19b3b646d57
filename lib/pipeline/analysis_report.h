#pragma once
// The bake report (interfaces.md "Bake report") from a MeshAnalysis: one entry per input
// with mesh statistics, repairs, timings and per-keyframe results of every stage. `light`
// and `bake` write it; `bake -j` merges the entries of its jobs.

#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/analyze_mesh.h"

namespace st {

// One keyframe: the light stage's fields (light_report.h) plus ratio_offsets (at the baked
// aggressiveness), ratio_offsets_full (a = 1) and visible_vertices per segment,
// in_range_offsets (baked aggressiveness), in_range_offsets_reachable (over segments with
// enough visible vertices), in_range_offsets_full, offsets {aggressiveness,
// assigned_vertices, reachable_segments, max_edge_jump, cut_segments, pinned_segments,
// refine_rounds, solver_iterations, out_of_range [{id, pixels, visible_vertices,
// ratio_offsets, reachable}]}, depth_mse*, depth_mse_harmonic*, feature fractions and lines.
nlohmann::json KeyframeReportJson(const KeyframeAnalysis& ka, const AnalysisOptions& options,
                                  bool trace = false);

// The stereo-matcher model's fields (with AnalysisOptions::matcher): depth_matcher_initial,
// depth_matcher, depth_matcher_offsets (RMS disparity error, px) and depth_matcher_detail
// {initial, light, offsets: {rmse_px, within_1px, rmse_normalized, missing, scored_pixels,
// disparity_range, search}}; depth_matcher_lines_initial, depth_matcher_lines,
// depth_matcher_lines_offsets and depth_matcher_lines_detail {initial, light, offsets,
// line_pixels: [left, right]}: the same three shadings with the keyframe's baked lines drawn
// into both eyes (draw_eye_lines.h).
void AddMatcherJson(const KeyframeAnalysis& ka, const AnalysisOptions& options,
                    nlohmann::json* keyframe);

// The light objective's fields (docs/depth.md): "objective" always; with --objective
// depth|both also objective_weight (both), light_ratio, objective_chosen, objective_values
// {initial, ratio[, refined]}, objective_candidates [{name, light, objective, ratio_cost,
// prior, depth_mse, depth_mse_harmonic (initial and chosen only), depth_mse_offsets,
// depth_mse_harmonic_offsets}] and
// objective_search {evaluations, size, start, harmonic_iterations, objective_start,
// objective_end, time_search, time_check}.
void AddObjectiveJson(const KeyframeAnalysis& ka, const AnalysisOptions& options,
                      nlohmann::json* keyframe);

// One input: path, output, mesh, timings_s (load, curvature, keyframes, encode, total) and
// keyframes. `encode_s`/`total_s` come from the caller (the bake writes after analysing).
nlohmann::json InputReportJson(const MeshAnalysis& a, const AnalysisOptions& options,
                               const std::string& path, const std::string& output, double encode_s,
                               double total_s, bool trace = false);

}  // namespace st
