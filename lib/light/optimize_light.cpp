// Light-position solvers of the thesis (§4.1.1 Listings 4.1–4.2, §4.1.2 Listing 4.3 as tuned
// in §5.0.2) and the dispatch to the ceres solver (ceres_light.cpp).
#include "light/optimize_light.h"

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>
#include <random>
#include <sstream>

#include "light/ceres_light.h"
#include "light/solve_context.h"
#include "view/camera.h"

namespace st {
namespace light_internal {

SolveContext::SolveContext(const LightProblem& problem, const LightOptions& options)
    : problem_(problem), options_(options) {
  if (options.scene_radius > 0) {
    center_ = options.scene_center;
    radius_ = options.scene_radius;
  } else {
    center_ = problem.center();
    radius_ = problem.radius();
  }
  start_ = options.start_light ? *options.start_light : problem.eye();
  last_ = start_;
  best_light_ = start_;
  const int n = problem.segment_count();
  weights_.assign(n, 0.0);
  std::int64_t used = 0, total = 0;
  for (int s = 0; s < n; ++s)
    if (problem.pixels(s) > 0) ++used, total += problem.pixels(s);
  for (int s = 0; s < n; ++s) {
    if (problem.pixels(s) == 0) continue;
    // Area weights relative to the mean segment so both choices have the same scale.
    weights_[s] = options.weight == SegmentWeight::kConstant
                      ? 1.0
                      : static_cast<double>(problem.pixels(s)) * used / static_cast<double>(total);
  }
  solution_.solver = LightSolverName(options.solver);
  solution_.light_initial = start_;
}

Score SolveContext::ScoreOf(const std::vector<double>& ratio) const {
  Score sc;
  for (std::size_t s = 0; s < ratio.size(); ++s) {
    if (weights_[s] == 0) continue;
    const ToonParams& t = problem_.toon();
    const double d = RatioRangeDistance(ratio[s], t);
    if (d == 0) ++sc.in_range;
    sc.distance += weights_[s] * d;
    sc.off_center += weights_[s] * std::abs(ratio[s] - 0.5 * (t.ratio_lo + t.ratio_hi));
  }
  return sc;
}

const LightEvaluation& SolveContext::Visit(const Eigen::Vector3d& light, bool with_gradient,
                                           bool record) {
  problem_.Evaluate(light, &eval_, with_gradient);
  ++solution_.evaluations;
  Accept(light, eval_.ratio, record);
  return eval_;
}

void SolveContext::Accept(const Eigen::Vector3d& light, const std::vector<double>& ratio,
                          bool record) {
  const Score sc = ScoreOf(ratio);
  if (!has_best_ || sc.BetterThan(best_score_)) {
    best_score_ = sc;
    best_light_ = light;
    has_best_ = true;
  }
  if (record) Record(light, ratio);
}

void SolveContext::Record(const Eigen::Vector3d& light, const std::vector<double>& ratio) {
  solution_.trace.push_back(ratio);
  solution_.trace_light.push_back(light);
}

LightSolution SolveContext::Finish(bool use_best) {
  LightSolution sol = std::move(solution_);
  sol.light_last = last_;
  sol.light = use_best && has_best_ ? best_light_ : last_;
  LightEvaluation e0, e1, e2;
  problem_.Evaluate(sol.light_initial, &e0, false);
  problem_.Evaluate(sol.light, &e1, false);
  problem_.Evaluate(sol.light_last, &e2, false);
  const int n = problem_.segment_count();
  sol.segments.resize(n);
  for (int s = 0; s < n; ++s) sol.segments[s] = {problem_.pixels(s), e0.ratio[s], e1.ratio[s]};
  const ToonEvaluator& ev = problem_.evaluator();
  sol.in_range_initial = ev.InRange(e0.ratio);
  sol.in_range = ev.InRange(e1.ratio);
  sol.in_range_last = ev.InRange(e2.ratio);
  return sol;
}

namespace {

bool AllInRange(const SolveContext& c) {
  int used = 0;
  for (double w : c.weights()) used += w > 0 ? 1 : 0;
  return c.best_score().in_range == used;
}

// Listing 4.1: random positions until every segment is in range, capped. The thesis samples
// rand(−1, 1) per axis for models of radius ~1, i.e. mostly inside the model; the box here is
// random_box scene radii so that most samples are outside it.
void SolveRandom(SolveContext& c) {
  const LightOptions& o = c.options();
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  c.Visit(c.start(), false, true);
  Eigen::Vector3d light = c.start();
  for (int i = 0; i < o.random_iterations && !AllInRange(c); ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    light = c.center() + o.random_box * c.radius() * Eigen::Vector3d(x, y, z);
    c.Visit(light, false, true);
    c.CountIterations(1);
  }
  c.SetLast(light);
}

// Listing 4.2: random offsets of size s, rejected when the error grows; s shrinks by 0.95
// on every accepted move. The error of a whole segmented image is the weighted sum of the
// segments' distances from the range (the listing's |ratio − desired| for one segment).
void SolveAnneal(SolveContext& c) {
  const LightOptions& o = c.options();
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double s = o.anneal_step * c.radius();
  Eigen::Vector3d light = c.start();
  std::vector<double> ratio = c.Visit(light, false, true).ratio;
  double error = c.ScoreOf(ratio).distance;
  for (int i = 0; i < o.anneal_iterations && error > 0; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const Eigen::Vector3d cand = light + s * Eigen::Vector3d(x, y, z);
    const LightEvaluation& e = c.Visit(cand, false, false);
    const double err = c.ScoreOf(e.ratio).distance;
    if (err <= error) {
      light = cand;
      error = err;
      ratio = e.ratio;
      s *= 0.95;
    }
    c.Record(light, ratio);
    c.CountIterations(1);
  }
  c.SetLast(light);
}

// Listing 4.3 with segments (§4.1.3, §4.5.3) as tuned in §5.0.2: every segment out of range
// contributes its normalized gradient sum, times its weight, times its distance from the
// range (the linear fall-off that stops the 0/1 weight's oscillation, Fig. 5.8), signed so
// that the light moves toward the range (+ brightens: Eq. 4.2 points where L·N grows). The
// sum is normalized; the step is radius/8 · (31/32)^i for 64 iterations.
void SolveThesis(SolveContext& c) {
  const LightOptions& o = c.options();
  Eigen::Vector3d light = c.start();
  c.Visit(light, true, true);
  double step = o.thesis_step * c.radius();
  for (int i = 0; i < o.thesis_iterations; ++i) {
    const LightEvaluation& e = c.last_evaluation();
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int s = 0; s < c.problem().segment_count(); ++s) {
      const double dist = RatioRangeDistance(e.ratio[s], c.problem().toon());
      const double g = e.gradient[s].norm();
      if (dist == 0 || g == 0 || c.weights()[s] == 0) continue;
      const double sign = e.ratio[s] < c.problem().toon().ratio_lo ? 1.0 : -1.0;
      d += sign * c.weights()[s] * dist * e.gradient[s] / g;
    }
    if (d.norm() == 0) break;  // every segment in range: nothing moves the light
    light += step * d.normalized();
    step *= o.thesis_decay;
    c.Visit(light, true, true);
    c.CountIterations(1);
  }
  c.SetLast(light);
}

}  // namespace
}  // namespace light_internal

