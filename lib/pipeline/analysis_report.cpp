#include "pipeline/analysis_report.h"

#include "light/light_report.h"

#include <cmath>

namespace st {

namespace {

// The acceptance rule's values (optimize_light_depth.h): the start's and the chosen
// candidate's harmonic error (with their offsets, full resolution) and matcher RMSE (full
// resolution, pooled over the polyphase grids, per grid, missing shares), the pooled changes,
// with the rule's tolerances and sizes.
void AddAcceptanceValues(const DepthCandidate& c, nlohmann::json* v) {
  if (c.harmonic_coarse >= 0) (*v)["depth_mse_harmonic_offsets_coarse"] = c.harmonic_coarse;
  if (std::isfinite(c.harmonic_change)) (*v)["harmonic_change"] = c.harmonic_change;
  if (!c.harmonic_grids.empty()) (*v)["depth_mse_harmonic_offsets_grids"] = c.harmonic_grids;
  if (c.nearest_coarse >= 0) (*v)["depth_mse_offsets_coarse"] = c.nearest_coarse;
  if (std::isfinite(c.nearest_change)) (*v)["nearest_change"] = c.nearest_change;
  if (std::isfinite(c.harmonic_unlined_change))
    (*v)["harmonic_without_lines_change"] = c.harmonic_unlined_change;
  if (std::isfinite(c.nearest_unlined_change))
    (*v)["nearest_without_lines_change"] = c.nearest_unlined_change;
  if (std::isfinite(c.front_harmonic_change))
    (*v)["front_harmonic_change"] = c.front_harmonic_change;
  if (!c.matched) return;
  (*v)["depth_matcher_offsets"] = c.matcher.rmse_px;
  if (c.matched_grids) (*v)["depth_matcher_offsets_coarse"] = c.matcher_coarse.rmse_px;
  (*v)["depth_matcher_offsets_missing"] = {c.matcher.missing, c.matcher_coarse.missing};
  (*v)["depth_matcher_offsets_estimated"] = {c.matcher.rmse_estimated_px,
                                             c.matcher_coarse.rmse_estimated_px};
  nlohmann::json grids = nlohmann::json::array();
  for (const StereoMatchScore& g : c.matcher_grids) grids.push_back(g.rmse_px);
  (*v)["depth_matcher_offsets_grids"] = std::move(grids);
  if (std::isfinite(c.matcher_change)) (*v)["matcher_change"] = c.matcher_change;
  if (std::isfinite(c.matcher_full_change)) (*v)["matcher_full_change"] = c.matcher_full_change;
  if (!c.matched_lines) return;
  // With the candidate's own drawn lines (issue 23).
  (*v)["depth_matcher_lines_offsets"] = c.matcher_lines.rmse_px;
  if (c.matched_grids)
    (*v)["depth_matcher_lines_offsets_coarse"] = c.matcher_lines_coarse.rmse_px;
  nlohmann::json lgrids = nlohmann::json::array();
  for (const StereoMatchScore& g : c.matcher_lines_grids) lgrids.push_back(g.rmse_px);
  (*v)["depth_matcher_lines_offsets_grids"] = std::move(lgrids);
  (*v)["line_pixels"] = {c.line_pixels[0], c.line_pixels[1]};
  if (std::isfinite(c.matcher_lines_change)) (*v)["matcher_lines_change"] = c.matcher_lines_change;
}

nlohmann::json AcceptanceJson(const DepthLightSolution& r, const DepthObjectiveOptions& o) {
  auto values = [&](const DepthCandidate& c) {
    nlohmann::json v = {{"name", c.name}, {"depth_mse_harmonic_offsets", c.offsets.mse_harmonic}};
    AddAcceptanceValues(c, &v);
    return v;
  };
  nlohmann::json j = {{"start", values(r.candidates[r.start])},
                      {"chosen", values(r.best())},
                      {"harmonic_tolerance", o.harmonic_tolerance},
                      {"nearest_tolerance", o.nearest_tolerance},
                      {"front_harmonic_tolerance", o.front_harmonic_tolerance},
                      {"check_stride", o.check_stride},
                      {"matcher_checked", r.matcher_checked},
                      {"matcher_lines_checked", r.matcher_lines_checked},
                      {"line_features", r.line_features},
                      {"time_accept", r.seconds_accept}};
  if (!r.front_verdict.empty())  // optimize_light_depth.h "The front light bounds the choice"
    j["front_bound"] = {{"verdict", r.front_verdict},
                        {"matcher_tolerance", o.front_matcher_tolerance},
                        {"floor_px", o.offsets_floor_px},
                        {"harmonic_tolerance", o.front_harmonic_tolerance},
                        {"start", r.candidates[r.start].name}};
  if (r.start_plain >= 0 && !r.offsets_verdict.empty()) {
    // The initial light's offsets against no offsets (optimize_light_depth.h "The start
    // without offsets"): the start is the one without when they were rejected.
    nlohmann::json v = {{"verdict", r.offsets_verdict},
                        {"start", r.candidates[r.start].name},
                        {"plain_start_factors", o.plain_start_factors},
                        {"floor_px", o.offsets_floor_px}};
    const std::pair<const char*, double> changes[] = {
        {"harmonic_change", r.offsets_harmonic_change},
        {"nearest_change", r.offsets_nearest_change},
        {"matcher_change", r.offsets_matcher_change},
        {"matcher_lines_change", r.offsets_matcher_lines_change},
        {"matcher_loss_px", r.offsets_matcher_loss_px},
        {"matcher_lines_loss_px", r.offsets_matcher_lines_loss_px}};
    for (const auto& [key, value] : changes)
      if (std::isfinite(value)) v[key] = value;
    j["offsets_against_none"] = std::move(v);
  }
  if (r.matcher_checked) {
    j["matcher_tolerance"] = o.matcher_tolerance;
    // (optimize_light_depth.h "The full-resolution matcher"; absent: off)
    if (std::isfinite(o.full_matcher_tolerance))
      j["full_matcher_tolerance"] = o.full_matcher_tolerance;
    if (r.matcher_lines_checked) j["matcher_lines_tolerance"] = o.matcher_lines_tolerance;
    j["matcher_size"] = {r.matcher_width, r.matcher_height};
    j["coarse_size"] = {r.matcher_coarse_width, r.matcher_coarse_height};
  }
  return j;
}

}  // namespace

void AddObjectiveJson(const KeyframeAnalysis& ka, const AnalysisOptions& o, nlohmann::json* jp) {
  // The light objective (--objective; light/optimize_light_depth.h). Every field below is additive.
  (*jp)["objective"] = LightObjectiveName(o.objective.objective);
  if (ka.refinement) {
    const DepthLightSolution& r = *ka.refinement;
    auto vec = [](const Eigen::Vector3d& v) {
      return nlohmann::json::array({v.x(), v.y(), v.z()});
    };
    if (r.objective == LightObjective::kBoth) (*jp)["objective_weight"] = o.objective.weight;
    (*jp)["light_ratio"] = vec(r.candidates[1].light);
    // The ratio solver's own record (its iterations, evaluations, trace); the keyframe's
    // top-level light fields are the depth solver's.
    (*jp)["ratio_solution"] = LightSolutionToJson(ka.light, ka.keyframe.time, false);
    (*jp)["objective_chosen"] = r.best().name;
    nlohmann::json values = nlohmann::json::object();
    nlohmann::json cands = nlohmann::json::array();
    for (const DepthCandidate& c : r.candidates) {
      values[c.name] = c.objective;
      nlohmann::json cj = {{"name", c.name},
                           {"light", vec(c.light)},
                           {"objective", c.objective},
                           {"ratio_cost", c.ratio_cost},
                           {"prior", c.prior},
                           {"aggressiveness", c.aggressiveness},
                           {"depth_mse_offsets", c.offsets.mse},
                           {"depth_mse_harmonic_offsets", c.offsets.mse_harmonic},
                           {"verdict", c.verdict}};
      if (c.plain_measured) {  // the initial and the chosen light (optimize_light_depth.h)
        cj["depth_mse"] = c.plain.mse;
        cj["depth_mse_harmonic"] = c.plain.mse_harmonic;
      }
      AddAcceptanceValues(c, &cj);
      cands.push_back(std::move(cj));
    }
    (*jp)["objective_values"] = std::move(values);
    (*jp)["objective_candidates"] = std::move(cands);
    if (r.acceptance) (*jp)["objective_acceptance"] = AcceptanceJson(r, o.objective);
    nlohmann::json trials = nlohmann::json::array();
    for (const AggressivenessTrial& t : r.aggressiveness_trials)
      trials.push_back({{"aggressiveness", t.aggressiveness},
                        {"in_range_offsets", t.in_range},
                        {"depth_mse_harmonic_reduced", t.harmonic_reduced},
                        {"depth_mse_harmonic_offsets", t.harmonic}});
    if (r.acceptance)
      (*jp)["objective_aggressiveness"] = {{"chosen", r.aggressiveness},
                                           {"factors", o.objective.aggressiveness_factors},
                                           {"trials", std::move(trials)}};
    (*jp)["objective_search"] = {{"evaluations", r.evaluations},
                                 {"size", {r.reduced_width, r.reduced_height}},
                                 {"start", r.search_start},
                                 {"harmonic_iterations", r.harmonic_iterations},
                                 {"objective_start", r.objective_reduced_start},
                                 {"objective_end", r.objective_reduced_end},
                                 {"time_search", r.seconds_search},
                                 {"time_check", r.seconds_check}};
  }
}

namespace {

// The offsets' diagnostics (compute_offsets.h): what they were solved for, how the smoothing
// went, and every segment still out of range at the baked aggressiveness with its pixel and
// visible-vertex counts (those under OffsetOptions::min_vertices cannot be reached).
nlohmann::json OffsetsJson(const OffsetResult& r, const Segmentation& seg,
                           const AnalysisOptions& o) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t s = 0; s < r.ratio_offsets_default.size(); ++s) {
    const double x = r.ratio_offsets_default[s];
    if (RatioInRange(x, o.toon)) continue;
    const int verts = s < r.visible_vertices.size() ? r.visible_vertices[s] : 0;
    out.push_back({{"id", s},
                   {"pixels", s < seg.sizes.size() ? seg.sizes[s] : 0},
                   {"visible_vertices", verts},
                   {"ratio_offsets", x},
                   {"reachable", verts >= o.offset.min_vertices}});
  }
  return {{"aggressiveness", r.aggressiveness},
          {"assigned_vertices", r.assigned_vertices},
          {"reachable_segments", r.reachable_segments},
          {"max_edge_jump", r.max_edge_jump},
          {"cut_segments", r.cut_segments},
          {"hard_cut_segments", r.hard_cut_segments},
          {"pinned_segments", r.pinned_segments},
          {"refine_rounds", r.refine_rounds},
          {"solver_iterations", r.solver_iterations},
          {"out_of_range", std::move(out)}};
}

}  // namespace

