// The depth-objective light solver: compass search on the harmonic perceived-depth error
// (issue 13, issue 18; thesis §4.4 for the metric, §4.1.2 for keeping the artist's direction).
// See the header.
#include "light/optimize_light_depth.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "core/parallel.h"
#include "core/reuse_large_heap_blocks.h"

namespace st {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

Eigen::Vector3d Direction(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : Eigen::Vector3d(0, 0, 1);
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
}

// The problem's line features drawn into the center eye at an evaluator's size (header,
// DepthLightProblem::line_features); empty without line features.
std::vector<std::uint8_t> CenterLines(const DepthLightProblem& P, const ToonEvaluator& ev) {
  if (P.line_features.empty()) return {};
  std::vector<std::uint8_t> mask(ev.depth().size(), 0);
  for (const PolylineView& l : P.line_features)
    DrawLines(l, P.center, ev.width(), ev.height(), ev.depth(), LineStyle{}, mask);
  return mask;
}

// A Depth query's scratch with `lines` counted as features.
DepthScratch WithLines(DepthScratch scratch, std::span<const std::uint8_t> lines) {
  scratch.lines = lines;
  return scratch;
}

// What every step of one solve shares: the scene frame, the objective's terms, the held
// offsets of the search, the line features at full size.
struct Setup {
  const DepthLightProblem& P;
  const DepthObjectiveOptions& o;
  const ToonEvaluator& full;
  Eigen::Vector3d c, d0;
  double radius, w, cone, min_dist, aggressiveness;
  bool both;
  OffsetResult ratio_offsets;
  OffsetResult initial_offsets;     // the initial light's (for the check; none without offsets)
  // The other ratio solvers' lights (DepthObjectiveOptions::other_solvers): name, light.
  std::vector<std::pair<std::string, Eigen::Vector3d>> other_lights;
  std::vector<double> held;         // the ratio solution's offsets (or none; the search's
                                    // when it starts there)
  OffsetSetup offsets_setup;        // light-independent, prepared once for every candidate
  std::vector<std::uint8_t> lines;  // CenterLines at full size
  // The initial light's field without offsets and lines (CheckCandidates; the acceptance's
  // start without offsets draws its lines from it).
  DepthErrorField initial_plain_field;
  // The drawn lines (DepthLightProblem::eye_lines) of that field and of the initial light's
  // final image (its offsets), drawn by the check beside the other lights' offsets solves for
  // the acceptance, which draws them first (the front light's bound); empty: not drawn.
  EyeLineMasks initial_plain_lines, initial_lines;

  Setup(const DepthLightProblem& p, const LightSolution& ratio, OffsetResult given,
        const DepthObjectiveOptions& opt)
      : P(p), o(opt), full(p.light_problem->evaluator()) {
    c = P.scene_center;
    radius = P.scene_radius > 0 ? P.scene_radius : 1.0;
    d0 = Direction(ratio.light_initial - c);
    both = o.objective == LightObjective::kBoth;
    w = both ? o.weight : 1.0;
    // The cone: never tighter than where the ratio solution already is.
    cone = std::max(o.cone_deg, AngleDeg(Direction(ratio.light - c), d0) + 1e-9);
    min_dist = o.min_distance * radius;
    aggressiveness = P.offsets ? full.toon().aggressiveness : 0.0;
    ratio_offsets = std::move(given);
    // (The other solvers' lights: CheckCandidates, beside the refined light's offsets.)
    if (P.offsets) {
      offsets_setup = PrepareOffsets(*P.mesh, full, P.center, P.offset, P.offset_mesh);
      SolveOffsets(ratio);
      held = ratio_offsets.offset;
    }
    lines = CenterLines(P, full);
  }
  // Each other ratio solver's light from the same start on the keyframe's light problem (the
  // light a `--solver <name>` bake of this keyframe has), unless it is the ratio solution's
  // solver or its light is the initial or the ratio solution's.
  void SolveOtherLights(const LightSolution& ratio) {
    for (LightSolver solver : o.other_solvers) {
      const std::string name = LightSolverName(solver);
      if (name == ratio.solver) continue;
      LightOptions lo;
      lo.solver = solver;
      lo.weight = P.weight;
      lo.scene_radius = radius;
      lo.scene_center = c;
      lo.start_light = ratio.light_initial;
      const Eigen::Vector3d l = OptimizeLight(*P.light_problem, lo).light;
      bool known = (l - ratio.light).norm() <= 1e-12 * radius ||
                   (l - ratio.light_initial).norm() <= 1e-12 * radius;
      for (const auto& other : other_lights)
        known = known || (l - other.second).norm() <= 1e-12 * radius;
      if (!known) other_lights.emplace_back(name, l);
    }
  }
  // The ratio solution's offsets (unless given) and the initial light's, which the search
  // does not change: two independent solves, one per thread (each serial, so no barrier
  // between threads inside them; results do not depend on the thread count), else in turn.
  void SolveOffsets(const LightSolution& ratio) {
    const bool solve_ratio = ratio_offsets.offset.size() != P.mesh->vertex_count();
    const bool same = ratio.light_initial == ratio.light;
    const int n = (solve_ratio ? 1 : 0) + (same ? 0 : 1);
#pragma omp parallel for schedule(static, 1) num_threads(2) if (n > 1 && ThreadCount() > 1)
    for (int j = 0; j < 2; ++j) {  // the ratio solution's on the main thread
      if (j == 0 && solve_ratio) ratio_offsets = OffsetsAt(ratio.light);
      if (j == 1 && !same) initial_offsets = OffsetsAt(ratio.light_initial);
    }
    if (same) initial_offsets = ratio_offsets;
  }

