// Depth-aware light objective: compass search on the harmonic perceived-depth error (issue 13;
// thesis §4.4 for the metric, §4.1.2 for keeping the artist's direction). See the header.
#include "pipeline/refine_light_depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "depth/toon_image.h"

namespace st {
namespace {

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

Eigen::Vector3d Direction(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : Eigen::Vector3d(0, 0, 1);
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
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
  if (!(o.weight >= 0 && o.weight <= 1))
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
  return m.str();
}

double RatioCost(const LightProblem& p, const LightOptions& o, const Eigen::Vector3d& light) {
  LightEvaluation e;
  p.Evaluate(light, o.threshold, &e, false);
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
    const double w = o.weight == SegmentWeight::kArea ? double(p.pixels(s)) / mean : 1.0;
    const double r = e.ratio[s];
    const double d = r < o.ratio_lo ? o.ratio_lo - r : (r > o.ratio_hi ? r - o.ratio_hi : 0.0);
    wsum += w;
    out += d > 0 ? w : 0.0;
    dist += w * d;
  }
  return (out + dist) / wsum;
}

DepthRefinement RefineLightForDepth(const DepthProblem& P, const LightSolution& ratio,
                                    OffsetResult ratio_offsets, const DepthObjectiveOptions& o) {
  DepthRefinement R;
  R.objective = o.objective;
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d c = P.scene_center;
  const double radius = P.scene_radius > 0 ? P.scene_radius : 1.0;
  const Eigen::Vector3d d0 = Direction(ratio.light_initial - c);
  const bool both = o.objective == LightObjective::kBoth;
  const double w = both ? o.weight : 1.0;
  // The cone: never tighter than where the ratio solution already is.
  const double cone = std::max(o.cone_deg, AngleDeg(Direction(ratio.light - c), d0) + 1e-9);
  const double min_dist = o.min_distance * radius;

  OffsetOptions oo = P.offset;
  oo.threshold = P.light.threshold;
  oo.ratio_lo = P.light.ratio_lo;
  oo.ratio_hi = P.light.ratio_hi;
  oo.aggressiveness = P.aggressiveness;
  auto offsets_at = [&](const Eigen::Vector3d& light) {
    return ComputeOffsets(*P.mesh, P.normals, *P.gbuffer, *P.segments, P.center, light, oo);
  };
  if (P.offsets && ratio_offsets.offset.size() != P.mesh->vertex_count())
    ratio_offsets = offsets_at(ratio.light);
  const std::vector<double> no_offsets;
  const std::vector<double>& held = P.offsets ? ratio_offsets.offset : no_offsets;

  MeasureDepthOptions mo;
  mo.threshold = P.light.threshold;
  mo.aggressiveness = P.offsets ? P.aggressiveness : 0.0;
  auto prior = [&](const Eigen::Vector3d& light) {
    return o.prior_weight * (Direction(light - c) - d0).squaredNorm();
  };
  auto ratio_term = [&](const Eigen::Vector3d& light) {
    return both ? (1 - w) * RatioCost(*P.light_problem, P.light, light) : 0.0;
  };

  // ---- Search at the reduced resolution, offsets held at the ratio solution's.
  const GBuffer& g = *P.reduced;
  R.reduced_width = g.width;
  R.reduced_height = g.height;
  const std::vector<std::uint8_t> object = ObjectMask(g);
  std::vector<float> current_field;  // harmonic perceived depth at the current point
  HarmonicWorkspace workspace;       // reused by every evaluation
  auto raw_eval = [&](const Eigen::Vector3d& light, std::vector<float>* field) {
    ++R.evaluations;
    const DepthMetrics m =
        MeasureDepth(g, *P.mesh, object, light, held, mo, nullptr, field, &workspace);
    R.harmonic_iterations += m.harmonic_iterations;
    return m.mse_harmonic;
  };
  std::vector<float> ratio_field, initial_field;
  const double e_ratio = raw_eval(ratio.light, &ratio_field);
  const double e_ref = e_ratio > 1e-12 ? e_ratio : 1.0;
  auto J = [&](const Eigen::Vector3d& light, double e) {
    return w * e / e_ref + ratio_term(light) + prior(light);
  };
  Eigen::Vector3d x = ratio.light;
  double jx = J(x, e_ratio);
  current_field = std::move(ratio_field);
  R.search_start = "ratio";
  const bool initial_ok = (ratio.light_initial - c).norm() >= min_dist;
  if (o.start_from_better && initial_ok && R.evaluations < o.max_evaluations &&
      (ratio.light_initial - ratio.light).norm() > 1e-9 * radius) {
    initial_field = current_field;
    const double e_init = raw_eval(ratio.light_initial, &initial_field);
    const double ji = J(ratio.light_initial, e_init);
    if (ji < jx) {
      x = ratio.light_initial;
      jx = ji;
      current_field = std::move(initial_field);
      R.search_start = "initial";
    }
  }
  R.objective_reduced_start = jx;

  double theta = o.step_deg * M_PI / 180.0;
  double f = o.distance_step;
  while (theta >= o.min_step_deg * M_PI / 180.0 && R.evaluations < o.max_evaluations) {
    const Eigen::Vector3d rel = x - c;
    const double r = rel.norm();
    const Eigen::Vector3d d = Direction(rel);
    Eigen::Vector3d t1 = P.camera_up - P.camera_up.dot(d) * d;
    if (t1.norm() < 1e-6) t1 = d.unitOrthogonal();
    t1.normalize();
    const Eigen::Vector3d t2 = d.cross(t1);
    // Fixed poll order: up, down, right, left, farther, nearer.
    const Eigen::Vector3d polls[6] = {c + r * (std::cos(theta) * d + std::sin(theta) * t1),
                                      c + r * (std::cos(theta) * d - std::sin(theta) * t1),
                                      c + r * (std::cos(theta) * d + std::sin(theta) * t2),
                                      c + r * (std::cos(theta) * d - std::sin(theta) * t2),
                                      c + r * f * d,
                                      c + (r / f) * d};
    int best = -1;
    double jbest = jx;
    std::vector<float> best_field;
    for (int k = 0; k < 6 && R.evaluations < o.max_evaluations; ++k) {
      const Eigen::Vector3d& q = polls[k];
      if ((q - c).norm() < min_dist || AngleDeg(Direction(q - c), d0) > cone) continue;
      if (k >= 4 && f <= 1.0 + 1e-12) continue;
      std::vector<float> field = current_field;  // warm start from the current point
      const double jq = J(q, raw_eval(q, &field));
      if (jq < jbest) {
        jbest = jq;
        best = k;
        best_field = std::move(field);
      }
    }
    if (best >= 0) {
      x = polls[best];
      jx = jbest;
      current_field = std::move(best_field);
    } else {
      theta *= 0.5;
      f = std::sqrt(f);
    }
  }
  R.objective_reduced_end = jx;
  R.seconds_search = Seconds(t0);

  // ---- Check at full resolution: initial, ratio, refined, each with its own offsets.
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> full_object = ObjectMask(*P.gbuffer);
  HarmonicWorkspace full_workspace;
  auto measure = [&](const std::string& name, const Eigen::Vector3d& light, OffsetResult* given) {
    DepthCandidate cand;
    cand.name = name;
    cand.light = light;
    MeasureDepthOptions plain = mo;
    plain.aggressiveness = 0;
    cand.plain = MeasureDepth(*P.gbuffer, *P.mesh, full_object, light, {}, plain, nullptr, nullptr,
                              &full_workspace);
    if (P.offsets) {
      cand.offset_result = given != nullptr ? std::move(*given) : offsets_at(light);
      cand.offsets = MeasureDepth(*P.gbuffer, *P.mesh, full_object, light,
                                  cand.offset_result.offset, mo, nullptr, nullptr, &full_workspace);
    } else {
      cand.offsets = cand.plain;
    }
    cand.ratio_cost = RatioCost(*P.light_problem, P.light, light);
    cand.prior = prior(light);
    return cand;
  };
  R.candidates.push_back(measure("initial", ratio.light_initial, nullptr));
  R.candidates.push_back(measure("ratio", ratio.light, &ratio_offsets));
  const bool moved = (x - ratio.light).norm() > 1e-12 * radius &&
                     (x - ratio.light_initial).norm() > 1e-12 * radius;
  if (moved) R.candidates.push_back(measure("refined", x, nullptr));
  const double ref_full = R.candidates[1].offsets.mse_harmonic;
  const double e_full = ref_full > 1e-12 ? ref_full : 1.0;
  for (DepthCandidate& cand : R.candidates)
    cand.objective = w * cand.offsets.mse_harmonic / e_full +
                     (both ? (1 - w) * cand.ratio_cost : 0.0) + cand.prior;
  // Keep the best; ties go to the ratio solution (then the earlier candidate).
  R.chosen = 1;
  for (int k : {2, 0})
    if (k < static_cast<int>(R.candidates.size()) &&
        R.candidates[k].objective < R.candidates[R.chosen].objective)
      R.chosen = k;
  R.light = R.candidates[R.chosen].light;
  R.seconds_check = Seconds(t1);
  return R;
}

void ApplyLight(const LightProblem& p, const LightOptions& o, const Eigen::Vector3d& light,
                LightSolution* sol) {
  LightEvaluation e;
  p.Evaluate(light, o.threshold, &e, false);
  sol->light = light;
  int used = 0, in = 0;
  for (int s = 0; s < p.segment_count() && s < static_cast<int>(sol->segments.size()); ++s) {
    sol->segments[s].ratio = e.ratio[s];
    if (p.pixels(s) == 0) continue;
    ++used;
    in += e.ratio[s] >= o.ratio_lo && e.ratio[s] <= o.ratio_hi;
  }
  sol->in_range = used > 0 ? double(in) / used : 0.0;
}

}  // namespace st
