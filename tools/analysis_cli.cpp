#include "analysis_cli.h"

#include <cstdio>

#include "cli.h"

namespace st::cli {

void AddAnalysisOptions(CLI::App& sub, AnalysisSettings& s) {
  sub.add_option("--views", s.views, "views file (default: one front keyframe, interfaces.md)");
  sub.add_option("--size", s.size, "analysis resolution WxH")->capture_default_str();
  sub.add_option("--ratio", s.ratio, "acceptable bright fraction LO,HI")->capture_default_str();
  sub.add_option("--weight", s.weight, "segment weight: constant | area")->capture_default_str();
  sub.add_option("--solver", s.solver, "light solver: thesis | ceres | anneal | random")
      ->capture_default_str();
  sub.add_option("--objective", s.objective,
                 "what the light optimizes: ratio (segment bright fractions, the thesis) | "
                 "depth (then refine on the harmonic perceived-depth error) | both "
                 "(weighted sum; docs/depth.md)")
      ->capture_default_str();
  sub.add_option("--objective-weight", s.objective_weight,
                 "--objective both: share of the depth term, 0..1")
      ->capture_default_str();
  sub.add_option("--objective-size", s.objective_size,
                 "depth objective: longest side of the reduced evaluation render")
      ->capture_default_str();
  sub.add_option("--objective-evaluations", s.objective_evaluations,
                 "depth objective: cap on reduced-size evaluations per keyframe")
      ->capture_default_str();
  sub.add_option("--objective-line-features", s.objective_line_features,
                 "depth objective: count the drawn lines as features in J and the acceptance "
                 "(on|off; docs/depth.md \"Lines in the objective\")")
      ->capture_default_str();
  sub.add_option("--objective-offsets-test", s.objective_offsets_test,
                 "depth objective: test the start's offsets against none on the stereo matcher "
                 "and start without them where they lose (on|off; docs/depth.md \"No offsets as "
                 "a choice\")")
      ->capture_default_str();
  sub.add_option("--objective-front-bound", s.objective_front_bound,
                 "depth objective: keep a shading only when, at full resolution, it is no worse "
                 "than the front light without offsets on the stereo matcher (without and with "
                 "lines) and the harmonic model (on|off; docs/depth.md \"The front light as a "
                 "bound\")")
      ->capture_default_str();
  sub.add_option("--threshold", s.threshold, "toon threshold on L·N")->capture_default_str();
  sub.add_option("--aggressiveness", s.aggressiveness,
                 "stored default strength of the offsets, 0..1")
      ->capture_default_str();
  sub.add_option("--subdivide", s.subdivide, "Loop subdivision steps before processing")
      ->capture_default_str();
  sub.add_option("--smooth-iterations", s.smooth_iterations, "passes of smoothing of K")
      ->capture_default_str();
  sub.add_option("--areas", s.areas, "curvature weights: trimesh2 or meyer (docs/curvature.md)")
      ->capture_default_str();
  sub.add_flag("--strict", s.strict, "refuse meshes that need repair instead of repairing them");
  sub.add_flag("--no-weld", s.no_weld,
               "analyse vertex records as they are (no welding of coinciding positions at seams)");
  sub.add_option("--weld-tolerance", s.weld_tolerance,
                 "weld vertices closer than this fraction of the bounding-box diagonal "
                 "(default 0: exactly equal positions only)")
      ->capture_default_str();
  sub.add_option("--coherent", s.coherent,
                 "W > 0: solve all keyframes jointly (ceres) with W·|Δlight|² between "
                 "consecutive keyframes in camera frames")
      ->capture_default_str();
  sub.add_option("--seed", s.seed, "seed of the random and anneal solvers")->capture_default_str();
  sub.add_option("--prior-weight", s.prior_weight,
                 "ceres: weight keeping the light direction near the artist's start")
      ->capture_default_str();
  sub.add_flag("--last", s.last, "keep the solver's last iterate instead of its best");
  sub.add_option("--depth-threshold", s.depth_threshold,
                 "segmentation depth-jump threshold, fraction of the depth range")
      ->capture_default_str();
  sub.add_option("--min-segment-pixels", s.min_segment_pixels, "smaller segments are ignored")
      ->capture_default_str();
  sub.add_flag("--depth-only", s.depth_only,
               "segmentation joins pixels by curvature sign and depth only (the thesis' rule), "
               "not through mesh adjacency");
  sub.add_flag("--no-offsets", s.no_offsets, "compute no per-vertex shading offsets");
  sub.add_option("--offset-target", s.offset_target, "nearest | mid end of the ratio range")
      ->capture_default_str();
  sub.add_option("--offset-method", s.offset_method,
                 "solve (screened Poisson) | bleed (the thesis' averaging)")
      ->capture_default_str();
  sub.add_option("--offset-smoothing", s.offset_smoothing, "smoothing radius in edges")
      ->capture_default_str();
  sub.add_option("--offset-borders", s.offset_borders,
                 "adaptive (cut a segment free only where smoothing keeps it out of range) | smooth | "
                 "cut (docs/shading.md)")
      ->capture_default_str();
  sub.add_option("--offset-cut-band", s.offset_cut_band,
                 "rings on each side of a cut border over which the offsets blend (0 = a step on one edge; "
                 "docs/shading.md)")
      ->capture_default_str();
  sub.add_option("--ridge-threshold", s.ridge_threshold,
                 "apparent-ridge threshold (rtsc units, divided by feature size²)")
      ->capture_default_str();
  sub.add_option("--feature-size", s.feature_size, "ridge feature size (0: as rtsc computes it)")
      ->capture_default_str();
  sub.add_option("--adaptive-strength", s.adaptive_strength,
                 "how much the depth error lowers the ridge threshold (0: off)")
      ->capture_default_str();
  sub.add_option("--min-stroke-vertices", s.min_stroke_vertices,
                 "strokes with fewer vertices are removed")
      ->capture_default_str();
  sub.add_option("--join-px", s.join_px,
                 "stroke clustering: join endpoints closer than this many pixels")
      ->capture_default_str();
  sub.add_option("--stroke-smooth", s.stroke_smooth, "Laplacian smoothing passes over strokes")
      ->capture_default_str();
}

Status ToAnalysisOptions(const AnalysisSettings& s, AnalysisOptions* o) {
  if (Status st = ParseSize("--size", s.size, &o->width, &o->height); !st.ok()) return st;
  char tail = 0;
  if (std::sscanf(s.ratio.c_str(), "%lf,%lf%c", &o->toon.ratio_lo, &o->toon.ratio_hi, &tail) != 2)
    return {Code::kUsage, "--ratio '" + s.ratio + "': expected LO,HI (e.g. 0.375,0.625)"};
  if (s.weight == "constant")
    o->light.weight = SegmentWeight::kConstant;
  else if (s.weight == "area")
    o->light.weight = SegmentWeight::kArea;
  else
    return {Code::kUsage, "--weight must be constant or area, got '" + s.weight + "'"};
  if (!ParseLightObjective(s.objective, &o->objective.objective))
    return {Code::kUsage,
            "--objective '" + s.objective + "': expected ratio, depth or both (docs/depth.md)"};
  o->objective.weight = s.objective_weight;
  o->objective.size = s.objective_size;
  o->objective.max_evaluations = s.objective_evaluations;
  o->objective.line_features = s.objective_line_features;
  o->objective.offsets_against_none = s.objective_offsets_test;
  o->objective.front_bound = s.objective_front_bound;
  if (!ParseLightSolver(s.solver, &o->light.solver))
    return {Code::kUsage,
            "--solver '" + s.solver + "': expected thesis, ceres, anneal or random (docs/light.md)"};
  o->toon.threshold = s.threshold;
  o->light.seed = s.seed;
  o->light.prior_weight = s.prior_weight;
  o->light.return_best = !s.last;
  o->toon.aggressiveness = s.aggressiveness;
  o->subdivide = s.subdivide;
  o->curvature.smooth_iterations = s.smooth_iterations;
  if (!ParseCornerAreas(s.areas, o->curvature.areas))
    return Status{Code::kUsage, "--areas '" + s.areas + "': expected trimesh2 or meyer"};
  o->load.repair.strict = s.strict;
  if (!(s.weld_tolerance >= 0 && s.weld_tolerance < 0.1))
    return {Code::kUsage, "--weld-tolerance must be in [0, 0.1)"};
  o->load.weld.enabled = !s.no_weld;
  o->load.weld.tolerance = s.weld_tolerance;
  o->coherent_weight = s.coherent;
  o->segment.depth_threshold = s.depth_threshold;
  o->segment.min_segment_pixels = s.min_segment_pixels;
  o->segment_by_depth_only = s.depth_only;
  o->offsets = !s.no_offsets;
  if (s.offset_target == "nearest")
    o->offset.target = OffsetTarget::kNearest;
  else if (s.offset_target == "mid")
    o->offset.target = OffsetTarget::kMid;
  else
    return {Code::kUsage, "--offset-target must be nearest or mid"};
  if (s.offset_method == "solve")
    o->offset.method = OffsetMethod::kSolve;
  else if (s.offset_method == "bleed")
    o->offset.method = OffsetMethod::kBleed;
  else
    return {Code::kUsage, "--offset-method must be solve or bleed"};
  o->offset.smoothing = s.offset_smoothing;
  if (s.offset_borders == "adaptive")
    o->offset.borders = OffsetBorders::kAdaptive;
  else if (s.offset_borders == "smooth")
    o->offset.borders = OffsetBorders::kSmooth;
  else if (s.offset_borders == "cut")
    o->offset.borders = OffsetBorders::kCut;
  else
    return {Code::kUsage, "--offset-borders must be adaptive, smooth or cut"};
  if (s.offset_cut_band < 0) return {Code::kUsage, "--offset-cut-band must be >= 0 (rings)"};
  o->offset.cut_band = s.offset_cut_band;
  o->ridges.threshold = s.ridge_threshold;
  o->ridges.feature_size = s.feature_size;
  o->adaptive.strength = s.adaptive_strength;
  o->strokes.min_vertices = s.min_stroke_vertices;
  o->strokes.join_distance_px = s.join_px;
  o->strokes.smooth_iterations = s.stroke_smooth;
  if (!(s.join_px >= 0)) return {Code::kUsage, "--join-px must be >= 0"};
  if (s.stroke_smooth < 0) return {Code::kUsage, "--stroke-smooth must be >= 0"};
  if (!(s.ridge_threshold > 0)) return {Code::kUsage, "--ridge-threshold must be > 0"};
  if (s.feature_size < 0) return {Code::kUsage, "--feature-size must be >= 0"};
  if (s.adaptive_strength < 0) return {Code::kUsage, "--adaptive-strength must be >= 0"};
  if (s.min_stroke_vertices < 2) return {Code::kUsage, "--min-stroke-vertices must be >= 2"};
  if (!(s.depth_threshold > 0)) return {Code::kUsage, "--depth-threshold must be > 0"};
  if (std::string e = ValidateAnalysisOptions(*o); !e.empty()) return {Code::kUsage, e};
  return Status::Ok();
}

}  // namespace st::cli