void AddMatcherJson(const KeyframeAnalysis& ka, const AnalysisOptions& o, nlohmann::json* jp) {
  // The stereo-matcher model (match_toon_stereo.h; interfaces.md "Additions"): RMS disparity
  // error in px for the initial light, the solved light and the solved light + offsets, and
  // the rest of each score under depth_matcher_detail.
  if (!o.matcher) return;
  (*jp)["depth_matcher_initial"] = ka.matcher_initial.rmse_px;
  (*jp)["depth_matcher"] = ka.matcher_light.rmse_px;
  (*jp)["depth_matcher_offsets"] = ka.matcher_offsets.rmse_px;
  auto detail = [](const StereoMatchScore& m) {
    return nlohmann::json{{"rmse_px", m.rmse_px},
                          {"within_1px", m.within_1px},
                          {"rmse_normalized", m.rmse_normalized},
                          {"missing", m.missing},
                          {"rmse_estimated_px", m.rmse_estimated_px},
                          {"scored_pixels", m.scored_pixels},
                          {"disparity_range", {m.disparity_min, m.disparity_max}},
                          {"search", {m.search_min, m.search_count}}};
  };
  (*jp)["depth_matcher_detail"] = {{"initial", detail(ka.matcher_initial)},
                                   {"light", detail(ka.matcher_light)},
                                   {"offsets", detail(ka.matcher_offsets)}};
  // The same with the keyframe's baked lines drawn into both eyes (draw_eye_lines.h).
  (*jp)["depth_matcher_lines_initial"] = ka.matcher_lines_initial.rmse_px;
  (*jp)["depth_matcher_lines"] = ka.matcher_lines_light.rmse_px;
  (*jp)["depth_matcher_lines_offsets"] = ka.matcher_lines_offsets.rmse_px;
  (*jp)["depth_matcher_lines_detail"] = {
      {"initial", detail(ka.matcher_lines_initial)},
      {"light", detail(ka.matcher_lines_light)},
      {"offsets", detail(ka.matcher_lines_offsets)},
      {"line_pixels", {ka.line_pixels_left, ka.line_pixels_right}}};
}