  OffsetResult OffsetsAt(const Eigen::Vector3d& light) const {
    return ComputeOffsets(offsets_setup, light);
  }
  double Prior(const Eigen::Vector3d& light) const {
    return o.prior_weight * (Direction(light - c) - d0).squaredNorm();
  }
  // J (header), the one formula of the search, the check and the variants: E_h over the
  // ratio solution's E_h at the same resolution (`e_ref`; 1 where that is ~0), plus the ratio
  // term C_r (`both` only) and the prior.
  double Objective(double e, double e_ref, double ratio_cost, double prior) const {
    return w * e / (e_ref > 1e-12 ? e_ref : 1.0) + (both ? (1 - w) * ratio_cost : 0.0) + prior;
  }
  double RatioCostOf(const Eigen::Vector3d& light) const {
    return RatioCost(*P.light_problem, P.weight, light);
  }
  bool Allowed(const Eigen::Vector3d& q) const {
    return (q - c).norm() >= min_dist && AngleDeg(Direction(q - c), d0) <= cone;
  }
};

// The search's result.
struct Search {
  Eigen::Vector3d x;
  std::vector<Eigen::Vector3d> accepted;  // start, then every accepted move
  std::optional<ToonEvaluator> reduced;   // the search's evaluator (the aggressiveness screen)
  std::vector<std::uint8_t> lines;        // CenterLines at its size
};

// Compass search at the reduced resolution, offsets held at its start's own (header "Search").
Search CompassSearch(const Setup& S, const LightSolution& ratio, DepthLightSolution& R) {
  const DepthObjectiveOptions& o = S.o;
  const int side = std::max(S.full.width(), S.full.height());
  const int stride = std::max(1, side / std::max(o.size, 1));
  Search out{ratio.light, {}, S.full.Subsampled(stride), {}};
  const ToonEvaluator& reduced = *out.reduced;
  out.lines = CenterLines(S.P, reduced);
  R.reduced_width = reduced.width();
  R.reduced_height = reduced.height();
  // One harmonic workspace per thread, reused by every evaluation (results do not depend on
  // what it held).
  std::vector<HarmonicWorkspace> workspaces(static_cast<std::size_t>(std::max(1, ThreadCount())));
  // The offsets held by the search: the start's own (header "Search"), the ratio solution's
  // until the start is chosen.
  std::span<const double> held = S.held;
  // E_h of one light, warm-started from and returning its field; counted by the caller.
  auto solve = [&](const Eigen::Vector3d& light, std::vector<float>* field,
                   HarmonicWorkspace& workspace, std::span<const double> offsets) {
    DepthScratch scratch;
    scratch.perceived = field;
    scratch.workspace = &workspace;
    scratch.lines = out.lines;
    return reduced.Depth(light, offsets, S.aggressiveness, scratch);
  };
  auto raw_eval = [&](const Eigen::Vector3d& light, std::vector<float>* field,
                      std::span<const double> offsets) {
    const DepthMetrics m = solve(light, field, workspaces.front(), offsets);
    ++R.evaluations;
    R.harmonic_iterations += m.harmonic_iterations;
    return m.mse_harmonic;
  };
  std::vector<float> current_field;  // harmonic perceived depth at the current point
  const double e_ratio = raw_eval(ratio.light, &current_field, held);
  auto J = [&](const Eigen::Vector3d& light, double e) {
    return S.Objective(e, e_ratio, S.both ? S.RatioCostOf(light) : 0.0, S.Prior(light));
  };
  double jx = J(out.x, e_ratio);
  R.search_start = "ratio";
  const bool initial_ok = (ratio.light_initial - S.c).norm() >= S.min_dist;
  if (o.start_from_better && initial_ok && R.evaluations < o.max_evaluations &&
      (ratio.light_initial - ratio.light).norm() > 1e-9 * S.radius) {
    // The initial light with its own offsets (the setup's; the check measures it with them):
    // judged with the ratio solution's, its J was the ratio light's offsets misplaced.
    const std::span<const double> own =
        S.P.offsets ? std::span<const double>(S.initial_offsets.offset) : held;
    std::vector<float> initial_field = current_field;
    const double ji = J(ratio.light_initial, raw_eval(ratio.light_initial, &initial_field, own));
    if (ji < jx) {
      out.x = ratio.light_initial;
      jx = ji;
      current_field = std::move(initial_field);
      held = own;
      R.search_start = "initial";
    }
  }
  out.accepted.push_back(out.x);
  R.objective_reduced_start = jx;

  double theta = o.step_deg * M_PI / 180.0;
  double f = o.distance_step;
  while (theta >= o.min_step_deg * M_PI / 180.0 && R.evaluations < o.max_evaluations) {
    const Eigen::Vector3d rel = out.x - S.c;
    const double r = rel.norm();
    const Eigen::Vector3d d = Direction(rel);
    Eigen::Vector3d t1 = S.P.camera_up - S.P.camera_up.dot(d) * d;
    if (t1.norm() < 1e-6) t1 = d.unitOrthogonal();
    t1.normalize();
    const Eigen::Vector3d t2 = d.cross(t1);
    // Fixed poll order: up, down, right, left, farther, nearer.
    const Eigen::Vector3d polls[6] = {S.c + r * (std::cos(theta) * d + std::sin(theta) * t1),
                                      S.c + r * (std::cos(theta) * d - std::sin(theta) * t1),
                                      S.c + r * (std::cos(theta) * d + std::sin(theta) * t2),
                                      S.c + r * (std::cos(theta) * d - std::sin(theta) * t2),
                                      S.c + r * f * d,
                                      S.c + (r / f) * d};
    // The poll points evaluated, in poll order, within the evaluation budget; each is
    // warm-started from the current point only, so they are independent: solved in parallel
    // (one serial solve per thread: a reduced image is too small to split), then compared
    // in poll order with strict improvement, as one after the other would.
    std::vector<int> todo;
    for (int k = 0; k < 6 && R.evaluations + static_cast<int>(todo.size()) < o.max_evaluations;
         ++k) {
      if (!S.Allowed(polls[k])) continue;
      if (k >= 4 && f <= 1.0 + 1e-12) continue;
      todo.push_back(k);
    }
    std::vector<std::vector<float>> fields(todo.size(), current_field);
    std::vector<DepthMetrics> metrics(todo.size());
    const int n_todo = static_cast<int>(todo.size());
#pragma omp parallel for schedule(dynamic, 1) if (n_todo > 1)
    for (int j = 0; j < n_todo; ++j)
      metrics[j] = solve(
          polls[todo[j]], &fields[j],
          workspaces[static_cast<std::size_t>(omp_get_thread_num()) % workspaces.size()], held);
    int best = -1;
    double jbest = jx;
    std::vector<float> best_field;
    for (int j = 0; j < n_todo; ++j) {
      ++R.evaluations;
      R.harmonic_iterations += metrics[j].harmonic_iterations;
      const double jq = J(polls[todo[j]], metrics[j].mse_harmonic);
      if (jq < jbest) {
        jbest = jq;
        best = todo[j];
        best_field = std::move(fields[j]);
      }
    }
    if (best >= 0) {
      out.x = polls[best];
      jx = jbest;
      current_field = std::move(best_field);
      out.accepted.push_back(out.x);
    } else {
      theta *= 0.5;
      f = std::sqrt(f);
    }
  }
  R.objective_reduced_end = jx;
  return out;
}

// One candidate's full-resolution numbers (its offsets, when enabled, already in
// cand.offset_result): with offsets (and line features), without offsets for the initial
// light only (the chosen one's follows the choice: MeasurePlain), C_r and the prior. Cold
// harmonic solves (no warm start): a light's full-size numbers are then the same whatever else
// was measured before it, so they equal what a pipeline that never ran this solver reports
// for that light (the PCG result depends on its start within its tolerance).
void MeasureCandidate(const Setup& S, DepthCandidate& cand, HarmonicWorkspace& workspace,
                      DepthErrorField& field, DepthErrorField* plain_field = nullptr) {
  DepthScratch scratch;
  scratch.workspace = &workspace;
  scratch.lines = S.lines;
  scratch.field = &field;
  scratch.field_without_nearest = true;  // (held for the lines: their error only)
  const bool plain_is_offsets = !S.P.offsets && S.lines.empty();
  if (cand.name == "initial" && !plain_is_offsets) {
    DepthScratch plain;
    plain.workspace = &workspace;
    plain.field = plain_field;  // (the acceptance's start without offsets draws its lines)
    plain.field_without_nearest = true;
    cand.plain = S.full.Depth(cand.light, {}, 0.0, plain), cand.plain_measured = true;
  }
  if (S.P.offsets) {
    cand.offsets = S.full.Depth(cand.light, cand.offset_result.offset, S.aggressiveness, scratch);
  } else {
    cand.offsets = S.full.Depth(cand.light, {}, 0.0, scratch);
    if (plain_is_offsets) cand.plain = cand.offsets, cand.plain_measured = true;
  }
  cand.aggressiveness = S.P.offsets ? S.aggressiveness : 0.0;
  cand.ratio_cost = S.RatioCostOf(cand.light);
  cand.prior = S.Prior(cand.light);
}

// J of a candidate measured at full size (its `offsets`, C_r and prior): normalized by the
// ratio solution's full-size E_h (candidates[1], measured by the check).
double Objective(const Setup& S, const DepthLightSolution& R, const DepthCandidate& c) {
  return S.Objective(c.offsets.mse_harmonic, R.candidates[1].offsets.mse_harmonic, c.ratio_cost,
                     c.prior);
}

// Full resolution: initial, ratio[, refined][, the other solvers' lights], each with offsets
// computed for it, and J. Returns each candidate's nearest-feature field (the chosen one's is
// kept for the lines). Fixed roles, as the setup's: one thread walks the other solvers (their
// lights, Setup::SolveOtherLights) and then measures the initial light and the ratio solution,
// the other solves the refined light's offsets and then, once the walk is done, the other
// lights' (on the thread that solved the initial light's in the setup: it reuses that thread's
// freed scratch); then the refined and other lights are measured. Each task is serial, so the
// numbers do not depend on the thread count; the walk rarely keeps the second thread waiting
// (it is about a third of one offsets solve).
std::vector<DepthErrorField> CheckCandidates(Setup& S, const LightSolution& ratio,
                                             const Eigen::Vector3d& x, DepthLightSolution& R) {
  auto differs = [&](const Eigen::Vector3d& l) { return (x - l).norm() > 1e-12 * S.radius; };
  // The refined light is a candidate when the search moved off the ratio and initial lights
  // and onto none of the other solvers' lights (known after the walk; its offsets are solved
  // beside the walk and dropped in that case).
  const bool moved_off_start = differs(ratio.light) && differs(ratio.light_initial);
  const std::size_t first = R.candidates.size();
  R.candidates.resize(first + 2);
  DepthCandidate* cand = &R.candidates[first];
  cand[0].name = "initial", cand[0].light = ratio.light_initial;
  cand[1].name = "ratio", cand[1].light = ratio.light;
  if (S.P.offsets) {
    cand[0].offset_result = std::move(S.initial_offsets);
    cand[1].offset_result = std::move(S.ratio_offsets);
  }
  std::vector<DepthErrorField> fields(2);
  HarmonicWorkspace workspace;
  OffsetResult refined_offsets;
  std::vector<OffsetResult> other_offsets;
  std::atomic<bool> walked{false}, measured{false};
  const bool solve = S.P.offsets && (moved_off_start || !S.o.other_solvers.empty());
  // The lines the acceptance draws first (Setup::initial_plain_lines, initial_lines), drawn by
  // whichever thread is free once the initial light is measured: the acceptance with offsets
  // and the matcher with lines tests the initial light's offsets against its plain shading on
  // the matcher (the front light's bound, or the offsets against none), which draws both.
  const bool draw = S.P.offsets && S.o.objective == LightObjective::kDepth && S.P.eyes &&
                    !S.P.eyes->empty() && static_cast<bool>(S.P.eye_lines) &&
                    (S.o.front_bound || S.o.offsets_against_none);
  std::vector<std::pair<const DepthErrorField*, EyeLineMasks*>> to_draw;
  if (draw && S.lines.empty())  // (with line features its field is measured anew)
    to_draw.emplace_back(&S.initial_plain_field, &S.initial_plain_lines);
  if (draw) to_draw.emplace_back(&fields[0], &S.initial_lines);
  const int n_draw = static_cast<int>(to_draw.size());
#pragma omp parallel num_threads(2) if (solve && ThreadCount() > 1)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    if (t == 0) {
      S.SolveOtherLights(ratio);
      walked.store(true, std::memory_order_release);
      walked.notify_all();
    }
    if (solve && (t == 1 || nt == 1)) {
      if (moved_off_start) refined_offsets = S.OffsetsAt(x);
      walked.wait(false, std::memory_order_acquire);
      other_offsets.resize(S.other_lights.size());
      for (std::size_t j = 0; j < S.other_lights.size(); ++j)
        other_offsets[j] = S.OffsetsAt(S.other_lights[j].second);
    }
    if (t == 0) {
      for (int k = 0; k < 2; ++k)
        MeasureCandidate(S, cand[k], workspace, fields[k],
                         k == 0 ? &S.initial_plain_field : nullptr);
      measured.store(true, std::memory_order_release);
      measured.notify_all();
    }
    measured.wait(false, std::memory_order_acquire);
#pragma omp for schedule(dynamic, 1)
    for (int j = 0; j < n_draw; ++j) *to_draw[j].second = S.P.eye_lines(*to_draw[j].first);
  }
  bool moved = moved_off_start;
  for (const auto& other : S.other_lights) moved = moved && differs(other.second);
  if (moved) {
    DepthCandidate refined;
    refined.name = "refined", refined.light = x;
    refined.offset_result = std::move(refined_offsets);
    R.candidates.push_back(std::move(refined));
  }
  for (std::size_t j = 0; j < S.other_lights.size(); ++j) {
    DepthCandidate other;
    other.name = S.other_lights[j].first;
    other.light = S.other_lights[j].second;
    if (S.P.offsets) other.offset_result = std::move(other_offsets[j]);
    R.candidates.push_back(std::move(other));
  }
  fields.resize(R.candidates.size() - first);
  for (std::size_t k = first + 2; k < R.candidates.size(); ++k)
    MeasureCandidate(S, R.candidates[k], workspace, fields[k - first]);
  for (DepthCandidate& c : R.candidates) c.objective = Objective(S, R, c);
  return fields;
}