bool ParseLightSolver(const std::string& t, LightSolver* out) {
  static const std::pair<const char*, LightSolver> kNames[] = {{"random", LightSolver::kRandom},
                                                               {"anneal", LightSolver::kAnneal},
                                                               {"thesis", LightSolver::kThesis},
                                                               {"ceres", LightSolver::kCeres}};
  for (const auto& [name, value] : kNames)
    if (t == name) {
      *out = value;
      return true;
    }
  return false;
}

const char* LightSolverName(LightSolver s) {
  switch (s) {
    case LightSolver::kRandom:
      return "random";
    case LightSolver::kAnneal:
      return "anneal";
    case LightSolver::kThesis:
      return "thesis";
    case LightSolver::kCeres:
      return "ceres";
  }
  return "unknown";
}

std::string ValidateLightOptions(const LightOptions& o) {
  std::ostringstream m;
  if (o.solver != LightSolver::kRandom && o.solver != LightSolver::kAnneal &&
      o.solver != LightSolver::kThesis && o.solver != LightSolver::kCeres)
    m << "unknown solver " << static_cast<int>(o.solver) << " (use random, anneal, thesis or ceres)";
  else if (o.random_iterations < 0 || o.anneal_iterations < 0 || o.thesis_iterations < 0 ||
           o.ceres_iterations < 1)
    m << "iteration caps must be >= 0 (ceres >= 1)";
  else if (o.ceres_widths.empty())
    m << "ceres_widths must not be empty";
  else if (!(o.prior_weight >= 0) || !(o.min_distance >= 0) || !(o.ceres_margin >= 0) ||
           !(o.ceres_margin < 0.5))
    m << "prior_weight, min_distance must be >= 0 and ceres_margin in [0, 0.5)";
  else
    for (double w : o.ceres_widths)
      if (!(w > 0)) m << "ceres_widths must be > 0";
  return m.str();
}

