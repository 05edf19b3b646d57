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
// about `size`; no second G-buffer render), with the offsets of the search's START held fixed
// (recomputing offsets costs a sparse solve on the mesh per evaluation); each harmonic solve is
// warm-started from the current point's perceived depth. The start is the ratio solution or
// the initial light (`start_from_better`), whichever has the lower J at the reduced size, each
// judged with its OWN offsets (both solved by the setup; the check measures each with its own):
// until session 10 both were judged with the ratio solution's offsets, which misplace the
// initial light's tones, so the search refined around the ratio light where the initial light
// with its own offsets was better (issue 23, session 11; docs/depth.md "The search's start
// with its own offsets").
//
// Full-resolution check: the initial light, the ratio solution, the refined light and the
// other solvers' lights (other_solvers: the thesis walk's) measured on the keyframe's
// evaluator (each with its own offsets when enabled), ranked by J: the depth stage's numbers
// for the chosen light (the pipeline hands them forward, never re-measures). The measurement
// without offsets is made only where it is read: the initial light's (in the check) and the
// chosen light's (after the choice).
//
// Acceptance (issue 23; `depth` only, docs/depth.md "Acceptance rule"): the START is the
// initial light with its own offsets (at the stored aggressiveness). Walking the candidates by
// increasing J, the first one that is no worse than the start on ALL three depth models (the
// harmonic, the nearest-feature and the stereo-matcher models) is chosen; the start itself
// always passes, so the result falls back to it. "No worse" means
// not worse by more than the measurement's noise — a tolerance in the CANDIDATE's favour —
// and each model's verdict is pooled over several pixel grids, because a single grid's
// verdict on two close shadings is mostly noise: moving the pixel grid by one full-resolution
// pixel changes the log ratio log(c / s) by σ ≈ 4–15 % (median 6 %) for the matcher and
// 2–24 % (median 6 %) for the harmonic model (8 shared meshes, 1024², 2 candidates, 9 grids;
// docs/depth.md "Noise of a verdict"):
//   matcher:   mean over G = 1 + check_stride² grids of log(RMSE(c) / RMSE(s)) <=
//              log(1 + matcher_tolerance); the grids are the eyes at full resolution and their
//              check_stride² polyphase components (every pixel once more at 1/stride
//              resolution, MatchToonStereoGrids). 0.03 ≈ one standard error of that 5-grid
//              mean (6 % / √5).
//   harmonic:  mean over G = 1 + check_stride² grids — the center evaluator at full
//              resolution and its check_stride² polyphase components (ToonEvaluator::Subsampled
//              with a phase: every pixel once more at 1/stride resolution, as the matcher's
//              grids; session 7, was the one phase (s/2, s/2)) — of log(E_h(c) / E_h(s)) <=
//              log(1 + harmonic_tolerance); 0.03 ≈ one standard error of the 5-grid mean
//              (6 % / √5 = 2.7 %).
//   matcher with lines: the matcher test again on the same grids with each shading's own
//              drawn lines (the start's lines for the start, the candidate's for the candidate:
//              what each one's bake would show; DepthLightProblem::eye_lines), <= log(1 +
//              matcher_lines_tolerance), 0.03 as without lines (the same grids). Lines add
//              features everywhere, so a shading's gain without lines can vanish with them
//              (session 6: the default bake's median gain over front light −35 % → −4 %).
//   nearest:   the thesis' nearest-feature MSE (§4.4), pooled as the harmonic model on the same
//              grids (the same solves return it), <= log(1 + nearest_tolerance); its grid
//              noise is the harmonic model's size (GL at 5 sizes: median σ 6 %), 0.03 alike.
//              The issue asks "never worse than the start on any of the three models".
// Both with their own offsets.
// The start without offsets (issue 23, session 8; docs/depth.md "No offsets as a choice"): with
// offsets enabled, the initial light at aggressiveness 0 ("initial_a0", its offsets kept in the
// record but shown at 0) is measured as a candidate too, and the start with offsets is first
// tested against it on the stereo matcher, without and with lines. First at full resolution:
// where the offsets cost the matcher at most its sub-pixel step (`offsets_floor_px`, 1/16 px
// RMS; session 9), without and with lines, they pass — a relative test on RMS values near the
// step compares quantization patterns, and the half-size grids show 2-px lines 1 px wide, so
// the grids decide only beyond it (fandisk: lines 0.027 px without offsets, 0.036 with: a
// "+33 %" that is 0.009 px). Otherwise on the pooled grids (the same pooled verdicts,
// but the offsets fail only when worse than the tolerance by more than two standard errors of
// the pooled mean, from the grids' own spread — the burden of proof is on dropping them,
// which gives up the in-range share: a 1-standard-error test would drop good offsets on noise
// about one keyframe in six per model; two ≈ 1 in 40;
// the harmonic and nearest changes are measured and reported, not tested: the offsets exist for
// the in-range share, the thesis' constraint, which no offsets gives up, and the matcher is the
// independent model the per-mesh target "worse than front light on none" is stated
// on). When the offsets pass, the start is the initial light with offsets, as before;
// otherwise (fandisk's lined matcher) the start is "initial_a0", and every light is also
// tried without its offsets ("ratio_a0", "refined_a0") and at half strength ("initial_a0.25",
// ...; DepthObjectiveOptions::plain_start_factors), all ranked by J and tested on every model
// against that start. So a bake never keeps offsets that make the matcher worse than the
// same light without them, and can keep a light while dropping its offsets. The matcher RMSE counts
// a missing estimate as 1 px (stereo_matcher.h): at 1024² the full-range cost made the verdict one
// on coverage. The matcher needs the keyframe's eyes (DepthLightProblem::eyes, rendered by the view
// stage: this solver renders nothing); without them only the harmonic test is applied (the record
// says so). Cost: the harmonic values at full size are the check's own; the coarse harmonic
// and the matcher (G pairs per shading) run for the start and the candidates tested (start +
// chosen in the common case); a start chosen with no candidate tested against it (11 of the 16
// default bakes of the shared meshes at 512² and 1024²) is matched at full resolution only,
// for the report (DepthCandidate::matched_grids).
// verify's bound (issue 23, session 10): `verify` gates a bake on its center-eye harmonic MSE
// against the initial light without offsets ("front"), one render at the bake's size. The rule
// above compares candidates with the start, which carries offsets, so nothing tied the choice
// to that bound (Spot at 192²: its start, chosen, was within it by luck). Every candidate, the
// start included, is therefore also kept only when its E_h without lines at full size is at
// most front's × (1 + front_harmonic_tolerance) — both numbers are the check's own, so the test
// costs no solve without line features. A start with offsets that fails it is replaced by the
// initial light without offsets, and every light is then tried without and with half its
// offsets, as when the offsets lost on the matcher. `verify` gates the same center eye; the
// left and right eyes' harmonic values are reported there, not gated (docs/rendering.md).
// The front light bounds the choice (issue 23's targets are stated against it; session 10,
// docs/depth.md "The front light as a bound"): verify's bound is its harmonic part. With
// offsets and the matcher, the initial light without offsets ("initial_a0": the thesis' front
// light, the report's `*_initial` shading) is also matched at full resolution, and a shading is
// kept only when, at full resolution, it keeps at least the front light's in-range share (the
// issue's "in-range share unchanged or better"), passes verify's bound (E_h) and is no worse
// than the front light on the stereo matcher without lines (by at most
// `front_matcher_tolerance`, 2 %: the "worse by > 2 % on none"; an RMSE within the
// matcher's sub-pixel step, `offsets_floor_px`, is at its resolution and passes) and with each
// one's own lines (the same, or a loss of at most that step: lines make both errors small and
// a relative test on them compares quantization patterns; fandisk at 512², default view 0.027
// px front and 0.033 with offsets, oracle view 0.181 and 0.201 — 0.730 and 0.206 px without
// lines). The pooled verdicts above compare a candidate
// with the start on five grids, four of them at half size; they can pass offsets that the full-size
// images, the ones a viewer sees, show worse than no offsets (a bumped torus of held-out
// meshes: matcher 0.498 → 0.679 px at 512², pooled change +10 % within its two standard
// errors). The start is tested first (E_h, then in-range share and matcher): when its offsets
// fail the bound, the start is the front light itself, and every light is also tried without its
// offsets and at half strength (as for "The start without offsets"). A candidate that passes
// the pooled tests but not the bound is rejected ("rejected: worse than front light"). The
// front light passes trivially, so a bake is never worse than the front light on these
// models at full resolution. The nearest-feature model is not bounded (it disagrees with the
// two others on its own: docs/depth.md). The front light's full-resolution matches are the
// depth stage's `depth_matcher*_initial` (handed forward, not matched again).
// Ties on J (issue 23, session 12; `matcher_ties`, docs/depth.md "Session 12: ties on J"): J
// is the harmonic model's, and two J within the harmonic verdict's tolerance (3 %) are within
// that model's grid noise, so J alone does not rank them. With the matcher, the candidates
// ranked after the first one that passes whose J is within harmonic_tolerance of its J are
// matched at full resolution (the image a viewer sees; with and without lines), and those
// whose RMSE there is lower than the chosen one's are tested (the same tests and the same
// front bound; the others are "not tested: tie on J, higher matcher at full resolution", so
// the pooled grids are matched only for a tie that can change the choice), in J's order. One
// that passes replaces the chosen one when its pooled matcher change against the start (its
// five grids, the verdict's own measure; the start's change is 0) is lower by more than the
// matcher verdict's tolerance, (1 + change)·(1 + matcher_tolerance) < 1 + the chosen one's —
// within it the two are tied on the matcher too, and J's order stands: "accepted: tie on J,
// lower matcher" (chosen), the others "accepted: tie on J, higher matcher". No constant is
// added (the two ties are the verdicts' tolerances).
// The full-resolution matcher (issue 23, session 14; `full_matcher_tolerance`, docs/depth.md
// "Session 14: the full-resolution matcher"): the pooled verdicts ask whether a candidate is
// measurably worse than the start over five grids, four of them at half size; the bake shows,
// and the report's `depth_matcher_offsets` scores, the full-resolution images alone, where a
// pooled pass can still be a loss (held-out at 512², against the start: homer† k1's refined
// light pooled +1.1 %, full resolution +3.1 %; steins-asteroid† k0's pooled −3.9 %, full
// resolution +3.7 %; session 13's follow-the-targets candidate on WusonOBJ† k1 pooled +0.3 %,
// full resolution +11.7 %). So a candidate other than the start is accepted only
// when, besides the pooled tests, its full-resolution RMSE without lines is at most the start's ×
// (1 + full_matcher_tolerance) (or within the matcher's sub-pixel step, offsets_floor_px):
// "rejected: matcher at full resolution". The tolerance is the issue's own "worse by > 2 %" (the
// front light's bound's): a single grid moves by ≈ 6–8 % between pixel phases ("Noise of a
// verdict"), and a strict test (0) traded fandisk's oracle view's harmonic gain at 1024² (−60 %
// → −5 % against front) and its in-range share (0.96 → 0.74 gained) for 0.003 px. Where a
// shading replaces an accepted light rather than the start, the same comparison is made against
// that light: an aggressiveness variant ("rejected: matcher at full resolution against its
// light"), and a tie on J, which now also wins when its full-resolution RMSE is lower than the
// chosen one's by more than the tolerance (besides the pooled test above). The full-resolution
// scores are the first of the grids Passes matches anyway: no match is added, only a candidate
// rejected here lets the walk test the next one.
// `both` keeps the plain argmin of J (its purpose is the ratio/depth trade-off).
//
// Aggressiveness per keyframe (`depth` with offsets): the offsets are solved for a₀ (the toon
// params' aggressiveness: a₀·O reaches each segment's target); the runtime shows a·O with the
// keyframe's baked a. After the light is accepted, its offsets are tried at a = a₀·f for f in
// `aggressiveness_factors` (default 0.8, 0.9, 1.1, 1.25: the offsets' refinement tunes each
// segment's target at exactly a₀ with an inset of 15 % of the range's width, so only factors
// near 1 can keep every segment in range; 0.5, 1.5 and 2 lost 30–90 % of the segments on
// spot, fandisk and knot1, docs/depth.md). A factor must keep the in-range share
// at full size (no segment lost), lower E_h on the search's reduced evaluator; the best such
// one is measured at full size and chosen when its J is lower and it passes the acceptance
// rule against the same start. One full-size check at most; the screen is ~1/16 of one.
// Deterministic: fixed poll order, strict improvement, every stage called is thread-count
// invariant.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "depth/stereo_matcher.h"
#include "light/light_problem.h"
#include "light/match_toon_stereo.h"
#include "light/optimize_light.h"
#include "lines/draw_lines.h"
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
  // better at the reduced resolution (both are start candidates, each with its own offsets;
  // the search then holds the start's).
  bool start_from_better = true;
  // Further candidates of the full-resolution check (issue 23, session 10; docs/depth.md
  // "Other solvers' lights as candidates"): each of these ratio solvers is run on the
  // keyframe's light problem from the same start (OptimizeLight, its default options with the
  // problem's weight and scene frame: the light a `--objective ratio --solver <name>` bake
  // has), its light measured with its own offsets, ranked by J and tested by the acceptance
  // rule like the others (candidate "<name>"). Skipped when it is the ratio solution's solver
  // or its light is the initial, the ratio or another one's. The thesis walk (§5.0.2) ends
  // far from the ceres solution on several shared meshes, where its light with offsets beat
  // every other candidate on both depth models.
  std::vector<LightSolver> other_solvers = {LightSolver::kThesis};
  // The acceptance rule (above; `depth` only).
  double harmonic_tolerance = 0.03;  // the pooled harmonic verdict's noise tolerance, [0, 1)
  double nearest_tolerance = 0.03;   // the pooled nearest-feature verdict's, [0, 1)
  double matcher_tolerance = 0.03;   // the pooled matcher verdict's noise tolerance, [0, 1)
  // The pooled verdict of the matcher with each shading's own drawn lines (issue 23; needs
  // DepthLightProblem::eye_lines), [0, 1).
  double matcher_lines_tolerance = 0.03;
  // Count DepthLightProblem::line_features as features in J and the acceptance's harmonic and
  // nearest tests (which then run without lines too; `--objective-line-features`). Off by
  // default: it changes J and the choices on the shared meshes, and the study with it on
  // (docs/depth.md "Lines in the objective") decides. (Its session-7 fault, a lined E_h above
  // the plain one on fandisk, was the lines painted over background pixels: fixed in session 8.)
  bool line_features = false;
  int check_stride = 2;  // the coarse grids: resolution / stride (1: full resolution only)
  // Ties on J broken by the stereo matcher (header "Ties on J"; needs the eyes): the
  // candidates whose J is within harmonic_tolerance of the first passing one's are tested too,
  // and one with a pooled matcher change lower by more than matcher_tolerance wins; false: the
  // first passing one (session 11's rule).
  bool matcher_ties = true;
  // The full-resolution matcher before a candidate other than the start is accepted (issue 23,
  // session 14; header "The full-resolution matcher"): its RMSE without lines at the bake's size
  // must be at most the start's × (1 + this) (or within the matcher's sub-pixel step,
  // offsets_floor_px), besides the pooled verdicts; an aggressiveness variant the same against
  // the light it would replace; a tie on J lower by more than this at full resolution wins the
  // tie. 0.02: the "worse by > 2 %"; infinity: off (session 13's rule). > -1.
  double full_matcher_tolerance = 0.02;
  // Per-keyframe aggressiveness (`depth` with offsets; docs/depth.md "Aggressiveness per
  // keyframe"): the chosen light's offsets are also tried at a₀·f (clipped to [0, 1]), a₀ =
  // the toon params' aggressiveness the offsets were solved for; empty: a₀ only.
  std::vector<double> aggressiveness_factors = {0.8, 0.9, 1.1, 1.25};
  // When the start is the initial light without offsets (header "The start without offsets"):
  // every light is also tried with its offsets at a₀·f for each f (0: without them; 0.5: half
  // strength, between the offsets that made the matcher worse and none), each a candidate
  // "<light>_a<value>" ranked by J and tested against that start.
  std::vector<double> plain_start_factors = {0.0, 0.5};
  // Test the initial light's offsets against none and start without them where they lost
  // (above); false: the start is always the initial light with its offsets (session 7's rule).
  // Off by default (docs/depth.md "No offsets as a choice", "Why it is off"): on the shared
  // meshes it fires on fandisk alone, where it trades a with-lines gain below the matcher's
  // 1/16-px step (0.033 -> 0.027 px) for the matcher without lines (0.033 -> 0.777 px at 512²),
  // the in-range share (1.00 -> 0.00) and the 512² oracle-view matcher median (-24 % -> -19 %).
  bool offsets_against_none = false;
  // The start's offsets against none: a matcher loss at full resolution of at most this many
  // pixels RMS, without and with lines, is no loss (header "The start without offsets"): the
  // matcher's sub-pixel step (OpenCV SGBM: 1/16 px), below which a relative test on two RMS
  // values compares quantization patterns (fandisk: 0.027 vs 0.033 px). 0: no floor.
  double offsets_floor_px = 1.0 / 16;
  // verify's bound (issue 23, session 10; header "verify's bound", docs/depth.md): a candidate,
  // the start included, is kept only when its center-eye E_h without lines at full size is at
  // most the initial light's without offsets × (1 + this); a start with offsets that fails is
  // replaced by the initial light without them (header "The start without offsets"). `verify`
  // gates the bake on the same comparison (lib/render verify_baked.h, --mse-tolerance 0.05 on
  // GL renders of the center eye); half its tolerance leaves a margin for the renderer against
  // the toon evaluator. > -1; infinity: off.
  double front_harmonic_tolerance = 0.025;
  // The front light as a bound on the choice (header "The front light bounds the choice":
  // verify's bound above, the in-range share and the matcher); false: neither, session 9's
  // rule (`--objective-front-bound off`).
  bool front_bound = true;
  // Its matcher tolerance at full resolution, without and with lines (the 2 %), [0, 1).
  double front_matcher_tolerance = 0.02;
};

