#pragma once
// The depth-objective light solver (issue 13, issue 18; `--objective depth|both`). The thesis
// optimizes a proxy, each segment's bright fraction (§4.1), and proposes the perceived-depth
// error of §4.4 only as a metric. This solver starts from the ratio solver's solution (a
// LightSolution, read only) and returns its OWN record, DepthLightSolution: the chosen light
// with its per-segment ratios in the light stage's format, the candidates it compared, its
// evaluations and objective values. Nothing is patched into the ratio solver's record; later
// stages read the final light from KeyframeAnalysis::final_light(). It minimizes the harmonic
// perceived-depth error (docs/depth.md) of the center-eye toon render:
//
//   depth:  J(x) = E_h(x) / E_h(x_ratio) + λ·|d(x) − d₀|²
//   both:   J(x) = (1 − w)·C_r(x) + w·E_h(x) / E_h(x_ratio) + λ·|d(x) − d₀|²
//
// E_h = normalized harmonic MSE of the center-eye toon image of light x (with the offsets ×
// the stored aggressiveness when offsets are enabled, Eq. 4.3); dividing by its value at the
// ratio solution makes the depth term 1 there, whatever the mesh. C_r = the ratio objective
// as one number in [0, ~1.6]: the (weighted) share of segments outside the ratio range plus
// their (weighted) mean distance from it — the two leading keys of the ratio solvers' score
// (lib/light solve_context.h). d(x) = the light's direction from the scene center, d₀ = the
// artist's start direction (views file `light`): the artist-direction prior of the ceres
// solver (§4.1.2 asks to keep the artist's shading direction), in the same normalized units:
// λ = 0.1 means a 60° turn (|d − d₀|² = 1) must buy 10% less error. Hard constraints as the
// ratio solvers': the direction stays within `cone_deg` of d₀ (or within the ratio solution's
// angle when that is larger), the distance at least `min_distance` scene radii.
//
// Search: derivative-free compass (pattern) search over (direction, log distance) — the toon
// image, hence E_h, is piecewise constant in the light, so gradients are useless; the poll
// turns the direction by ±θ along two tangent axes (camera up projected, and its cross
// product) and scales the distance by f^±1, moves to the best improving poll point, and
// halves θ (f → √f) when none improves. Evaluations run at a reduced resolution: the keyframe's
// own toon evaluator subsampled by an integer stride (ToonEvaluator::Subsampled, longest side
// about `size`; no second G-buffer render), with the offsets of the ratio solution held fixed
// (recomputing offsets costs a sparse solve on the mesh per evaluation); each harmonic solve is
// warm-started from the current point's perceived depth.
//
// Safety: at full resolution the initial light, the ratio solution and the refined light are
// measured on the keyframe's evaluator (each with offsets computed for it when offsets are
// enabled) and the one with the smallest J is returned, so the result is never worse than the
// initial or the ratio light on the objective. These full-resolution measurements ARE the
// depth stage's numbers for the chosen light (the pipeline hands them forward, never
// re-measures). Deterministic: fixed poll order, strict improvement, every stage called is
// thread-count invariant.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "light/light_problem.h"
#include "light/optimize_light.h"
#include "mesh/mesh.h"
#include "segment/segmentation.h"
#include "shading/compute_offsets.h"
#include "toon/toon_evaluator.h"
#include "view/camera.h"

