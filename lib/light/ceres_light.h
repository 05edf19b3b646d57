#pragma once
// The `ceres` light solver (not in the thesis; its §5.0.2 asks for a smoother transfer
// function): Levenberg–Marquardt on a smooth surrogate of the per-segment bright fraction.
//
// Parameter block per keyframe: x = (light − center) / radius (3 values, scene-scaled so
// every tolerance is independent of the mesh's units).
// Residuals:
//   segments  r_s = √w_s · dist(f_s(x), [lo + m, hi − m])        (LightSegmentsCost)
//             f_s = smooth bright fraction (light_problem.h, algebraic sigmoid of width σ);
//             w_s the segment weight (constant or area); m = ceres_margin·(hi − lo) so that
//             the hard fraction lands inside [lo, hi] although the solver sees the surrogate.
//   prior     √p · (x/|x| − x0/|x0|)  (3)  keeps the light's direction from the scene center
//             near the artist's start (§4.1.2: "preserving the overall shading direction");
//             max(0, d − |x|)          (1)  keeps the light outside d scene radii.
//                                                                     (LightPriorCost)
//   coherent  √W · (R_k(l_k − e_k) − R_{k+1}(l_{k+1} − e_{k+1})) / radius   (LightCoherenceCost)
// All Jacobians are analytic: Eq. 4.2 times the sigmoid's derivative; no numeric differences.
// σ shrinks over the outer rounds (LightOptions::ceres_widths) toward the hard step.

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "light/light_problem.h"
#include "light/optimize_light.h"

namespace st {

class LightSegmentsCost : public ceres::CostFunction {
 public:
  // `weights` per segment (size = problem.segment_count()); the problem must outlive this.
  LightSegmentsCost(const LightProblem& problem, const LightOptions& options,
                    const Eigen::Vector3d& center, double radius, std::vector<double> weights);
  void set_width(double width) { width_ = width; }
  double width() const { return width_; }
  // Passes over the pixels so far. Ceres asks for residuals at a candidate and then for the
  // Jacobian at the accepted one: every pass computes both and is cached per (x, width).
  int evaluations() const { return evaluations_; }
  // The evaluation at x (scene-scaled) if it is the cached one, else null.
  const SmoothLightEvaluation* CachedAt(const Eigen::Vector3d& x) const {
    return cached_ && x == cached_x_ && width_ == cached_width_ ? &eval_ : nullptr;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const LightProblem& problem_;
  double lo_, hi_;
  Eigen::Vector3d center_;
  double radius_;
  double saturation_;
  std::vector<double> sqrt_w_;
  double width_ = 0.1;
  mutable int evaluations_ = 0;
  mutable SmoothLightEvaluation eval_;
  mutable bool cached_ = false;
  mutable Eigen::Vector3d cached_x_ = Eigen::Vector3d::Zero();
  mutable double cached_width_ = 0;
};

class LightPriorCost : public ceres::SizedCostFunction<4, 3> {
 public:
  // start_dir: unit direction of the start light from the center; min_distance in radii.
  LightPriorCost(const Eigen::Vector3d& start_dir, double weight, double min_distance)
      : dir_(start_dir), sqrt_p_(std::sqrt(weight)), min_distance_(min_distance) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d dir_;
  double sqrt_p_, min_distance_;
};

class LightCoherenceCost : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  // Keyframes a and b: light_k = center_k + radius_k·x_k; the residual is divided by `scale`.
  LightCoherenceCost(double weight, const CameraFrame& a, const Eigen::Vector3d& center_a,
                     double radius_a, const CameraFrame& b, const Eigen::Vector3d& center_b,
                     double radius_b, double scale);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double sqrt_w_, scale_;
  CameraFrame a_, b_;
  Eigen::Vector3d ca_, cb_;
  double ra_, rb_;
};

namespace light_internal {
class SolveContext;
// Solves all keyframes jointly (one keyframe: coherent_weight is irrelevant). Fills each
// context's trace/best/evaluations; returns the final iterate per keyframe.
std::vector<Eigen::Vector3d> SolveCeres(std::vector<SolveContext*>& contexts,
                                        const std::vector<CameraFrame>& frames,
                                        double coherent_weight);
}  // namespace light_internal

}  // namespace st