std::string ValidateDepthObjectiveOptions(const DepthObjectiveOptions& o);

// One light measured at full resolution in the final check.
struct DepthCandidate {
  std::string name;  // "initial" | "ratio" | "refined" | an other solver's ("thesis") | variants
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  // Without offsets: measured for the initial light (the depth stage's `*_initial` numbers)
  // and the chosen candidate (its `depth_mse*` without offsets), not for the others, whose
  // plain numbers nothing reads (J, the acceptance and the report's choice use `offsets`).
  DepthMetrics plain;
  bool plain_measured = false;
  // With offsets computed for this light (= plain when disabled), and with the problem's line
  // features counted (DepthLightProblem::line_features): J and the acceptance read this.
  DepthMetrics offsets;
  // The same without lines (the depth stage's `depth_mse*_offsets`, whose meaning is "without
  // lines", and the acceptance's tests without lines): measured for the chosen candidate and
  // the ones the acceptance tested, = offsets when the problem has no lines.
  DepthMetrics offsets_unlined;
  bool offsets_unlined_measured = false;
  double harmonic_coarse_unlined = -1, nearest_coarse_unlined = -1;  // (-1: not measured)
  std::vector<double> harmonic_grids_unlined, nearest_grids_unlined;
  double ratio_cost = 0;       // C_r
  double prior = 0;            // λ·|d − d₀|²
  double objective = 0;        // J
  OffsetResult offset_result;  // empty when offsets are disabled
  double aggressiveness = 0;   // the strength `offsets` was measured at (0 without offsets)
  // Acceptance (above): the stereo matcher on the eyes with this candidate's offsets
  // (measured only for the start and the candidates tested): at full resolution, pooled over
  // the polyphase grids at resolution / check_stride (PoolStereoScores), and per grid (full
  // first).
  // `matched`: the full-resolution score (and with lines, `matched_lines`) is there;
  // `matched_grids`: the polyphase grids too (the start's offsets against none measure the
  // full resolution first and the grids only when needed; until then matcher_coarse = matcher
  // and matcher_grids holds the full score alone).
  bool matched = false, matched_grids = false;
  StereoMatchScore matcher, matcher_coarse;
  std::vector<StereoMatchScore> matcher_grids;
  // The same matcher with this candidate's own drawn lines (DepthLightProblem::eye_lines):
  // full resolution, pooled polyphase grids, per grid (full first); line pixels per eye.
  bool matched_lines = false;
  StereoMatchScore matcher_lines, matcher_lines_coarse;
  std::vector<StereoMatchScore> matcher_lines_grids;
  std::size_t line_pixels[2] = {0, 0};
  // The drawn lines it was matched with (both eyes): the lines matcher of the bake's report
  // reuses `matcher_lines` when its own lines of the same shading are these.
  EyeLineMasks eye_lines;
  // E_h with offsets at resolution / check_stride, pooled over the check_stride² polyphase
  // grids (exp mean log; -1: not measured), the nearest-feature MSE there (thesis §4.4), and
  // both per grid (full resolution first, then the phases in row-major order).
  double harmonic_coarse = -1;
  double nearest_coarse = -1;
  std::vector<double> harmonic_grids, nearest_grids;
  // The pooled verdicts against the start: exp(mean log ratio) − 1 (0 for the start; NaN: not
  // tested).
  double harmonic_change = std::numeric_limits<double>::quiet_NaN();
  double nearest_change = std::numeric_limits<double>::quiet_NaN();
  double matcher_change = std::numeric_limits<double>::quiet_NaN();
  double matcher_lines_change = std::numeric_limits<double>::quiet_NaN();
  // The full-resolution matcher against the start (header "The full-resolution matcher"):
  // RMSE(c) / RMSE(s) − 1 without lines at the bake's size (0 for the start; NaN: not tested).
  double matcher_full_change = std::numeric_limits<double>::quiet_NaN();
  // verify's bound: E_h without lines at full size over the initial light's without offsets,
  // − 1 (NaN: not tested).
  double front_harmonic_change = std::numeric_limits<double>::quiet_NaN();
  // With line features counted: the harmonic and nearest verdicts above are the lined ones;
  // these are the same without lines (NaN: not tested, or no line features).
  double harmonic_unlined_change = std::numeric_limits<double>::quiet_NaN();
  double nearest_unlined_change = std::numeric_limits<double>::quiet_NaN();
  // "start" | "accepted" | "rejected: harmonic" | "rejected: nearest" | "rejected: matcher" |
  // "rejected: matcher with lines" | "rejected: matcher at full resolution" |
  // "rejected: matcher at full resolution against its light" (an aggressiveness variant) |
  // "rejected: harmonic without lines" |
  // "rejected: nearest without lines" | "rejected: harmonic against front" (verify's bound) |
  // "rejected: objective"
  // (an aggressiveness variant with no lower J) | "accepted: tie on J, lower matcher" (chosen)
  // and "accepted: tie on J, higher matcher" (header "Ties on J") | "not tested: tie on J,
  // higher matcher at full resolution" | "not tested" (ranked after the chosen one, beyond a
  // tie) |
  // "argmin" (no acceptance rule: `both`) | "reference: without offsets" (initial_a0 when the
  // offsets passed against it and the start is the initial light with offsets).
  std::string verdict = "not tested";
};

