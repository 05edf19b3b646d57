#pragma once
// The bake report (interfaces.md "Bake report") from a MeshAnalysis: one entry per input
// with mesh statistics, repairs, timings and per-keyframe results of every stage. `light`
// and `bake` write it; `bake -j` merges the entries of its jobs.

#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/analyze_mesh.h"

namespace st {

// One keyframe: the light stage's fields (light_report.h) plus ratio_offsets per segment,
// in_range_offsets, depth_mse*, depth_mse_harmonic*, feature fractions and lines.
nlohmann::json KeyframeReportJson(const KeyframeAnalysis& ka, const AnalysisOptions& options,
                                  bool trace = false);

// One input: path, output, mesh, timings_s (load, curvature, keyframes, encode, total) and
// keyframes. `encode_s`/`total_s` come from the caller (the bake writes after analysing).
nlohmann::json InputReportJson(const MeshAnalysis& a, const AnalysisOptions& options,
                               const std::string& path, const std::string& output,
                               double encode_s, double total_s, bool trace = false);

}  // namespace st