// The chosen candidate's numbers without offsets (the depth stage's `depth_mse*`), when the
// check did not measure them (cold solve, like every full-size measurement).
void MeasurePlain(const Setup& S, DepthCandidate& c) {
  if (c.plain_measured) return;
  c.plain = S.full.Depth(c.light, {}, 0.0);
  c.plain_measured = true;
}

// The chosen candidate's numbers with its offsets but without lines (the depth stage's
// `depth_mse*_offsets`), when J counted line features (cold solve).
void MeasureUnlined(const Setup& S, DepthCandidate& c) {
  if (c.offsets_unlined_measured) return;
  if (S.lines.empty()) {
    c.offsets_unlined = c.offsets;
  } else if (!S.P.offsets) {
    MeasurePlain(S, c);
    c.offsets_unlined = c.plain;
  } else {
    c.offsets_unlined = S.full.Depth(c.light, c.offset_result.offset, c.aggressiveness);
  }
  c.offsets_unlined_measured = true;
}

// The candidates by increasing J (ties: the ratio solution, then the refined light, then the
// initial one, then the variants in the order they were made).
std::vector<int> RankCandidates(const DepthLightSolution& R) {
  std::vector<int> order;
  const int n = static_cast<int>(R.candidates.size());
  for (int k : {1, 2, 0})
    if (k < n) order.push_back(k);
  for (int k = 3; k < n; ++k) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return R.candidates[a].objective < R.candidates[b].objective;
  });
  return order;
}

// The acceptance rule's state for one keyframe (header): the subsampled eyes and center
// evaluator, built once, and the tests of a candidate against the start.
struct Acceptance {
  const Setup& S;
  DepthLightSolution& R;
  // Each candidate's final-image nearest-feature field (CheckCandidates; an aggressiveness
  // variant's appended): its drawn lines (DepthLightProblem::eye_lines) are made from it.
  std::vector<DepthErrorField>& fields;
  std::vector<ToonEvaluator> coarse_phases;       // the polyphase grids, built when first needed
  std::vector<std::vector<std::uint8_t>> coarse_lines;  // CenterLines of each
  DepthErrorField initial_plain_field;  // Setup's, moved in (the start without offsets' lines)
  // Setup's lines of that field and of candidates[0]'s, moved in; the candidate that took the
  // field (AddVariant; -1: none yet).
  EyeLineMasks initial_plain_lines, initial_lines;
  int plain_field_candidate = -1;

  Acceptance(Setup& s, DepthLightSolution& r, std::vector<DepthErrorField>& f)
      : S(s),
        R(r),
        fields(f),
        initial_plain_field(std::move(s.initial_plain_field)),
        initial_plain_lines(std::move(s.initial_plain_lines)),
        initial_lines(std::move(s.initial_lines)) {
    R.matcher_checked = S.P.eyes != nullptr && !S.P.eyes->empty();
    R.matcher_lines_checked = R.matcher_checked && static_cast<bool>(S.P.eye_lines);
    if (!R.matcher_checked) return;
    R.matcher_width = S.P.eyes->width();
    R.matcher_height = S.P.eyes->height();
    const int stride = std::max(1, S.o.check_stride);
    R.matcher_coarse_width = std::max(1, R.matcher_width / stride);
    R.matcher_coarse_height = std::max(1, R.matcher_height / stride);
  }