// One aggressiveness tried for the chosen light (docs/depth.md "Aggressiveness per keyframe").
struct AggressivenessTrial {
  double aggressiveness = 0;
  double in_range = 0;          // share of segments in range at full size with the offsets × a
  double harmonic_reduced = -1;  // E_h on the search's reduced evaluator (-1: screened out)
  double harmonic = -1;          // E_h at full size (-1: not measured: not the best screened)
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
  // initial, ratio[, refined][, other solvers' lights ("thesis")][, initial_a0[, ratio_a0[,
  // refined_a0[, thesis_a0]]]][, aggressiveness variant]
  std::vector<DepthCandidate> candidates;
  // The acceptance's start: candidates[0] (initial, with offsets) or, when those offsets lost
  // against no offsets, start_plain.
  int start = 0;
  // The initial light without offsets ("initial_a0", -1: not measured: no acceptance or no
  // offsets), and the verdict of the initial light's offsets against it (header; its pooled
  // changes: exp mean log(with / without) − 1, NaN: not tested).
  int start_plain = -1;
  std::string offsets_verdict;  // "accepted" | "rejected: <model>" | "" (not tested)
  // The start's test against the front light at full resolution (header "The front light
  // bounds the choice"): "" (not tested), "accepted" or "rejected: <model>".
  std::string front_verdict;
  double offsets_harmonic_change = std::numeric_limits<double>::quiet_NaN();
  double offsets_nearest_change = std::numeric_limits<double>::quiet_NaN();
  double offsets_matcher_change = std::numeric_limits<double>::quiet_NaN();
  double offsets_matcher_lines_change = std::numeric_limits<double>::quiet_NaN();
  // Their full-resolution matcher loss in px RMS (with − without; NaN: not measured), without
  // and with lines, against DepthObjectiveOptions::offsets_floor_px.
  double offsets_matcher_loss_px = std::numeric_limits<double>::quiet_NaN();
  double offsets_matcher_lines_loss_px = std::numeric_limits<double>::quiet_NaN();
  // The chosen aggressiveness (= best().aggressiveness; the keyframe's baked `aggressiveness`)
  // and the factors tried; a variant that was measured at full size is a candidate of its own,
  // named "<light>_a<value>" (e.g. "refined_a0.75"), with the light candidate's offsets.
  double aggressiveness = 0;
  std::vector<AggressivenessTrial> aggressiveness_trials;
  // Per segment: the bright fraction with the chosen light and its offsets × the chosen
  // aggressiveness (what the baked file shows; the bake's `segment_ratio`), and its in-range
  // share. The offsets' own record (OffsetResult) stays at a₀, what they were solved for.
  std::vector<double> ratio_offsets;
  double in_range_offsets = 0;
  bool acceptance = false;                 // the acceptance rule ran (`depth`)
  bool matcher_checked = false;            // ... with the matcher (the problem had eyes)
  bool matcher_lines_checked = false;      // ... and with the lines (eyes and eye_lines)
  bool line_features = false;              // J counted the problem's line features
  int matcher_width = 0, matcher_height = 0;                // full-resolution eyes
  int matcher_coarse_width = 0, matcher_coarse_height = 0;  // one polyphase grid
  double seconds_accept = 0;
  int evaluations = 0;                     // reduced-resolution evaluations
  int harmonic_iterations = 0;             // PCG iterations summed over them
  int reduced_width = 0, reduced_height = 0;
  double objective_reduced_start = 0;  // J at the search's start, reduced resolution
  double objective_reduced_end = 0;    // J at its end
  std::string search_start;            // "ratio" | "initial"
  double seconds_search = 0, seconds_check = 0;
  // The chosen candidate's final image (its light with its offsets) nearest-feature field:
  // handed forward to the lines stage's depth-adaptive threshold, never re-measured. Without
  // its `nearest` map (DepthScratch::field_without_nearest), as every field held here and in
  // `eye_lines`' argument: the threshold reads the error only.
  DepthErrorField field;
  const Eigen::Vector3d& light() const { return solution.light; }
  const DepthCandidate& best() const { return candidates[chosen]; }
};

