// The `ceres` light solver: residuals, analytic Jacobians, outer rounds of shrinking sigmoid
// width, and the coherent multi-keyframe problem (ceres_light.h).
#include "light/ceres_light.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>
#include <memory>

#include "light/solve_context.h"

namespace st {

LightSegmentsCost::LightSegmentsCost(const LightProblem& problem, const LightOptions& o,
                                     const Eigen::Vector3d& center, double radius,
                                     std::vector<double> weights)
    : problem_(problem),
      center_(center),
      radius_(radius),
      saturation_(o.ceres_saturation) {
  const ToonParams& t = problem.toon();
  const double m = o.ceres_margin * (t.ratio_hi - t.ratio_lo);
  lo_ = t.ratio_lo + m;
  hi_ = t.ratio_hi - m;
  assert(static_cast<int>(weights.size()) == problem.segment_count());
  sqrt_w_.resize(weights.size());
  for (std::size_t s = 0; s < weights.size(); ++s) sqrt_w_[s] = std::sqrt(weights[s]);
  set_num_residuals(problem.segment_count());
  mutable_parameter_block_sizes()->push_back(3);
}

bool LightSegmentsCost::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const Eigen::Vector3d x(parameters[0][0], parameters[0][1], parameters[0][2]);
  const Eigen::Vector3d light = center_ + radius_ * x;
  const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
  if (CachedAt(x) == nullptr) {
    problem_.EvaluateSmooth(light, width_, &eval_, true);
    ++evaluations_;
    cached_ = true;
    cached_x_ = x;
    cached_width_ = width_;
  }
  for (int s = 0; s < problem_.segment_count(); ++s) {
    const double f = eval_.fraction[s];
    // Hinge distance from the (shrunk) range: zero inside, slope ±1 outside.
    const double sign = f < lo_ ? -1.0 : (f > hi_ ? 1.0 : 0.0);
    const double d = f < lo_ ? lo_ - f : (f > hi_ ? f - hi_ : 0.0);
    // Saturation ρ(d) = d/√(1 + (d/c)²): like d near the range, bounded by c far from it, so
    // a few hopeless segments cannot outweigh many that are nearly in range (the count of
    // segments in range is what is scored, not the sum of squared distances).
    double rho = d, drho = 1.0;
    if (saturation_ > 0) {
      const double q = 1.0 / std::sqrt(1.0 + (d / saturation_) * (d / saturation_));
      rho = d * q;
      drho = q * q * q;
    }
    residuals[s] = sqrt_w_[s] * rho;
    if (jac) {
      // ∂r/∂x = √w · ρ'(d) · sign · ∂f/∂light · radius (light = center + radius·x).
      const Eigen::Vector3d g = sqrt_w_[s] * drho * sign * radius_ * eval_.d_fraction[s];
      for (int j = 0; j < 3; ++j) jacobians[0][3 * s + j] = g[j];
    }
  }
  return true;
}

bool LightPriorCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const Eigen::Vector3d x(parameters[0][0], parameters[0][1], parameters[0][2]);
  const double len = x.norm();
  if (len < 1e-12) return false;  // direction undefined: let LM reject the step
  const Eigen::Vector3d xh = x / len;
  const Eigen::Vector3d r = sqrt_p_ * (xh - dir_);
  const double gap = min_distance_ - len;
  for (int j = 0; j < 3; ++j) residuals[j] = r[j];
  residuals[3] = gap > 0 ? gap : 0.0;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // ∂(x/|x|)/∂x = (I − x̂x̂ᵀ)/|x|; ∂(d − |x|)/∂x = −x̂ᵀ while active.
    const Eigen::Matrix3d J = sqrt_p_ * (Eigen::Matrix3d::Identity() - xh * xh.transpose()) / len;
    double* out = jacobians[0];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[3 * i + j] = J(i, j);
    for (int j = 0; j < 3; ++j) out[9 + j] = gap > 0 ? -xh[j] : 0.0;
  }
  return true;
}