nlohmann::json KeyframeReportJson(const KeyframeAnalysis& ka, const AnalysisOptions& o,
                                  bool trace) {
  const LightSolution& light = ka.final_light();
  nlohmann::json j = LightSolutionToJson(light, ka.keyframe.time, trace);
  const bool offsets = !ka.offsets.ratio_offsets_default.empty();
  // What the baked file shows: the offsets × the keyframe's aggressiveness (the depth
  // solver's choice when it ran, else the one they were solved for).
  const bool chosen = offsets && ka.refinement && ka.refinement->acceptance;
  const std::vector<double>& shown =
      chosen ? ka.refinement->ratio_offsets : ka.offsets.ratio_offsets_default;
  j["aggressiveness"] = ka.final_aggressiveness();
  if (j.contains("segments")) {
    for (std::size_t s = 0; s < j["segments"].size(); ++s) {
      // ratio_offsets: the toon rule re-evaluated on the G-buffer with the smoothed offsets at
      // the keyframe's aggressiveness (what a runtime shows); _full at aggressiveness 1.
      j["segments"][s]["ratio_offsets"] =
          offsets && s < shown.size() ? shown[s] : light.segments[s].ratio;
      if (offsets && s < ka.offsets.ratio_offsets.size())
        j["segments"][s]["ratio_offsets_full"] = ka.offsets.ratio_offsets[s];
      if (offsets && s < ka.offsets.visible_vertices.size())
        j["segments"][s]["visible_vertices"] = ka.offsets.visible_vertices[s];
    }
  }
  j["in_range_offsets"] = chosen    ? ka.refinement->in_range_offsets
                          : offsets ? ka.offsets.in_range_offsets_default
                                    : light.in_range;
  if (offsets) {
    j["in_range_offsets_reachable"] = ka.offsets.in_range_offsets_reachable;
    j["in_range_offsets_full"] = ka.offsets.in_range_offsets;
    j["offsets"] = OffsetsJson(ka.offsets, ka.segments, o);
  }
  j["depth_mse_initial"] = ka.depth_initial.mse;
  j["depth_mse"] = ka.depth_light.mse;
  j["depth_mse_offsets"] = ka.depth_offsets.mse;
  j["depth_mse_harmonic_initial"] = ka.depth_initial.mse_harmonic;
  j["depth_mse_harmonic"] = ka.depth_light.mse_harmonic;
  j["depth_mse_harmonic_offsets"] = ka.depth_offsets.mse_harmonic;
  AddMatcherJson(ka, o, &j);
  AddObjectiveJson(ka, o, &j);
  j["feature_fraction"] = {{"initial", ka.depth_initial.feature_fraction},
                           {"light", ka.depth_light.feature_fraction},
                           {"offsets", ka.depth_offsets.feature_fraction}};
  j["lines"] = {
      {"ridge_segments", ka.ridges.segments.size()},
      {"ridge_segments_uniform_threshold", ka.ridge_segments_uniform},
      {"ridge_segments_added_by_depth", static_cast<long long>(ka.ridges.segments.size()) -
                                            static_cast<long long>(ka.ridge_segments_uniform)},
      {"contour_segments", ka.contours.contours.size()},
      {"border_segments", ka.contours.borders.size()},
      {"strokes", ka.strokes.strokes.size()},
      {"strokes_removed", ka.strokes.removed},
      {"feature_size", ka.feature_size},
      {"vertices_threshold_lowered", ka.ridge_threshold.vertices_lowered}};
  j["segmentation"] = {{"segments", ka.segments.count()},
                       {"depth_threshold", ka.segments.depth_threshold}};
  return j;
}

