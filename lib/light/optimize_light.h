#pragma once
// Light-position optimization (thesis §4.1, §5.0.2–5.0.3): moves one point light so that
// as many segments as possible have a bright fraction inside the acceptable range, which
// puts a shading line across each salient shape (the cue stereo matching needs).
//
// Four solvers behind one entry point, all deterministic (seeded):
//   "random"  brute force, Listing 4.1, with an iteration cap;
//   "anneal"  simulated annealing, Listing 4.2, with an iteration cap;
//   "thesis"  the per-segment gradient walk exactly as §5.0.2 tunes it (+ keep the best iterate);
//   "ceres"   Levenberg–Marquardt on a smooth surrogate with a direction prior (not in the thesis).
// Several keyframes: OptimizeLightKeyframes; with coherent_weight > 0 the ceres solver solves
// all keyframes jointly with a smoothness term between consecutive keyframes.
// Details, defaults and deviations from the thesis: docs/light.md.
//
// Inputs are LightProblem (light_problem.h): the cached G-buffer pixels, never re-rendered.
// Units: world units. Results are bit-identical for any thread count.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "light/light_problem.h"

namespace st {

enum class SegmentWeight { kConstant, kArea };

// The ratio solvers (see above). Parse/Name convert to and from the command line's words.
enum class LightSolver { kRandom, kAnneal, kThesis, kCeres };
// "random" | "anneal" | "thesis" | "ceres"; false for anything else.
bool ParseLightSolver(const std::string& text, LightSolver* out);
const char* LightSolverName(LightSolver s);

struct LightOptions {
  // The toon threshold and the acceptable ratio range are the problem's (LightProblem::toon(),
  // lib/toon/toon_params.h): defined once, not repeated here.
  LightSolver solver = LightSolver::kCeres;
  SegmentWeight weight = SegmentWeight::kConstant;  // --weight constant|area (thesis §5.0.3)
  // Scene scale: the light moves in units of the scene's bounding radius around its center.
  // radius <= 0: the bounding box of the G-buffer's covered positions (LightProblem).
  double scene_radius = 0;
  Eigen::Vector3d scene_center = Eigen::Vector3d::Zero();  // used only when scene_radius > 0
  // Starting light (the artist's choice, views file `light`); unset: the center eye (§5.0.3).
  std::optional<Eigen::Vector3d> start_light;
  unsigned seed = 1;  // random, anneal

  int random_iterations = 256;  // Listing 4.1 cap
  double random_box = 4.0;  // light sampled uniformly in center ± random_box·radius (per axis)
  int anneal_iterations = 256;  // Listing 4.2 cap
  double anneal_step = 1.0;     // initial step s, in scene radii; ×0.95 on every accepted move
  int thesis_iterations = 64;   // §5.0.2: 64 steps of radius/8 · (31/32)^i
  double thesis_step = 0.125;
  double thesis_decay = 31.0 / 32.0;
  // Return the best iterate (most segments in range, then smallest weighted distance) rather
  // than the last one; findings.md: the thesis walk never settles, its last iterate is often
  // much worse than its best. Applies to every solver; the last iterate is reported too.
  bool return_best = true;

  // ceres: LM is local, the bright fraction is not convex in the light position. Before LM,
  // a scan of the hard rule over lights rotated away from the start direction by each angle
  // (degrees) at `ceres_seed_azimuths` azimuths (about the camera's up), at each distance
  // factor × the start's distance from the center, picks the start of LM (the start itself is
  // a candidate). Empty angles: no scan.
  std::vector<double> ceres_seed_angles_deg = {30.0, 60.0};
  int ceres_seed_azimuths = 8;
  std::vector<double> ceres_seed_distances = {1.0, 0.6};
  // ceres: the sigmoid width shrinks over the outer rounds toward the hard step.
  std::vector<double> ceres_widths = {0.3, 0.15, 0.075, 0.035, 0.015};
  int ceres_iterations = 12;       // LM iterations per outer round
  double ceres_saturation = 0.05;  // residual ρ(d) = d/√(1+(d/c)²) saturates at c (0: off)
  double ceres_margin = 0.15;      // aim for the range shrunk by this share of its width per side
  double prior_weight = 0.005;  // weight of |dir(light) − dir(start)|² (directions from center)
  double min_distance = 1.0;    // soft lower bound on |light − center|, scene radii (0: off)
};

struct LightSegmentResult {
  std::int64_t pixels = 0;
  double ratio_initial = 0;
  double ratio = 0;
};

struct LightSolution {
  std::string solver;
  Eigen::Vector3d light_initial = Eigen::Vector3d::Zero();
  Eigen::Vector3d light = Eigen::Vector3d::Zero();       // returned (best unless !return_best)
  Eigen::Vector3d light_last = Eigen::Vector3d::Zero();  // the solver's last iterate
  int iterations = 0;   // solver iterations (ceres: LM iterations over all rounds)
  int evaluations = 0;  // passes over the cached pixels (hard and smooth)
  std::vector<LightSegmentResult> segments;
  double in_range_initial = 0;  // fraction of segments in range at light_initial
  double in_range = 0;          // ... at light
  double in_range_last = 0;     // ... at light_last
  // Convergence trace (thesis Fig. 5.8): trace[i][s] = hard ratio of segment s at iterate i,
  // trace[0] = the start; trace_light[i] the light there.
  std::vector<std::vector<double>> trace;
  std::vector<Eigen::Vector3d> trace_light;
};

// Checks option values; returns an empty string when valid, else what is wrong.
std::string ValidateLightOptions(const LightOptions& options);

// One keyframe. Precondition: ValidateLightOptions(options) is empty.
LightSolution OptimizeLight(const LightProblem& problem, const LightOptions& options);

// A keyframe's camera: rotation rows are the camera's right, up and backward axes in world
// space (world → camera), eye the camera position. Build it with CameraFrame::LookAt.
struct CameraFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  static CameraFrame LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                            const Eigen::Vector3d& up);
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& world) const { return rotation * (world - eye); }
};

// Several keyframes: problems[k], frames[k], options[k] (each keyframe's own start light
// and scene scale; the solver name and coherent weight are taken from options[0]).
// coherent_weight == 0 or solver != "ceres": each keyframe is solved alone.
// coherent_weight W > 0 with "ceres": one joint LM problem adds W·|c_k − c_{k+1}|² where
// c_k is keyframe k's light in its own camera frame, divided by the scene radius.
std::vector<LightSolution> OptimizeLightKeyframes(const std::vector<const LightProblem*>& problems,
                                                  const std::vector<CameraFrame>& frames,
                                                  const std::vector<LightOptions>& options,
                                                  double coherent_weight);

}  // namespace st