  // candidates[i]'s own drawn lines (DepthLightProblem::eye_lines of its field), made once.
  const EyeLineMasks& LinesOf(int i) {
    DepthCandidate& c = R.candidates[i];
    if (c.eye_lines.left.empty()) {
      EyeLineMasks* drawn = i == 0                       ? &initial_lines
                            : i == plain_field_candidate ? &initial_plain_lines
                                                         : nullptr;
      c.eye_lines =
          drawn != nullptr && !drawn->left.empty() ? std::move(*drawn) : S.P.eye_lines(fields[i]);
      c.line_pixels[0] = static_cast<std::size_t>(
          std::count(c.eye_lines.left.begin(), c.eye_lines.left.end(), 1));
      c.line_pixels[1] = static_cast<std::size_t>(
          std::count(c.eye_lines.right.begin(), c.eye_lines.right.end(), 1));
    }
    return c.eye_lines;
  }

  // The matcher scores of candidates[k] and the start (when not yet measured) on every grid
  // (MatchToonStereoGrids; `full_only`: the full resolution alone), without and (when
  // checked) with each one's own drawn lines, all matched in one parallel batch. A full score
  // already measured is not matched again.
  void Match(int k, bool full_only = false) { Match({R.start, k}, full_only); }
  // The same for any two candidates (`which`; the front light's bound matches the front light
  // and a candidate in one batch). Their lines not yet drawn are drawn in parallel, one
  // shading per thread (each serial: the lines are the same for any thread count).
  void Match(std::array<int, 2> which, bool full_only) {
    std::vector<int> todo;
    for (int i : which) {
      const DepthCandidate& c = R.candidates[i];
      if ((full_only ? c.matched : c.matched_grids) || (!todo.empty() && todo.back() == i))
        continue;
      todo.push_back(i);
    }
    if (todo.empty()) return;
    if (R.matcher_lines_checked) {
      std::vector<int> undrawn;
      for (int i : todo)
        if (R.candidates[i].eye_lines.left.empty()) undrawn.push_back(i);
      const int n_undrawn = static_cast<int>(undrawn.size());
#pragma omp parallel for schedule(static, 1) num_threads(2) if (n_undrawn > 1 && ThreadCount() > 1)
      for (int j = 0; j < n_undrawn; ++j) LinesOf(undrawn[j]);
    }
    std::vector<MatcherShading> shadings;
    for (int lined = 0; lined < (R.matcher_lines_checked ? 2 : 1); ++lined)
      for (int i : todo) {
        const DepthCandidate& c = R.candidates[i];
        shadings.push_back({c.light, c.offset_result.offset, c.aggressiveness,
                            lined ? &LinesOf(i) : nullptr, !c.matched || full_only});
      }
    std::vector<std::vector<StereoMatchScore>> grids =
        MatchToonStereoGrids(*S.P.eyes, shadings, full_only ? 1 : S.o.check_stride, S.P.matcher);
    auto store = [&](std::vector<StereoMatchScore>&& g, StereoMatchScore& full,
                     StereoMatchScore& coarse, std::vector<StereoMatchScore>& all, bool known) {
      if (known) g.insert(g.begin(), full);  // (its phases alone were matched)
      full = g.front();
      coarse = g.size() > 1 ? PoolStereoScores(std::span(g).subspan(1)) : g.front();
      all = std::move(g);
    };
    for (std::size_t j = 0; j < todo.size(); ++j) {
      DepthCandidate& c = R.candidates[todo[j]];
      const bool known = c.matched && !full_only && S.o.check_stride > 1;
      store(std::move(grids[j]), c.matcher, c.matcher_coarse, c.matcher_grids, known);
      if (R.matcher_lines_checked)
        store(std::move(grids[todo.size() + j]), c.matcher_lines, c.matcher_lines_coarse,
              c.matcher_lines_grids, known);
      c.matched = true;
      c.matched_lines = R.matcher_lines_checked;
      c.matched_grids = !full_only || S.o.check_stride <= 1;
    }
  }

  // The pooled change of a candidate's per-grid matcher RMSE against the start's.
  // The standard error of the mean over the grids of log(RMSE(c) / RMSE(s)) (their spread /
  // √G; 0 with fewer than 2 grids).
  static double GridStandardError(std::span<const StereoMatchScore> c,
                                  std::span<const StereoMatchScore> s) {
    std::vector<double> lr;
    for (std::size_t g = 0; g < c.size() && g < s.size(); ++g)
      if (c[g].rmse_px > 0 && s[g].rmse_px > 0) lr.push_back(std::log(c[g].rmse_px / s[g].rmse_px));
    if (lr.size() < 2) return 0;
    double mean = 0, var = 0;
    for (double v : lr) mean += v / static_cast<double>(lr.size());
    for (double v : lr) var += (v - mean) * (v - mean) / static_cast<double>(lr.size() - 1);
    return std::sqrt(var / static_cast<double>(lr.size()));
  }
  // Whether a pooled matcher change of candidates `c` against the start `s` passes
  // `tolerance`; `strict` false (the start's offsets against none, header): only a loss beyond
  // the tolerance by more than two standard errors of the pooled mean fails.
  static bool MatcherPasses(double change, double tolerance, bool strict,
                            std::span<const StereoMatchScore> c,
                            std::span<const StereoMatchScore> s) {
    if (strict) return change <= tolerance;
    return std::log1p(change) <= std::log1p(tolerance) + 2 * GridStandardError(c, s);
  }

  static double GridChange(std::span<const StereoMatchScore> c,
                           std::span<const StereoMatchScore> s) {
    std::vector<double> mc, ms;
    for (std::size_t g = 0; g < c.size() && g < s.size(); ++g) {
      mc.push_back(c[g].rmse_px);
      ms.push_back(s[g].rmse_px);
    }
    return PooledChange(mc, ms);
  }

  // E_h and the nearest-feature MSE of candidates[k] on every grid: full size, then the
  // center evaluator's check_stride² polyphase components (ToonEvaluator::Subsampled with a
  // phase, built once; one cold solve each), with the line features (`lined`) or without.
  void Grids(DepthCandidate& c, bool lined, std::vector<double>& harmonic,
             std::vector<double>& nearest, double& harmonic_coarse, double& nearest_coarse) {
    if (!harmonic.empty()) return;
    const DepthMetrics& full = lined ? c.offsets : c.offsets_unlined;
    harmonic.push_back(full.mse_harmonic);
    nearest.push_back(full.mse);
    const int stride = S.o.check_stride;
    if (stride > 1 && coarse_phases.empty())
      for (int p = 0; p < stride * stride; ++p) {
        coarse_phases.push_back(S.full.Subsampled(stride, p % stride, p / stride));
        coarse_lines.push_back(CenterLines(S.P, coarse_phases.back()));
      }
    double lh = 0, ln = 0;
    for (std::size_t p = 0; p < coarse_phases.size(); ++p) {
      const DepthMetrics m =
          coarse_phases[p].Depth(c.light, c.offset_result.offset, c.aggressiveness,
                                 WithLines({}, lined ? std::span<const std::uint8_t>(coarse_lines[p])
                                                     : std::span<const std::uint8_t>()));
      harmonic.push_back(m.mse_harmonic);
      nearest.push_back(m.mse);
      lh += std::log(std::max(m.mse_harmonic, 1e-300));
      ln += std::log(std::max(m.mse, 1e-300));
    }
    const double n = static_cast<double>(coarse_phases.size());
    harmonic_coarse = n > 0 ? std::exp(lh / n) : full.mse_harmonic;
    nearest_coarse = n > 0 ? std::exp(ln / n) : full.mse;
  }
  void Coarse(int k) {
    DepthCandidate& c = R.candidates[k];
    Grids(c, true, c.harmonic_grids, c.nearest_grids, c.harmonic_coarse, c.nearest_coarse);
  }
  // The same without lines (and the full-size numbers, MeasureUnlined), when J counts line
  // features.
  void CoarseUnlined(int k) {
    DepthCandidate& c = R.candidates[k];
    MeasureUnlined(S, c);
    Grids(c, false, c.harmonic_grids_unlined, c.nearest_grids_unlined, c.harmonic_coarse_unlined,
          c.nearest_coarse_unlined);
  }