CameraFrame CameraFrame::LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                const Eigen::Vector3d& up) {
  CameraFrame c;
  c.rotation = MakeLookAt(eye, target, up).Rotation();
  c.eye = eye;
  return c;
}

LightSolution OptimizeLight(const LightProblem& problem, const LightOptions& options) {
  return OptimizeLightKeyframes({&problem}, {CameraFrame{}}, {options}, 0.0).front();
}

std::vector<LightSolution> OptimizeLightKeyframes(const std::vector<const LightProblem*>& problems,
                                                  const std::vector<CameraFrame>& frames,
                                                  const std::vector<LightOptions>& options,
                                                  double coherent_weight) {
  using light_internal::SolveContext;
  assert(problems.size() == frames.size() && problems.size() == options.size());
  assert(ValidateLightOptions(options.front()).empty());
  const LightSolver solver = options.front().solver;
  std::vector<SolveContext> ctx;
  ctx.reserve(problems.size());
  for (std::size_t k = 0; k < problems.size(); ++k) ctx.emplace_back(*problems[k], options[k]);
  std::vector<LightSolution> out;
  if (solver == LightSolver::kCeres) {
    const bool joint = coherent_weight > 0 && problems.size() > 1;
    std::vector<SolveContext*> group;
    for (std::size_t k = 0; k < ctx.size(); ++k) {
      group.push_back(&ctx[k]);
      if (!joint || k + 1 == ctx.size()) {
        const std::vector<CameraFrame> f(frames.begin() + (k + 1 - group.size()),
                                         frames.begin() + k + 1);
        light_internal::SolveCeres(group, f, joint ? coherent_weight : 0.0);
        group.clear();
      }
    }
    // A joint solution is one trajectory: picking each keyframe's best iterate separately
    // would break the coherence the joint problem bought, so joint returns the final iterate.
    for (std::size_t k = 0; k < ctx.size(); ++k)
      out.push_back(ctx[k].Finish(options[k].return_best && !joint));
    return out;
  }
  for (std::size_t k = 0; k < ctx.size(); ++k) {
    if (solver == LightSolver::kRandom) light_internal::SolveRandom(ctx[k]);
    if (solver == LightSolver::kAnneal) light_internal::SolveAnneal(ctx[k]);
    if (solver == LightSolver::kThesis) light_internal::SolveThesis(ctx[k]);
    out.push_back(ctx[k].Finish(options[k].return_best));
  }
  return out;
}

}  // namespace st
