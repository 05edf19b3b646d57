#pragma once
// Internal to lib/light: what every solver shares for one keyframe — the scene scale, the
// segment weights, the score of a light position, and the bookkeeping of the trace and the
// best iterate. Not part of the stage's interface (optimize_light.h is).

#include <Eigen/Core>
#include <vector>

#include "light/light_problem.h"
#include "light/optimize_light.h"

namespace st::light_internal {

// A light position's quality: more segments in range first, then a smaller weighted sum of
// distances from the range (the thesis' fall-off, §5.0.2), then a smaller weighted sum of
// distances from the range's middle (so that of two iterates with everything in range the
// one with margin wins, not the first that crossed the border).
struct Score {
  int in_range = 0;
  double distance = 0;
  double off_center = 0;
  bool BetterThan(const Score& o) const {
    if (in_range != o.in_range) return in_range > o.in_range;
    if (distance != o.distance) return distance < o.distance;
    return off_center < o.off_center;
  }
};

class SolveContext {
 public:
  SolveContext(const LightProblem& problem, const LightOptions& options);

  const LightProblem& problem() const { return problem_; }
  const LightOptions& options() const { return options_; }
  const Eigen::Vector3d& center() const { return center_; }
  double radius() const { return radius_; }
  const Eigen::Vector3d& start() const { return start_; }
  // Per-segment weight: 1 (constant) or pixels / mean pixels (area); 0 for empty segments.
  const std::vector<double>& weights() const { return weights_; }

  Score ScoreOf(const std::vector<double>& ratio) const;
  // Hard evaluation at `light` (one pass over the pixels, counted). The best iterate is
  // updated; the trace gets this point when `record`.
  const LightEvaluation& Visit(const Eigen::Vector3d& light, bool with_gradient, bool record);
  // The same for ratios that were computed elsewhere (counts no evaluation).
  void Accept(const Eigen::Vector3d& light, const std::vector<double>& ratio, bool record);
  // Appends a trace entry without evaluating (e.g. annealing's current state).
  void Record(const Eigen::Vector3d& light, const std::vector<double>& ratio);
  void CountEvaluations(int n) { solution_.evaluations += n; }
  void CountIterations(int n) { solution_.iterations += n; }
  void SetLast(const Eigen::Vector3d& light) { last_ = light; }
  const Score& best_score() const { return best_score_; }
  const Eigen::Vector3d& best_light() const { return best_light_; }
  const LightEvaluation& last_evaluation() const { return eval_; }

  // Fills the result: the returned light (best or last), per-segment ratios before/after,
  // in-range fractions. Evaluates the initial, last and returned lights once more.
  LightSolution Finish(bool use_best);

 private:
  const LightProblem& problem_;
  const LightOptions& options_;
  Eigen::Vector3d center_, start_, last_;
  double radius_ = 1;
  std::vector<double> weights_;
  LightEvaluation eval_;
  LightSolution solution_;
  Score best_score_;
  Eigen::Vector3d best_light_;
  bool has_best_ = false;
};

}  // namespace st::light_internal