  // The harmonic and nearest verdicts without lines (when J counts line features, the lined
  // ones are the verdicts of Passes): "" when both pass, else the rejection.
  std::string UnlinedVerdict(int k) {
    DepthCandidate& c = R.candidates[k];
    DepthCandidate& s = R.candidates[R.start];
    CoarseUnlined(k);
    CoarseUnlined(R.start);
    s.harmonic_unlined_change = s.nearest_unlined_change = 0;
    c.harmonic_unlined_change = PooledChange(c.harmonic_grids_unlined, s.harmonic_grids_unlined);
    if (!(c.harmonic_unlined_change <= S.o.harmonic_tolerance))
      return "rejected: harmonic without lines";
    c.nearest_unlined_change = PooledChange(c.nearest_grids_unlined, s.nearest_grids_unlined);
    if (!(c.nearest_unlined_change <= S.o.nearest_tolerance))
      return "rejected: nearest without lines";
    return "";
  }

  // verify's bound (header): candidates[k]'s E_h without lines at full size against the
  // initial light's without offsets; records the change, sets the verdict when it fails.
  // Off with the front light's bound (`front_bound` false: session 9's rule).
  bool FrontPasses(int k) {
    DepthCandidate& c = R.candidates[k];
    if (!S.o.front_bound || std::isinf(S.o.front_harmonic_tolerance)) return true;
    const double front = R.candidates[0].plain.mse_harmonic;
    MeasureUnlined(S, c);
    c.front_harmonic_change = front > 0 ? c.offsets_unlined.mse_harmonic / front - 1 : 0.0;
    if (c.front_harmonic_change <= S.o.front_harmonic_tolerance) return true;
    c.verdict = "rejected: harmonic against front";
    return false;
  }

  // The front light's candidate (header "The front light bounds the choice"): the initial
  // light without offsets (with offsets, "initial_a0"; without, the initial light itself).
  int Front() const { return S.P.offsets ? R.start_plain : 0; }

  // A shading's in-range share at full size with its offsets × its aggressiveness.
  double InRangeOf(const DepthCandidate& c) const {
    return S.full.InRange(S.full.Ratios(c.light, c.offset_result.offset, c.aggressiveness).ratio);
  }
  // The front light's in-range share, measured once per keyframe (the front light is fixed
  // once the start is chosen: Front()) for every FrontVerdict.
  double FrontInRange() {
    if (!front_in_range) front_in_range = InRangeOf(R.candidates[Front()]);
    return *front_in_range;
  }
  std::optional<double> front_in_range;

  // Whether candidates[k] keeps the front light's in-range share and is no worse than it on
  // the stereo matcher at full resolution, without and with lines (header "The front light
  // bounds the choice"; the harmonic model is verify's bound, FrontPasses): "" when it is,
  // else what it is worse on. Matches both at full resolution where not yet matched (the
  // front light's scores are the depth stage's `depth_matcher*_initial`).
  std::string FrontVerdict(int k) {
    const int f = Front();
    if (!S.o.front_bound || k == f) return "";
    if (!(InRangeOf(R.candidates[k]) >= FrontInRange())) return "in-range share";
    if (!R.matcher_checked) return "";
    Match({f, k}, /*full_only=*/true);
    const DepthCandidate& c = R.candidates[k];
    const DepthCandidate& front = R.candidates[f];
    const double step = S.o.offsets_floor_px, tolerance = S.o.front_matcher_tolerance;
    // Without lines: at most `tolerance` worse, or an RMSE within the matcher's sub-pixel
    // step (at its resolution: no loss).
    const double value = c.matcher.rmse_px, reference = front.matcher.rmse_px;
    if (!(value <= reference * (1 + tolerance) || value <= step)) return "matcher";
    // With lines (the issue reports them apart): at most `tolerance` worse, or a loss within
    // the step — the lines make both errors small, and a relative test on them compares
    // quantization patterns (fandisk's oracle view at 512²: 0.181 px front, 0.201 with
    // offsets, which without lines are 0.730 → 0.206 px). (A lined RMSE within the step is
    // such a loss: RMSEs are >= 0.)
    if (R.matcher_lines_checked) {
      const double lined = c.matcher_lines.rmse_px, lined_ref = front.matcher_lines.rmse_px;
      if (!(lined <= lined_ref * (1 + tolerance) || lined - lined_ref <= step))
        return "matcher with lines";
    }
    return "";
  }

  // Whether candidates[k]'s full-resolution matcher RMSE without lines (the bake's own images,
  // the report's `depth_matcher_offsets`) is at most the start's × (1 + full_matcher_tolerance),
  // or within the matcher's sub-pixel step (at its resolution: no loss; as the front light's
  // bound); records the change (header "The full-resolution matcher"). Both are the grid
  // matches' first score (Match), so the test matches nothing more.
  // `against`: another shading it would replace (an aggressiveness variant against its
  // light, ChooseAggressiveness); the change recorded is the one against the start only.
  bool FullResolutionPasses(int k, int against = -1) {
    DepthCandidate& c = R.candidates[k];
    if (against < 0) against = R.start;
    DepthCandidate& s = R.candidates[against];
    if (std::isinf(S.o.full_matcher_tolerance) || !R.matcher_checked) return true;
    Match({against, k}, /*full_only=*/true);
    const double value = c.matcher.rmse_px, reference = s.matcher.rmse_px;
    if (against == R.start) {
      s.matcher_full_change = 0;
      c.matcher_full_change = reference > 0 ? value / reference - 1 : 0.0;
    }
    return value <= reference * (1 + S.o.full_matcher_tolerance) || value <= S.o.offsets_floor_px;
  }