struct DepthLightProblem {
  const Mesh* mesh = nullptr;                   // the offsets' (ComputeOffsets, OffsetSetup)
  const LightProblem* light_problem = nullptr;  // on the keyframe's evaluator (C_r, metrics)
  EyeView center;                               // the eye the G-buffer was rendered from
  Eigen::Vector3d camera_up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d scene_center = Eigen::Vector3d::Zero();
  double scene_radius = 1.0;
  SegmentWeight weight = SegmentWeight::kConstant;  // of C_r, as the ratio solvers'
  bool offsets = true;  // compute offsets (options below), applied × toon().aggressiveness
  OffsetOptions offset;
  // The mesh's offsets record (PrepareOffsetMesh(*mesh, offset)), shared; null: made here.
  std::shared_ptr<const OffsetMesh> offset_mesh;
  // The keyframe's stereo eyes at the bake's resolution (view stage; match_toon_stereo.h), for
  // the acceptance rule's matcher test; null: harmonic test only.
  const StereoEyes* eyes = nullptr;
  StereoMatcherOptions matcher;
  // The keyframe's drawn lines (issue 23, docs/depth.md "Lines in the objective"). Both come
  // from the lines stage's functions on the view and curvature records (the pipeline provides
  // them before this solver runs), never from a later stage's output:
  // - line_features: the lines every candidate's bake draws whatever its light (contours,
  //   borders and the apparent ridges at the uniform threshold, which the depth-adaptive
  //   threshold only lowers), drawn into the center eye `center` at each evaluator's size
  //   (lines/draw_lines.h, LineStyle) and counted as features by every measurement of J and
  //   of the acceptance's harmonic and nearest tests (DepthScratch::lines); empty: none.
  // - eye_lines: the lines the bake stores for a candidate whose final image (its light with
  //   its offsets, line features counted) has the nearest-feature field `field` (the
  //   depth-adaptive threshold of that field), drawn into both eyes; the acceptance's matcher
  //   test is then made without and with each candidate's own lines; null: without only.
  std::vector<PolylineView> line_features;
  std::function<EyeLineMasks(const DepthErrorField& field)> eye_lines;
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