LightCoherenceCost::LightCoherenceCost(double weight, const CameraFrame& a,
                                       const Eigen::Vector3d& center_a, double radius_a,
                                       const CameraFrame& b, const Eigen::Vector3d& center_b,
                                       double radius_b, double scale)
    : sqrt_w_(std::sqrt(weight)),
      scale_(scale),
      a_(a),
      b_(b),
      ca_(center_a),
      cb_(center_b),
      ra_(radius_a),
      rb_(radius_b) {}

bool LightCoherenceCost::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Vector3d xa(parameters[0][0], parameters[0][1], parameters[0][2]);
  const Eigen::Vector3d xb(parameters[1][0], parameters[1][1], parameters[1][2]);
  const Eigen::Vector3d r =
      sqrt_w_ / scale_ * (a_.ToCamera(ca_ + ra_ * xa) - b_.ToCamera(cb_ + rb_ * xb));
  for (int j = 0; j < 3; ++j) residuals[j] = r[j];
  if (jacobians != nullptr) {
    const Eigen::Matrix3d Ja = sqrt_w_ / scale_ * ra_ * a_.rotation;
    const Eigen::Matrix3d Jb = -sqrt_w_ / scale_ * rb_ * b_.rotation;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        if (jacobians[0] != nullptr) jacobians[0][3 * i + j] = Ja(i, j);
        if (jacobians[1] != nullptr) jacobians[1][3 * i + j] = Jb(i, j);
      }
  }
  return true;
}

namespace light_internal {
namespace {

// After every LM iteration: the hard toon rule at the current iterate, for the trace and
// the best iterate (the surrogate's optimum and the hard optimum differ slightly). The
// smooth pass at an accepted iterate already counted its hard bright pixels, so this costs
// no extra pass. Stops the whole solve once every keyframe has every segment inside the
// shrunk range [lo + m, hi − m] (safely inside [lo, hi]).
class TraceCallback : public ceres::IterationCallback {
 public:
  TraceCallback(std::vector<SolveContext*>& ctx, std::vector<Eigen::Vector3d>& x,
                std::vector<std::unique_ptr<LightSegmentsCost>>& costs,
                std::vector<Eigen::Vector3d> initial, std::vector<std::vector<double>> ratios)
      : ctx_(ctx), x_(x), costs_(costs), last_(std::move(initial)), ratio_(std::move(ratios)) {}
  bool done() const { return done_; }
  const std::vector<std::vector<double>>& ratios() const { return ratio_; }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    bool all_inside = true;
    for (std::size_t k = 0; k < ctx_.size(); ++k) {
      SolveContext& c = *ctx_[k];
      const Eigen::Vector3d light = c.center() + c.radius() * x_[k];
      if (light != last_[k]) {  // else a rejected step: nothing new to look at
        if (const SmoothLightEvaluation* e = costs_[k]->CachedAt(x_[k])) {
          c.Accept(light, e->ratio, true);
          ratio_[k] = e->ratio;
        } else {
          ratio_[k] = c.Visit(light, false, true).ratio;
        }
        last_[k] = light;
      }
      const std::vector<double>& ratio = ratio_[k];
      const ToonParams& t = c.problem().toon();
      ToonParams shrunk = t;  // the range shrunk by the margin on each side
      const double m = c.options().ceres_margin * (t.ratio_hi - t.ratio_lo);
      shrunk.ratio_lo += m;
      shrunk.ratio_hi -= m;
      for (std::size_t s = 0; s < ratio.size(); ++s)
        if (c.weights()[s] > 0 && RatioRangeDistance(ratio[s], shrunk) > 0) all_inside = false;
    }
    if (!all_inside) return ceres::SOLVER_CONTINUE;
    done_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }

 private:
  std::vector<SolveContext*>& ctx_;
  std::vector<Eigen::Vector3d>& x_;
  std::vector<std::unique_ptr<LightSegmentsCost>>& costs_;
  std::vector<Eigen::Vector3d> last_;
  std::vector<std::vector<double>> ratio_;
  bool done_ = false;
};

// Candidate start lights of keyframe k: the start, and the start rotated about the center
// away from its direction by each seed angle at each azimuth (azimuth 0 toward the camera's
// up, so the same candidate index means the same lighting in every keyframe's camera frame),
// at each distance factor. The distance never goes below 1.05 × min_distance radii.
std::vector<Eigen::Vector3d> SeedLights(const SolveContext& c, const CameraFrame& frame) {
  const LightOptions& o = c.options();
  std::vector<Eigen::Vector3d> out = {c.start()};
  const Eigen::Vector3d rel = c.start() - c.center();
  const double dist = rel.norm();
  if (dist < 1e-12 || o.ceres_seed_angles_deg.empty() || o.ceres_seed_azimuths < 1) return out;
  const Eigen::Vector3d d = rel / dist;
  Eigen::Vector3d up = frame.rotation.row(1).transpose();
  up -= up.dot(d) * d;
  if (up.norm() < 1e-6) up = d.unitOrthogonal();
  up.normalize();
  const Eigen::Vector3d side = d.cross(up);
  const double min_dist = 1.05 * o.min_distance * c.radius();
  for (double factor : o.ceres_seed_distances) {
    const double r = std::max(factor * dist, min_dist);
    if (factor != 1.0) out.push_back(c.center() + r * d);
    for (double angle : o.ceres_seed_angles_deg) {
      const double a = angle * M_PI / 180.0;
      for (int j = 0; j < o.ceres_seed_azimuths; ++j) {
        const double phi = 2 * M_PI * j / o.ceres_seed_azimuths;
        const Eigen::Vector3d t = std::cos(phi) * up + std::sin(phi) * side;
        out.push_back(c.center() + r * (std::cos(a) * d + std::sin(a) * t));
      }
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> SolveCeres(std::vector<SolveContext*>& ctx,
                                        const std::vector<CameraFrame>& frames,
                                        double coherent_weight) {
  const std::size_t K = ctx.size();
  const LightOptions& o0 = ctx[0]->options();
  std::vector<Eigen::Vector3d> x(K);
  std::vector<std::unique_ptr<LightSegmentsCost>> seg_costs;
  std::vector<std::unique_ptr<ceres::CostFunction>> other_costs;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<Eigen::Vector3d> starts(K);
  std::vector<std::vector<double>> start_ratios(K);
  for (std::size_t k = 0; k < K; ++k) {
    SolveContext& c = *ctx[k];
    starts[k] = c.start();
    start_ratios[k] = c.Visit(c.start(), false, true).ratio;  // trace[0] = the start
    x[k] = (c.start() - c.center()) / c.radius();
    seg_costs.push_back(std::make_unique<LightSegmentsCost>(c.problem(), c.options(), c.center(),
                                                            c.radius(), c.weights()));
    problem.AddResidualBlock(seg_costs.back().get(), nullptr, x[k].data());
    // The prior pulls toward the artist's start direction (also when LM starts at a seed).
    Eigen::Vector3d dir0 = c.start() - c.center();
    dir0 = dir0.norm() < 1e-9 ? Eigen::Vector3d(0, 0, 1) : dir0.normalized();
    other_costs.push_back(
        std::make_unique<LightPriorCost>(dir0, c.options().prior_weight, c.options().min_distance));
    problem.AddResidualBlock(other_costs.back().get(), nullptr, x[k].data());
  }
  if (coherent_weight > 0) {
    for (std::size_t k = 0; k + 1 < K; ++k) {
      const SolveContext &a = *ctx[k], &b = *ctx[k + 1];
      other_costs.push_back(std::make_unique<LightCoherenceCost>(
          coherent_weight, frames[k], a.center(), a.radius(), frames[k + 1], b.center(), b.radius(),
          0.5 * (a.radius() + b.radius())));
      problem.AddResidualBlock(other_costs.back().get(), nullptr, x[k].data(), x[k + 1].data());
    }
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o0.ceres_iterations;
  so.num_threads = 1;  // the pixel loop is the parallel part; LM on 3K unknowns is not
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.update_state_every_iteration = true;
  // The light moves in scene radii: a first step of about one radius is a sensible scale.
  so.initial_trust_region_radius = 1.0;
  int iterations = 0;
  auto sum_score = [&](const std::vector<std::vector<double>>& ratios) {
    Score sum;
    for (std::size_t k = 0; k < K; ++k) {
      const Score sc = ctx[k]->ScoreOf(ratios[k]);
      sum.in_range += sc.in_range;
      sum.distance += sc.distance;
    }
    return sum;
  };
  // Outer rounds of shrinking width from `from`; returns the summed hard score at the end.
  auto run = [&](const std::vector<Eigen::Vector3d>& from,
                 std::vector<std::vector<double>> ratios) {
    for (std::size_t k = 0; k < K; ++k) {
      x[k] = (from[k] - ctx[k]->center()) / ctx[k]->radius();
      if (x[k].norm() < 1e-9) x[k] = Eigen::Vector3d(0, 0, 1);  // at the center: no direction
    }
    TraceCallback callback(ctx, x, seg_costs, from, std::move(ratios));
    so.callbacks = {&callback};
    for (double width : o0.ceres_widths) {
      for (auto& sc : seg_costs) sc->set_width(width);
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
      if (callback.done()) break;
    }
    return std::make_pair(sum_score(callback.ratios()), x);
  };
  // LM is local and the bright fraction is not convex in the light. A scan of the hard rule
  // over rotated starts (SeedLights) picks the candidate with strictly more segments in range
  // (or as many and a smaller distance) than every candidate before it, the artist's start
  // first, so of equal candidates the one nearest the start wins.
  std::vector<std::vector<Eigen::Vector3d>> seeds(K);
  for (std::size_t k = 0; k < K; ++k) seeds[k] = SeedLights(*ctx[k], frames[k]);
  std::size_t n_seeds = seeds[0].size();
  for (const auto& sk : seeds) n_seeds = std::min(n_seeds, sk.size());
  Score best_seed = sum_score(start_ratios);
  std::size_t best_j = 0;
  std::vector<std::vector<double>> best_ratios = start_ratios, ratios(K);
  for (std::size_t j = 1; j < n_seeds; ++j) {  // j = 0 is the start itself
    for (std::size_t k = 0; k < K; ++k) ratios[k] = ctx[k]->Visit(seeds[k][j], false, false).ratio;
    const Score sum = sum_score(ratios);
    if (sum.in_range > best_seed.in_range ||
        (sum.in_range == best_seed.in_range && sum.distance < best_seed.distance)) {
      best_seed = sum;
      best_j = j;
      best_ratios = ratios;
    }
  }
  // LM from the artist's start always; from the seed too when the scan found a better one.
  // The best iterate of both runs is kept (SolveContext); the last iterate is the end of the
  // run that ended better (the first on a tie).
  auto [score, final_x] = run(starts, start_ratios);
  if (best_j > 0) {
    std::vector<Eigen::Vector3d> from(K);
    for (std::size_t k = 0; k < K; ++k) {
      from[k] = seeds[k][best_j];
      ctx[k]->Accept(from[k], best_ratios[k], true);
    }
    const std::vector<Eigen::Vector3d> first_x = final_x;
    auto [score2, x2] = run(from, best_ratios);
    final_x = score2.BetterThan(score) ? x2 : first_x;
  }

  std::vector<Eigen::Vector3d> lights(K);
  for (std::size_t k = 0; k < K; ++k) {
    lights[k] = ctx[k]->center() + ctx[k]->radius() * final_x[k];
    ctx[k]->CountEvaluations(seg_costs[k]->evaluations());
    ctx[k]->CountIterations(iterations);
    ctx[k]->SetLast(lights[k]);
  }
  return lights;
}

}  // namespace light_internal
}  // namespace st