  // Whether candidates[k] (not the start) is no worse than the start on every model beyond
  // the noise (header); sets its verdict and pooled changes. `matcher_only` (the start's
  // offsets against none, header): the harmonic and nearest changes are measured, not tested,
  // and a matcher verdict fails only beyond its tolerance by two standard errors.
  bool Passes(int k, bool matcher_only = false) {
    DepthCandidate& c = R.candidates[k];
    DepthCandidate& s = R.candidates[R.start];
    s.harmonic_change = s.nearest_change = s.matcher_change = s.matcher_lines_change = 0;
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    // The start's offsets against none decide on the matcher alone: the harmonic and nearest
    // grids (8 quarter-size solves) are not measured for it (their changes stay NaN; they are
    // measured when either shading is tested as a candidate or start later).
    if (matcher_only) s.harmonic_change = s.nearest_change = kNaN;
    if (!matcher_only && !FrontPasses(k)) return false;
    if (!matcher_only) {
      Coarse(k);
      Coarse(R.start);
    }
    c.harmonic_change = matcher_only ? kNaN : PooledChange(c.harmonic_grids, s.harmonic_grids);
    if (!matcher_only && !(c.harmonic_change <= S.o.harmonic_tolerance)) {
      c.verdict = "rejected: harmonic";
      return false;
    }
    c.nearest_change = matcher_only ? kNaN : PooledChange(c.nearest_grids, s.nearest_grids);
    if (!matcher_only && !(c.nearest_change <= S.o.nearest_tolerance)) {
      c.verdict = "rejected: nearest";
      return false;
    }
    if (!matcher_only && !S.lines.empty())
      if (std::string v = UnlinedVerdict(k); !v.empty()) {
        c.verdict = v;
        return false;
      }
    if (R.matcher_checked) {
      Match(k);
      c.matcher_change = GridChange(c.matcher_grids, s.matcher_grids);
      if (!MatcherPasses(c.matcher_change, S.o.matcher_tolerance, !matcher_only, c.matcher_grids,
                         s.matcher_grids)) {
        c.verdict = "rejected: matcher";
        return false;
      }
      if (!matcher_only && !FullResolutionPasses(k)) {
        c.verdict = "rejected: matcher at full resolution";
        return false;
      }
    }
    if (R.matcher_lines_checked) {
      c.matcher_lines_change = GridChange(c.matcher_lines_grids, s.matcher_lines_grids);
      if (!MatcherPasses(c.matcher_lines_change, S.o.matcher_lines_tolerance, !matcher_only,
                         c.matcher_lines_grids, s.matcher_lines_grids)) {
        c.verdict = "rejected: matcher with lines";
        return false;
      }
    }
    c.verdict = "accepted";
    return true;
  }

  // exp(mean over the grids of log(c / s)) − 1, over the grids where both are > 0 (0: none).
  static double PooledChange(std::span<const double> c, std::span<const double> s) {
    double sum = 0;
    int n = 0;
    for (std::size_t g = 0; g < c.size(); ++g)
      if (c[g] > 0 && s[g] > 0) {
        sum += std::log(c[g] / s[g]);
        ++n;
      }
    return n > 0 ? std::expm1(sum / n) : 0.0;
  }
};

// The verdict of a shading that the front light's bound rejects on `what` (FrontVerdict).
std::string WorseThanFront(const std::string& what) {
  return "rejected: worse than front light (" + what + ")";
}

// A variant of `base`: its light and offsets shown at aggressiveness `a` ("<name>_a<a>"), with
// what does not depend on a (C_r, prior, the numbers without offsets); the caller measures it.
DepthCandidate Variant(const DepthCandidate& base, double a) {
  DepthCandidate v;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_a%g", a);
  v.name = base.name + suffix;
  v.light = base.light;
  v.plain = base.plain;
  v.plain_measured = base.plain_measured;
  v.offset_result = base.offset_result;
  v.ratio_cost = base.ratio_cost;
  v.prior = base.prior;
  v.aggressiveness = a;
  return v;
}

// candidates[k]'s light with its offsets at aggressiveness `a` (0: without them; header "The
// start without offsets"), measured at full size with its final-image field (appended to
// A.fields; the initial light's without offsets was measured by the check), appended as a
// candidate; its index.
int AddVariant(Acceptance& A, int k, double a) {
  const Setup& S = A.S;
  DepthLightSolution& R = A.R;
  DepthCandidate v = Variant(R.candidates[k], a);
  A.fields.emplace_back();
  if (k == 0 && a == 0 && S.lines.empty() && v.plain_measured) {
    v.offsets = v.plain;
    A.fields.back() = std::move(A.initial_plain_field);
    A.plain_field_candidate = static_cast<int>(R.candidates.size());
  } else {
    DepthScratch scratch;
    scratch.field = &A.fields.back();
    scratch.field_without_nearest = true;
    scratch.lines = S.lines;
    v.offsets = S.full.Depth(v.light, v.offset_result.offset, a, scratch);
    if (a == 0 && S.lines.empty()) v.plain = v.offsets, v.plain_measured = true;
  }
  v.objective = Objective(S, R, v);
  R.candidates.push_back(std::move(v));
  return static_cast<int>(R.candidates.size()) - 1;
}

// Whether the start's offsets cost the matcher at most the matcher's step at full resolution,
// without and with lines (DepthObjectiveOptions::offsets_floor_px; header "The start without
// offsets"): then they pass without the polyphase grids, which are matched only otherwise.
// Records both losses; sets the offsets' verdict when they pass.
bool BelowMatcherStep(Acceptance& A) {
  DepthLightSolution& R = A.R;
  if (!R.matcher_checked || !(A.S.o.offsets_floor_px > 0)) return false;
  A.Match(0, /*full_only=*/true);
  const DepthCandidate& none = R.candidates[R.start_plain];
  DepthCandidate& with = R.candidates[0];
  R.offsets_matcher_loss_px = with.matcher.rmse_px - none.matcher.rmse_px;
  if (R.matcher_lines_checked)
    R.offsets_matcher_lines_loss_px = with.matcher_lines.rmse_px - none.matcher_lines.rmse_px;
  const double floor = A.S.o.offsets_floor_px;
  if (!(R.offsets_matcher_loss_px <= floor) ||
      (R.matcher_lines_checked && !(R.offsets_matcher_lines_loss_px <= floor)))
    return false;
  with.verdict = "accepted: no loss above the matcher's step";
  return true;
}

// The start (header): the initial light with its offsets unless they make the stereo matcher
// (without or with lines) worse than the same light without them; the verdict and all four
// changes are recorded.
void ChooseStart(Acceptance& A) {
  DepthLightSolution& R = A.R;
  R.start = R.start_plain = AddVariant(A, 0, 0.0);
  const bool offsets_pass = BelowMatcherStep(A) || A.Passes(0, /*matcher_only=*/true);
  DepthCandidate& with = R.candidates[0];
  R.offsets_verdict = with.verdict;
  R.offsets_harmonic_change = with.harmonic_change;
  R.offsets_nearest_change = with.nearest_change;
  R.offsets_matcher_change = with.matcher_change;
  R.offsets_matcher_lines_change = with.matcher_lines_change;
  if (offsets_pass) {
    R.start = 0;
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (DepthCandidate* c : {&with, &R.candidates[R.start_plain]})
      c->harmonic_change = c->nearest_change = c->matcher_change = c->matcher_lines_change = kNaN;
    R.candidates[R.start_plain].verdict = "reference: without offsets";
  }
  R.candidates[R.start].verdict = "start";
}

// The front light's bound on the start (header "The front light bounds the choice", verify's
// bound): the initial light with offsets that fails it — E_h against front (FrontPasses), then
// the in-range share and the matcher without and with lines (FrontVerdict) — gives way to the
// initial light without them ("initial_a0", made here unless ChooseStart made it; it is the
// front light, measured for the bound either way). The verdict is recorded.
void StartWithinFrontBound(Acceptance& A) {
  DepthLightSolution& R = A.R;
  if (R.start != 0 || !A.S.P.offsets || !A.S.o.front_bound) return;
  if (R.start_plain < 0) {
    R.start_plain = AddVariant(A, 0, 0.0);
    R.candidates[R.start_plain].verdict = "reference: without offsets";
  }
  std::string v = A.FrontPasses(0) ? A.FrontVerdict(0) : "harmonic";
  R.front_verdict = v.empty() ? "accepted" : "rejected: " + v;
  if (v.empty()) return;
  if (v != "harmonic") R.candidates[0].verdict = WorseThanFront(v);
  R.offsets_verdict = R.candidates[0].verdict;
  R.start = R.start_plain;
  R.candidates[R.start].verdict = "start";
  R.candidates[R.start].front_harmonic_change = 0;  // (front itself)
}