nlohmann::json InputReportJson(const MeshAnalysis& a, const AnalysisOptions& o,
                               const std::string& path, const std::string& output, double encode_s,
                               double total_s, bool trace) {
  nlohmann::json in;
  in["path"] = path;
  in["output"] = output;
  const MeshStats& s = a.loaded.input_stats;
  in["mesh"] = {{"vertices", s.vertices},
                {"triangles", s.triangles},
                {"components", s.components},
                {"boundary_loops", s.boundary_loops},
                {"nonmanifold_edges", s.nonmanifold_edges},
                {"repaired", a.loaded.repair.repairs},
                {"processed_vertices", a.mesh.vertex_count()},
                {"processed_triangles", a.mesh.triangle_count()}};
  const StageTimings& t = a.timings;
  in["timings_s"] = {{"load", t.load},
                     {"curvature", t.curvature},
                     {"keyframes", t.gbuffer + t.segments + t.light + t.light_depth + t.offsets +
                                       t.depth + t.lines + t.matcher_lines},
                     {"gbuffer", t.gbuffer},
                     {"segments", t.segments},
                     {"light", t.light},
                     {"light_depth", t.light_depth},
                     {"offsets", t.offsets},
                     {"depth", t.depth},
                     {"matcher", t.matcher},
                     {"matcher_lines", t.matcher_lines},
                     {"lines", t.lines},
                     {"encode", encode_s},
                     {"total", total_s}};
  nlohmann::json kfs = nlohmann::json::array();
  for (const KeyframeAnalysis& ka : a.keyframes) kfs.push_back(KeyframeReportJson(ka, o, trace));
  in["keyframes"] = std::move(kfs);
  return in;
}

}  // namespace st