namespace st {

enum class LightObjective { kRatio, kDepth, kBoth };

// "ratio" | "depth" | "both"; false for anything else.
bool ParseLightObjective(const std::string& text, LightObjective* out);
const char* LightObjectiveName(LightObjective o);

struct DepthObjectiveOptions {
  LightObjective objective = LightObjective::kRatio;
  double weight = 0.5;          // both: w, the depth term's share, in [0, 1]
  int size = 256;               // reduced resolution: about the longest side of the search image
  int max_evaluations = 40;     // reduced-resolution evaluations (start candidates included)
  double step_deg = 16;         // first poll angle θ
  double min_step_deg = 1;      // stop when θ falls below
  double distance_step = 1.25;  // first distance factor f
  double cone_deg = 75;         // max angle between the light direction and d₀
  double prior_weight = 0.1;    // λ (units above)
  double min_distance = 1.0;    // scene radii from the center
  // Start the search from the initial light instead of the ratio solution when it scores
  // better at the reduced resolution (both are start candidates).
  bool start_from_better = true;
};

std::string ValidateDepthObjectiveOptions(const DepthObjectiveOptions& o);

// One light measured at full resolution in the final check.
struct DepthCandidate {
  std::string name;  // "initial" | "ratio" | "refined"
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  DepthMetrics plain;          // without offsets
  DepthMetrics offsets;        // with offsets computed for this light (= plain when disabled)
  double ratio_cost = 0;       // C_r
  double prior = 0;            // λ·|d − d₀|²
  double objective = 0;        // J
  OffsetResult offset_result;  // empty when offsets are disabled
};

// The depth solver's record.
struct DepthLightSolution {
  LightObjective objective = LightObjective::kDepth;
  // The chosen light in the light stage's format: solver = the ratio solver's name (the start
  // of the search), light_initial, light (chosen), light_last (the search's last point),
  // iterations (accepted search moves), evaluations (reduced-resolution evaluations),
  // per-segment ratio_initial / ratio at the chosen light, in_range*, and the trace of the
  // search (start, then every accepted point; hard ratios per segment, full resolution).
  LightSolution solution;
  int chosen = 0;                          // index into candidates
  std::vector<DepthCandidate> candidates;  // initial, ratio[, refined]
  int evaluations = 0;                     // reduced-resolution evaluations
  int harmonic_iterations = 0;             // PCG iterations summed over them
  int reduced_width = 0, reduced_height = 0;
  double objective_reduced_start = 0;  // J at the search's start, reduced resolution
  double objective_reduced_end = 0;    // J at its end
  std::string search_start;            // "ratio" | "initial"
  double seconds_search = 0, seconds_check = 0;
  // The chosen candidate's final image (its light with its offsets) nearest-feature field:
  // handed forward to the lines stage's depth-adaptive threshold, never re-measured.
  DepthErrorField field;
  const Eigen::Vector3d& light() const { return solution.light; }
  const DepthCandidate& best() const { return candidates[chosen]; }
};

struct DepthLightProblem {
  const Mesh* mesh = nullptr;
  std::span<const Eigen::Vector3d> normals;     // per vertex (ComputeOffsets)
  const GBuffer* gbuffer = nullptr;             // full resolution (ComputeOffsets)
  const Segmentation* segments = nullptr;       // of gbuffer
  const LightProblem* light_problem = nullptr;  // on the keyframe's evaluator (C_r, metrics)
  EyeView center;                               // the eye the G-buffer was rendered from
  Eigen::Vector3d camera_up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d scene_center = Eigen::Vector3d::Zero();
  double scene_radius = 1.0;
  SegmentWeight weight = SegmentWeight::kConstant;  // of C_r, as the ratio solvers'
  bool offsets = true;  // compute offsets (options below), applied × toon().aggressiveness
  OffsetOptions offset;
};

// `ratio`: the ratio solver's solution of this keyframe (light_initial = the artist's start).
// `ratio_offsets`: offsets already computed at ratio.light (moved in; empty: computed here).
// Precondition: ValidateDepthObjectiveOptions(o) is empty and o.objective != kRatio.
DepthLightSolution OptimizeLightForDepth(const DepthLightProblem& problem,
                                         const LightSolution& ratio, OffsetResult ratio_offsets,
                                         const DepthObjectiveOptions& o);

// C_r of a light: segments-out-of-range share + mean distance from [lo, hi] (weighted as
// `weight`; empty segments ignored).
double RatioCost(const LightProblem& problem, SegmentWeight weight, const Eigen::Vector3d& light);

}  // namespace st