// The acceptance rule (header): the first candidate by J that is no worse than the start on
// every model; the start always passes (measured for the record). With offsets, the start is
// chosen first (ChooseStart, the front light's bound); when it is the one without offsets, the
// other lights are tried without theirs too. A candidate already rejected (the start's offsets) is
// not tested again.
void AcceptCandidate(Acceptance& A) {
  DepthLightSolution& R = A.R;
  R.candidates[R.start].verdict = "start";
  if (A.S.P.offsets && A.S.o.offsets_against_none) ChooseStart(A);
  StartWithinFrontBound(A);
  if (R.start_plain >= 0 && R.start == R.start_plain) {
    const int lights = R.start_plain;  // initial, ratio[, refined][, other solvers']
    for (int k = 0; k < lights; ++k)
      for (double f : A.S.o.plain_start_factors) {
        const double a = std::clamp(R.candidates[k].aggressiveness * f, 0.0, 1.0);
        if (a > 0 || k > 0) AddVariant(A, k, a);  // (the initial at 0 is the start)
      }
  }
  // The first candidate by J that passes; then, with the matcher, the candidates ranked after
  // it whose J is within the harmonic verdict's tolerance of its J (a tie on J: header
  // "Ties on J") whose full-resolution matcher RMSE is lower than the chosen one's are tested
  // too, and one whose pooled matcher change against the start is lower than the chosen one's
  // by more than the matcher's tolerance replaces it.
  int first = -1;
  for (int k : RankCandidates(R)) {
    DepthCandidate& c = R.candidates[k];
    if (first >= 0 &&
        !(c.objective <= R.candidates[first].objective * (1 + A.S.o.harmonic_tolerance)))
      break;
    if (k != R.start && c.verdict.rfind("rejected", 0) == 0) continue;
    if (first >= 0) {
      // A tie is tested only when its full-resolution matcher RMSE (the image a viewer sees,
      // two matches) is lower than the chosen one's: the pooled grids are matched only then.
      A.Match(R.chosen, /*full_only=*/true);
      A.Match(k, /*full_only=*/true);
      if (!(c.matcher.rmse_px < R.candidates[R.chosen].matcher.rmse_px)) {
        if (k != R.start) c.verdict = "not tested: tie on J, higher matcher at full resolution";
        continue;
      }
    }
    if (k == R.start || A.Passes(k)) {
      if (k != R.start && A.S.o.front_bound)
        if (const std::string v = A.FrontVerdict(k); !v.empty()) {
          c.verdict = WorseThanFront(v);
          continue;
        }
      if (first < 0) {
        first = R.chosen = k;
        if (!R.matcher_checked || !A.S.o.matcher_ties) break;
        continue;
      }
      // (a start ranked second was matched on its grids by Passes(first), its change is 0)
      if (k == R.start) A.Match(k);
      const double change = k == R.start ? 0.0 : c.matcher_change;
      const DepthCandidate& best = R.candidates[R.chosen];
      const double best_change = R.chosen == R.start ? 0.0 : best.matcher_change;
      // Lower beyond the matcher verdict's own noise (matcher_tolerance), or at full
      // resolution by more than full_matcher_tolerance (the image a viewer sees; header "The
      // full-resolution matcher"): otherwise the two are tied on the matcher too, and J's order
      // stands.
      const bool lower_full =
          c.matcher.rmse_px * (1 + A.S.o.full_matcher_tolerance) < best.matcher.rmse_px;
      if ((1 + change) * (1 + A.S.o.matcher_tolerance) < 1 + best_change || lower_full) {
        R.candidates[R.chosen].verdict =
            R.chosen == R.start ? "start" : "accepted: tie on J, higher matcher";
        R.chosen = k;
        if (k != R.start) c.verdict = "accepted: tie on J, lower matcher";
      } else if (k != R.start) {
        c.verdict = "accepted: tie on J, higher matcher";
      }
    }
  }
  // (the start untested: its full-resolution scores, the report's, without the grids)
  if (R.matcher_checked && first >= 0) A.Match(R.chosen, /*full_only=*/R.chosen == R.start);
}

// Per-keyframe aggressiveness (header): the chosen light's offsets shown at a₀·f for each
// factor f (clipped to [0, 1]); a factor is screened by the in-range share at full size (no
// lower than at a₀) and E_h on the search's reduced evaluator (lower than at a₀); the best one
// is measured at full size and kept when its J is lower and it passes the acceptance rule.
// The variant's nearest-feature field is appended to A.fields.
void ChooseAggressiveness(Acceptance& A, const ToonEvaluator& reduced,
                          std::span<const std::uint8_t> reduced_lines) {
  const Setup& S = A.S;
  DepthLightSolution& R = A.R;
  const DepthCandidate base = R.best();
  const std::span<const double> off = base.offset_result.offset;
  const double a0 = base.aggressiveness;
  if (a0 <= 0) return;  // a light chosen without its offsets (header)
  const double in_range0 = S.full.InRange(S.full.Ratios(base.light, off, a0).ratio);
  const DepthScratch lined = WithLines({}, reduced_lines);
  const double e0 = reduced.Depth(base.light, off, a0, lined).mse_harmonic;
  double best_a = a0, best_e = e0;
  for (double f : S.o.aggressiveness_factors) {
    const double a = std::clamp(a0 * f, 0.0, 1.0);
    if (std::abs(a - a0) < 1e-12) continue;
    AggressivenessTrial t{a, S.full.InRange(S.full.Ratios(base.light, off, a).ratio), -1, -1};
    if (t.in_range >= in_range0)
      t.harmonic_reduced = reduced.Depth(base.light, off, a, lined).mse_harmonic;
    if (t.harmonic_reduced >= 0 && t.harmonic_reduced < best_e) best_a = a, best_e = t.harmonic_reduced;
    R.aggressiveness_trials.push_back(t);
  }
  if (best_a == a0) return;
  DepthCandidate v = Variant(base, best_a);
  A.fields.emplace_back();
  DepthScratch scratch;
  scratch.field = &A.fields.back();
  scratch.field_without_nearest = true;
  scratch.lines = S.lines;
  v.offsets = S.full.Depth(v.light, off, best_a, scratch);
  v.objective = Objective(S, R, v);
  R.candidates.push_back(std::move(v));
  const int k = static_cast<int>(R.candidates.size()) - 1;
  for (AggressivenessTrial& t : R.aggressiveness_trials)
    if (t.aggressiveness == best_a) t.harmonic = R.candidates[k].offsets.mse_harmonic;
  if (!(R.candidates[k].objective < base.objective)) {
    R.candidates[k].verdict = "rejected: objective";
    return;
  }
  if (!A.Passes(k)) return;
  if (S.o.front_bound)
    if (const std::string v = A.FrontVerdict(k); !v.empty()) {
      R.candidates[k].verdict = WorseThanFront(v);
      return;
    }
  // It replaces the accepted light, not the start (header "The full-resolution matcher"): no
  // worse than that light on the full-resolution matcher either (J lower by less than the
  // harmonic verdict's noise chose spot's oracle view's refined_a0.55, 0.613 px, over its
  // refined light's 0.602 px at 512²). (Against the start, Passes tested it.)
  if (R.chosen != R.start && !A.FullResolutionPasses(k, R.chosen)) {
    R.candidates[k].verdict = "rejected: matcher at full resolution against its light";
    return;
  }
  R.chosen = k;
}

// The chosen light's record in the light stage's format.
void FillSolution(const Setup& S, const LightSolution& ratio, const Search& search,
                  DepthLightSolution& R) {
  LightSolution& s = R.solution;
  s.solver = ratio.solver;
  s.light_initial = ratio.light_initial;
  s.light = R.best().light;
  s.light_last = search.x;
  s.iterations = static_cast<int>(search.accepted.size()) - 1;
  s.evaluations = R.evaluations;
  const ToonEvaluator& ev = S.full;
  const ToonRatios r0 = ev.Ratios(s.light_initial, {}, 0.0);
  const ToonRatios r1 = ev.Ratios(s.light, {}, 0.0);
  s.segments.resize(ev.segment_count());
  for (int k = 0; k < ev.segment_count(); ++k)
    s.segments[k] = {ev.pixels(k), r0.ratio[k], r1.ratio[k]};
  s.in_range_initial = ev.InRange(r0.ratio);
  s.in_range = ev.InRange(r1.ratio);
  s.in_range_last = ev.InRange(ev.Ratios(s.light_last, {}, 0.0).ratio);
  R.ratio_offsets = ev.Ratios(s.light, R.best().offset_result.offset, R.aggressiveness).ratio;
  R.in_range_offsets = ev.InRange(R.ratio_offsets);
  for (const Eigen::Vector3d& l : search.accepted) {
    s.trace.push_back(ev.Ratios(l, {}, 0.0).ratio);
    s.trace_light.push_back(l);
  }
}

}  // namespace

bool ParseLightObjective(const std::string& t, LightObjective* out) {
  if (t == "ratio")
    *out = LightObjective::kRatio;
  else if (t == "depth")
    *out = LightObjective::kDepth;
  else if (t == "both")
    *out = LightObjective::kBoth;
  else
    return false;
  return true;
}

const char* LightObjectiveName(LightObjective o) {
  switch (o) {
    case LightObjective::kDepth:
      return "depth";
    case LightObjective::kBoth:
      return "both";
    default:
      return "ratio";
  }
}

std::string ValidateDepthObjectiveOptions(const DepthObjectiveOptions& o) {
  std::ostringstream m;
  if (o.objective != LightObjective::kRatio && o.objective != LightObjective::kDepth &&
      o.objective != LightObjective::kBoth)
    m << "unknown light objective (use ratio, depth or both)";
  else if (!(o.weight >= 0 && o.weight <= 1))
    m << "--objective-weight must be in [0, 1]";
  else if (o.size < 16 || o.size > 8192)
    m << "--objective-size must be between 16 and 8192";
  else if (o.max_evaluations < 1 || o.max_evaluations > 100000)
    m << "--objective-evaluations must be between 1 and 100000";
  else if (!(o.step_deg > 0) || !(o.min_step_deg > 0) || !(o.distance_step >= 1) ||
           !(o.cone_deg > 0 && o.cone_deg <= 180) || !(o.prior_weight >= 0) ||
           !(o.min_distance >= 0))
    m << "depth objective: steps must be > 0, distance_step >= 1, cone in (0, 180], "
         "prior_weight and min_distance >= 0";
  else if (std::any_of(o.aggressiveness_factors.begin(), o.aggressiveness_factors.end(),
                       [](double f) { return !(f >= 0 && f <= 100); }))
    m << "depth objective: aggressiveness factors must be in [0, 100]";
  else if (std::any_of(o.plain_start_factors.begin(), o.plain_start_factors.end(),
                       [](double f) { return !(f >= 0 && f <= 1); }))
    m << "depth objective: the factors tried with the start without offsets must be in [0, 1]";
  else if (!(o.front_harmonic_tolerance > -1))
    m << "depth objective: verify's bound's tolerance must be > -1 (infinity: off)";
  else if (!(o.offsets_floor_px >= 0 && o.offsets_floor_px <= 100))
    m << "depth objective: the offsets' matcher floor must be in [0, 100] px";
  else if (!(o.full_matcher_tolerance > -1))
    m << "depth objective: the full-resolution matcher's tolerance must be > -1 (infinity: off)";
  else if (!(o.front_matcher_tolerance >= 0 && o.front_matcher_tolerance < 1))
    m << "depth objective: the front light bound's matcher tolerance must be in [0, 1)";
  else if (!(o.harmonic_tolerance >= 0 && o.harmonic_tolerance < 1) ||
           !(o.nearest_tolerance >= 0 && o.nearest_tolerance < 1) ||
           !(o.matcher_tolerance >= 0 && o.matcher_tolerance < 1) ||
           !(o.matcher_lines_tolerance >= 0 && o.matcher_lines_tolerance < 1) ||
           o.check_stride < 1 ||
           o.check_stride > 4)
    m << "depth objective acceptance: harmonic, nearest, matcher and matcher-with-lines "
         "tolerances in [0, 1), "
         "check_stride in [1, 4]";
  return m.str();
}

double RatioCost(const LightProblem& p, SegmentWeight weight, const Eigen::Vector3d& light) {
  LightEvaluation e;
  p.Evaluate(light, &e, false);
  double wsum = 0, out = 0, dist = 0;
  std::int64_t mean_pixels = 0;
  int nonempty = 0;
  for (int s = 0; s < p.segment_count(); ++s)
    if (p.pixels(s) > 0) {
      mean_pixels += p.pixels(s);
      ++nonempty;
    }
  if (nonempty == 0) return 0;
  const double mean = double(mean_pixels) / nonempty;
  for (int s = 0; s < p.segment_count(); ++s) {
    if (p.pixels(s) == 0) continue;
    const double wt = weight == SegmentWeight::kArea ? double(p.pixels(s)) / mean : 1.0;
    const double d = RatioRangeDistance(e.ratio[s], p.toon());
    wsum += wt;
    out += d > 0 ? wt : 0.0;
    dist += wt * d;
  }
  return (out + dist) / wsum;
}

DepthLightSolution OptimizeLightForDepth(const DepthLightProblem& P, const LightSolution& ratio,
                                         OffsetResult ratio_offsets,
                                         const DepthObjectiveOptions& o) {
  DepthLightSolution R;
  R.objective = o.objective;
  const auto t0 = Clock::now();
  Setup S(P, ratio, std::move(ratio_offsets), o);
  Search search = CompassSearch(S, ratio, R);
  R.seconds_search = Seconds(t0);
  const auto t1 = Clock::now();
  std::vector<DepthErrorField> fields = CheckCandidates(S, ratio, search.x, R);
  // Every candidate's offsets are solved: the offsets' setup (28 MB at 369k triangles) is not
  // alive through the acceptance's matches, where a keyframe's peak is (issue 20, memory).
  S.offsets_setup = OffsetSetup{};
  // The concurrent solves of the setup and the check freed their scratch into the heap (one
  // malloc arena since session 9, core/limit_malloc_arenas.h): its free pages are returned to
  // the system before the acceptance's matches (issue 20, memory). Session 12 measured its
  // cost, ≈ 8k page faults per keyframe when the pages are touched again; whether it still
  // lowers the peak with one arena was not measured.
  if (ThreadCount() > 1) ReturnFreeHeapPages();
  R.seconds_check = Seconds(t1);
  const auto t2 = Clock::now();
  R.acceptance = o.objective == LightObjective::kDepth;
  if (!R.acceptance) {
    R.chosen = RankCandidates(R).front();
    R.candidates[R.chosen].verdict = "argmin";
    R.field = std::move(fields[R.chosen]);
  } else {
    Acceptance A(S, R, fields);
    AcceptCandidate(A);
    if (P.offsets && !o.aggressiveness_factors.empty())
      ChooseAggressiveness(A, *search.reduced, search.lines);
    R.field = std::move(fields[R.chosen]);
  }
  R.aggressiveness = R.best().aggressiveness;
  R.seconds_accept = Seconds(t2);
  const auto t3 = Clock::now();
  MeasurePlain(S, R.candidates[R.chosen]);
  MeasureUnlined(S, R.candidates[R.chosen]);
  R.line_features = !S.lines.empty();
  R.seconds_check += Seconds(t3);
  FillSolution(S, ratio, search, R);
  return R;
}

}  // namespace st
