#include "pipeline/analyze_mesh.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <utility>

#include "core/parallel.h"
#include "core/reuse_large_heap_blocks.h"
#include "depth/harmonic_depth.h"
#include "gbuffer/render_gbuffer.h"
#include "gltf/read_gltf.h"
#include "lines/view_dependent_curvature.h"
#include "mesh/subdivide_loop.h"
#include "pipeline/analyze_poses.h"
#include "pipeline/bake_analysis.h"
#include "pipeline/draw_eye_lines.h"
#include "segment/segment_anchors.h"

namespace st {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// Step 1: load + repair, subdivide, bounds; the views file (validated before the expensive
// stages, so a typo fails fast).
Status LoadStep(const std::filesystem::path& mesh_path, const std::filesystem::path& views_path,
                const AnalysisOptions& o, int only_keyframe, MeshAnalysis& a) {
  const auto t0 = Clock::now();
  {
    Result<LoadedInput> in = LoadInput(mesh_path, o.load);
    if (!in.ok()) return in.status();
    a.loaded = std::move(in->loaded);
    a.gltf = std::move(in->gltf);
    a.gltf_ranges = std::move(in->ranges);
    a.albedo = std::move(in->albedo);
  }
  if (a.gltf && o.subdivide > 0 && !IsGltfPath(mesh_path)) {
    // An OBJ's UVs and material (gltf_from_obj.h) belong to its own vertices.
    a.gltf.reset();
    a.gltf_ranges.clear();
    a.albedo.reset();
    a.loaded.read_info.notes.push_back(
        "texture coordinates and material not carried: --subdivide makes new vertices");
  }
  if (a.gltf && o.subdivide > 0)
    return InvalidInput(mesh_path.string() +
                        ": --subdivide is not available for glTF input: the asset's own vertices "
                        "carry the results (drop --subdivide)");
  // Without --subdivide the repaired mesh is the processed one: moved, not copied (issue 20,
  // memory: a second copy of a 369k-triangle mesh is 10 MB for the whole run).
  if (o.subdivide > 0)
    a.mesh = SubdivideLoop(a.loaded.mesh, o.subdivide);
  else
    a.mesh = std::exchange(a.loaded.mesh, Mesh{});
  a.bounds = ComputeBounds(a.mesh);
  a.timings.load = Seconds(t0);
  if (views_path.empty()) {
    a.views = DefaultViews(a.bounds);
  } else {
    Result<Views> v = LoadViews(views_path, a.bounds);
    if (!v.ok()) return v.status();
    a.views = std::move(*v);
  }
  if (only_keyframe >= static_cast<int>(a.views.keyframes.size())) {
    return Status{Code::kUsage,
                  "--keyframe " + std::to_string(only_keyframe) + " is out of range: " +
                      (views_path.empty() ? std::string("the default views") : views_path.string()) +
                      " has " + std::to_string(a.views.keyframes.size()) +
                      " keyframe(s), numbered from 0"};
  }
  return Status::Ok();
}

// Whether the keyframes need their stereo eyes (the matcher report, the acceptance rule).
bool NeedsEyes(const AnalysisOptions& o) {
  return o.matcher || o.objective.objective == LightObjective::kDepth;
}

// Without AnalysisOptions::keep_images, once the segmentation and the toon evaluator are made:
// no per-pixel array of the centre G-buffer is read again (the lines' adaptive threshold reads
// the evaluator's exact copy of its depth, ToonEvaluator::depth()), so all of them (39 MB at
// 1024²) go before the eye renders instead of living through the light, depth and matcher
// stages, where a keyframe's peak is (issue 20, memory). Sizes and matrices stay.
void KeepCenterSizesOnly(GBuffer& g) {
  std::vector<float>().swap(g.depth);
  std::vector<Eigen::Vector3f>().swap(g.position);
  std::vector<Eigen::Vector3f>().swap(g.normal);
  std::vector<float>().swap(g.k_smooth);
  std::vector<std::int32_t>().swap(g.triangle);
  std::vector<std::uint8_t>().swap(g.back_facing);
}

// Step 2, per keyframe: stereo rig, center-eye G-buffer, segments, and the keyframe's toon
// evaluator (built once; every later measurement of the keyframe uses it); the left/right
// eyes when needed (their render counts as matcher time).
Status ViewStep(const AnalysisOptions& o, const std::vector<std::size_t>& views,
                GBufferRenderer& renderer, const ProgressFn& progress, MeshAnalysis& a) {
  const double aspect = static_cast<double>(o.width) / o.height;
  for (const std::size_t k : views) {
    KeyframeAnalysis ka;
    ka.keyframe = a.views.keyframes[k];
    ka.rig = MakeStereoRig(a.views, k, a.bounds);
    ka.toon_aggressiveness = o.toon.aggressiveness;
    ka.center = ka.rig.View(Eye::kCenter, aspect);
    auto t0 = Clock::now();
    if (progress) progress("gbuffer", static_cast<int>(k));
    Result<GBuffer> g = renderer.Render(ka.center, o.width, o.height);
    if (!g.ok()) return g.status();
    ka.gbuffer = std::move(*g);
    a.timings.gbuffer += Seconds(t0);
    t0 = Clock::now();
    if (progress) progress("segments", static_cast<int>(k));
    ka.segments = o.segment_by_depth_only ? SegmentGBuffer(ka.gbuffer, o.segment)
                                          : SegmentGBuffer(ka.gbuffer, o.segment, a.mesh.triangles);
    ka.segment_anchors = SegmentAnchors(ka.segments);
    // The model colour (issue 21, albedo_image.h): toon images and texture-edge features.
    AlbedoImage albedo;
    if (a.albedo && a.albedo->triangle_count() == a.mesh.triangle_count())
      albedo = ComputeAlbedoImage(a.mesh, ka.gbuffer, *a.albedo);
    ka.toon = std::make_shared<const ToonEvaluator>(a.mesh, ka.gbuffer, ka.segments, o.toon,
                                                    albedo.empty() ? nullptr : &albedo);
    if (!o.keep_images) KeepCenterSizesOnly(ka.gbuffer);
    a.timings.segments += Seconds(t0);
    if (NeedsEyes(o) && o.last_stage != "segments") {
      t0 = Clock::now();
      Result<StereoEyes> eyes =
          RenderStereoEyes(renderer, ka.rig, o.width, o.height, a.mesh, o.toon, a.albedo.get());
      if (!eyes.ok()) return eyes.status();
      ka.eyes = std::make_shared<const StereoEyes>(std::move(*eyes));
      a.timings.matcher += Seconds(t0);
    }
    a.keyframes.push_back(std::move(ka));
  }
  return Status::Ok();
}

// What the lines need of the mesh alone (rtsc's feature size is a property of the mesh): the
// feature size computed once, when the first keyframe needs it; the edges (17 MB at 369k
// triangles) built for each group of keyframes when its first line base is made and freed
// after its last one, so that they are not alive during the next group's depth solver and
// depth stage (issue 20, memory).
struct LinesInput {
  MeshEdges edges;
  double feature_size = 0;
};

// What the lines need of one keyframe before its light is known (issue 23), from the view and
// curvature records only: the view-dependent curvature, the contours and borders, the
// apparent ridges at the uniform threshold, and the lines every light's bake draws (the
// uniform ridges' strokes — the depth-adaptive threshold only lowers the threshold — with the
// contours and borders), which the depth objective counts as features.
struct KeyframeLineBase {
  ViewDependentCurvature vdc;
  ContourLines contours;
  std::size_t ridge_segments_uniform = 0;
  KeyframeLines features;
};

// The lines stage's light-dependent part: the depth-adaptive threshold of a final image's
// nearest-feature field, the apparent ridges with it and their strokes.
struct FieldLines {
  AdaptiveThreshold threshold;
  ApparentRidges ridges;
  StrokeSet strokes;
};

StrokeSet Strokes(const AnalysisOptions& o, const KeyframeAnalysis& ka,
                  std::span<const RidgeSegment> segments) {
  StrokeOptions so = o.strokes;
  so.view_projection = ka.center.projection * ka.center.view;
  so.width = o.width;
  so.height = o.height;
  return ClusterStrokes(segments, so);
}

// Step 2b, per keyframe (before the light when the depth objective counts lines, else in the
// lines step): the keyframe's KeyframeLineBase.
KeyframeLineBase LineBaseStep(const AnalysisOptions& o, const MeshAnalysis& a,
                              const LinesInput& in, const KeyframeAnalysis& ka) {
  KeyframeLineBase b;
  b.vdc = ComputeViewDependentCurvature(a.mesh, a.curvature, ka.center.position);
  RidgeOptions ro = o.ridges;
  ro.feature_size = in.feature_size;
  ro.vertex_threshold.clear();
  const ApparentRidges uniform = FindApparentRidges(a.mesh, a.curvature, b.vdc, ro);
  b.ridge_segments_uniform = uniform.segments.size();
  b.contours = FindContours(a.mesh, in.edges, ka.center.position);
  b.features = BakedKeyframeLines(Strokes(o, ka, uniform.segments), b.contours, a.mesh);
  return b;
}

// The lines of a final image whose nearest-feature field is `field` (the lines step's for
// the chosen light; the depth objective's for each candidate it tests).
FieldLines LinesAtField(const AnalysisOptions& o, const MeshAnalysis& a, const LinesInput& in,
                        const KeyframeLineBase& b, const KeyframeAnalysis& ka,
                        const DepthErrorField& field) {
  FieldLines out;
  AdaptiveThresholdOptions ao = o.adaptive;
  ao.threshold = o.ridges.threshold;
  out.threshold = ComputeAdaptiveThreshold(a.mesh, field, ka.toon->depth(), ka.toon->object(),
                                           ka.center.view, ka.center.projection, ao);
  RidgeOptions ro = o.ridges;
  ro.feature_size = in.feature_size;
  ro.vertex_threshold = out.threshold.vertex_threshold;
  out.ridges = FindApparentRidges(a.mesh, a.curvature, b.vdc, ro);
  out.strokes = Strokes(o, ka, out.ridges.segments);
  return out;
}

// Step 3: the ratio light solver, one problem per keyframe of the group (a.keyframes from
// `first` on), alone or jointly (coherent).
void LightStep(const AnalysisOptions& o, std::size_t first, std::vector<LightProblem>& problems,
               MeshAnalysis& a) {
  const auto t0 = Clock::now();
  problems.reserve(a.keyframes.size() - first);
  std::vector<const LightProblem*> ptrs;
  std::vector<CameraFrame> frames;
  std::vector<LightOptions> opts;
  for (std::size_t k = first; k < a.keyframes.size(); ++k) {
    const KeyframeAnalysis& ka = a.keyframes[k];
    problems.emplace_back(*ka.toon);
    LightOptions lo = o.light;
    lo.start_light = ka.keyframe.light;
    lo.scene_radius = a.bounds.radius();
    lo.scene_center = a.bounds.center();
    opts.push_back(lo);
    frames.push_back(CameraFrame::LookAt(ka.rig.center.eye, ka.keyframe.target, ka.rig.center.up));
  }
  for (auto& p : problems) ptrs.push_back(&p);
  std::vector<LightSolution> sol = OptimizeLightKeyframes(ptrs, frames, opts, o.coherent_weight);
  for (std::size_t k = 0; k < sol.size(); ++k) a.keyframes[first + k].light = std::move(sol[k]);
  a.timings.light += Seconds(t0);
}

// Step 4 (--objective depth|both): the depth solver from each keyframe's ratio solution, on
// the keyframe's evaluator (optimize_light_depth.h). Its record is handed forward as is.
void DepthObjectiveStep(const AnalysisOptions& o, std::size_t first,
                        const std::vector<LightProblem>& problems, const LinesInput& in,
                        const std::vector<std::optional<KeyframeLineBase>>& bases,
                        const ProgressFn& progress,
                        MeshAnalysis& a) {
  const auto t0 = Clock::now();
  for (std::size_t k = first; k < a.keyframes.size(); ++k) {
    if (progress) progress("light_depth", static_cast<int>(k));
    KeyframeAnalysis& ka = a.keyframes[k];
    DepthLightProblem dp;
    dp.mesh = &a.mesh;
    dp.light_problem = &problems[k - first];
    dp.center = ka.center;
    dp.camera_up = ka.rig.center.up;
    dp.scene_center = a.bounds.center();
    dp.scene_radius = a.bounds.radius();
    dp.weight = o.light.weight;
    dp.offsets = o.offsets;
    dp.offset = o.offset;
    dp.offset_mesh = a.offset_mesh;
    dp.eyes = ka.eyes.get();
    dp.matcher = o.matcher_options;
    // The keyframe's lines (issue 23, optimize_light_depth.h): the light-independent ones as
    // features, and each candidate's own lines for the acceptance's matcher test.
    const KeyframeLineBase& b = *bases[k - first];
    const KeyframeLines& f = b.features;
    if (o.objective.line_features)
      for (const BakedPolylines* p : {&f.strokes, &f.contours, &f.borders})
        dp.line_features.push_back({p->points, p->offsets});
    if (ka.eyes) {
      dp.eye_lines = [&o, &a, &in, &b, &ka](const DepthErrorField& field) {
        const FieldLines l = LinesAtField(o, a, in, b, ka, field);
        return DrawEyeLines(*ka.eyes, BakedKeyframeLines(l.strokes, b.contours, a.mesh));
      };
    }
    ka.refinement = OptimizeLightForDepth(dp, ka.light, OffsetResult{}, o.objective);
    // Its matches' cost volumes are freed into the heap, which keeps up to 64 MiB of them for
    // the next match (core/reuse_large_heap_blocks.h): returned here, so that the later stages'
    // records do not add to them (the peak RSS of a bake). (Returning the earlier stages' free
    // pages before the objective too cost ≈ 12k faults in its setup and check for ≈ 2 MB of
    // the check's peak: not done.)
    ReturnFreeHeapPages();
  }
  a.timings.light_depth += Seconds(t0);
}

// Step 5: per-vertex shading offsets at each keyframe's light (reused from the depth
// objective when it computed them for the chosen light).
void OffsetsStep(const AnalysisOptions& o, std::size_t first, const ProgressFn& progress,
                 MeshAnalysis& a) {
  const auto t0 = Clock::now();
  for (std::size_t k = first; k < a.keyframes.size() && o.offsets; ++k) {
    if (progress) progress("offsets", static_cast<int>(k));
    KeyframeAnalysis& ka = a.keyframes[k];
    if (ka.refinement &&
        ka.refinement->best().offset_result.offset.size() == a.mesh.vertex_count()) {
      ka.offsets = ka.refinement->best().offset_result;  // computed by the refinement
      continue;
    }
    ka.offsets =
        ComputeOffsets(PrepareOffsets(a.mesh, *ka.toon, ka.center, o.offset, a.offset_mesh),
                       ka.final_light().light);
  }
  a.timings.offsets += Seconds(t0);
}

// The depth objective's start without offsets when its matcher numbers were measured (it is
// the report's initial shading: the initial light without offsets), else null.
const DepthCandidate* MatchedPlainStart(const KeyframeAnalysis& ka) {
  if (!ka.refinement || ka.refinement->start_plain < 0) return nullptr;
  const DepthCandidate& c = ka.refinement->candidates[ka.refinement->start_plain];
  return c.matched ? &c : nullptr;
}

// Step 6, per keyframe: both perceived-depth metrics of the initial light, the solved light
// and the solved light + offsets (handed forward from the depth solver's record when it ran);
// the final image's nearest-feature field for the lines. Then DepthMatcherStep: the
// stereo-matcher model of the same three shadings on the view stage's eyes
// (match_toon_stereo.h; the solved light + offsets handed forward from the acceptance rule
// when it matched them).
void DepthStep(const AnalysisOptions& o, KeyframeAnalysis& ka) {
  const ToonEvaluator& ev = *ka.toon;
  const DepthCandidate* s0 = MatchedPlainStart(ka);
  // The initial light's own field, for its own lines in the lines matcher (LinesStep).
  const bool initial_lines = o.matcher && ka.eyes && !(s0 && s0->matched_lines);
  DepthScratch keep_initial;
  keep_initial.field = initial_lines ? &ka.depth_field_initial : nullptr;
  keep_initial.field_without_nearest = true;  // (the lines read its error only)
  const std::span<const double> offsets =
      o.offsets ? std::span<const double>(ka.offsets.offset) : std::span<const double>();
  const double aggr = o.offsets ? ka.final_aggressiveness() : 0.0;
  const LightSolution& l = ka.final_light();
  if (ka.refinement) {
    // The depth solver measured these lights on this evaluator already: its record's
    // numbers and field are handed forward, not re-measured.
    DepthLightSolution& r = *ka.refinement;
    ka.depth_initial = r.candidates[0].plain;
    if (initial_lines) ev.Depth(l.light_initial, {}, 0.0, keep_initial);
    ka.depth_light = r.best().plain;
    ka.depth_offsets = r.best().offsets_unlined;  // without lines, as the report's meaning
    ka.depth_field = std::move(r.field);  // handed forward: the record's copy is not read again
  } else {
    DepthScratch keep;
    keep.field = &ka.depth_field;
    keep.field_without_nearest = true;
    ka.depth_initial = ev.Depth(l.light_initial, {}, 0.0, keep_initial);
    ka.depth_light = ev.Depth(l.light, {}, 0.0, o.offsets ? DepthScratch{} : keep);
    ka.depth_offsets = o.offsets ? ev.Depth(l.light, offsets, aggr, keep) : ka.depth_light;
  }
}

// Step 6's stereo-matcher model, per keyframe (report-only: no later stage reads it, so the
// bake's last keyframe may run it beside the encode, MeasurePendingReportMetrics).
void DepthMatcherStep(const AnalysisOptions& o, MeshAnalysis& a, KeyframeAnalysis& ka) {
  if (!o.matcher || !ka.eyes) return;
  const auto tm = Clock::now();
  const DepthCandidate* s0 = MatchedPlainStart(ka);
  const std::span<const double> offsets =
      o.offsets ? std::span<const double>(ka.offsets.offset) : std::span<const double>();
  const double aggr = o.offsets ? ka.final_aggressiveness() : 0.0;
  const LightSolution& l = ka.final_light();
  const bool given = ka.refinement && ka.refinement->best().matched;
  // Handed forward from the depth objective where it matched them: the chosen shading, and
  // the initial light without offsets (its start without offsets), which is also the solved
  // light without offsets when the solver kept the initial light (the same images).
  const bool light_given = s0 && l.light == l.light_initial;
  std::vector<MatcherShading> shadings;
  if (!light_given) shadings.push_back({l.light, {}, 0.0});
  if (!s0) shadings.push_back({l.light_initial, {}, 0.0});
  if (o.offsets && !given) shadings.push_back({l.light, offsets, aggr});
  const std::vector<StereoMatchScore> m =
      shadings.empty() ? std::vector<StereoMatchScore>{}
                       : MatchToonStereo(*ka.eyes, shadings, o.matcher_options);
  ka.matcher_light = light_given ? s0->matcher : m[0];
  ka.matcher_initial = s0 ? s0->matcher : m[1];
  ka.matcher_offsets = given       ? ka.refinement->best().matcher
                       : o.offsets ? m.back()
                                   : ka.matcher_light;
  a.timings.matcher += Seconds(tm);
}

// Step 8, per keyframe (with the matcher): the keyframe's baked lines drawn into both eyes
// (draw_eye_lines.h) and the three shadings of the depth stage matched again on the lined
// images (`depth_matcher_lines*`).
void LinesMatcherStep(const AnalysisOptions& o, const MeshAnalysis& a, KeyframeAnalysis& ka) {
  const Mesh& surface = ka.posed_mesh ? *ka.posed_mesh : a.mesh;
  const EyeLineMasks lines = DrawEyeLines(*ka.eyes, BakedKeyframeLines(ka, surface));
  ka.line_pixels_left =
      static_cast<std::size_t>(std::count(lines.left.begin(), lines.left.end(), 1));
  ka.line_pixels_right =
      static_cast<std::size_t>(std::count(lines.right.begin(), lines.right.end(), 1));
  const LightSolution& l = ka.final_light();
  std::vector<MatcherShading> shadings = {{l.light, {}, 0.0}};
  const MatcherShading final_image{l.light, ka.offsets.offset, ka.final_aggressiveness()};
  // The acceptance rule matched the chosen shading with its own lines already: handed
  // forward when those are these lines (the same images give the same score).
  DepthCandidate* chosen =
      ka.refinement ? &ka.refinement->candidates[ka.refinement->chosen] : nullptr;
  const bool given = o.offsets && chosen != nullptr && chosen->matched_lines &&
                     SameToonImages(final_image,
                                    {chosen->light, chosen->offset_result.offset,
                                     chosen->aggressiveness, &chosen->eye_lines},
                                    &lines);
  if (o.offsets && !given) shadings.push_back(final_image);
  // The initial light with its OWN lines (the lines its bake would draw): handed forward from
  // the depth objective's start without offsets, else drawn from LinesStep's strokes_initial.
  const DepthCandidate* s0 = MatchedPlainStart(ka);
  const bool initial_given = s0 && s0->matched_lines;
  EyeLineMasks initial_lines;
  if (!initial_given && ka.strokes_initial)
    initial_lines = DrawEyeLines(*ka.eyes, BakedKeyframeLines(*ka.strokes_initial, ka.contours,
                                                              surface));
  if (!initial_given)
    shadings.push_back({l.light_initial, {}, 0.0, ka.strokes_initial ? &initial_lines : nullptr});
  const std::vector<StereoMatchScore> m =
      MatchToonStereo(*ka.eyes, shadings, o.matcher_options, &lines);
  ka.matcher_lines_light = m[0];
  ka.matcher_lines_offsets = given ? chosen->matcher_lines : o.offsets ? m[1] : m[0];
  ka.matcher_lines_initial = initial_given ? s0->matcher_lines : m.back();
  ka.strokes_initial.reset();
  if (chosen != nullptr) chosen->eye_lines = EyeLineMasks{};  // read: freed with the eyes
}

// After the lines step, without AnalysisOptions::keep_images: the centre view's image-sized
// records go (the bake stores per-vertex and per-segment results only). The eyes stay for the
// lines matcher, which reads nothing of the centre view: its SGBM buffers (≈ 28 MB per
// matching thread) then no longer coincide with the centre G-buffer, evaluator and fields
// (issue 20, memory).
// With them the segmentation's label image (the report and the bake read its sizes only) and
// the per-vertex offsets of the depth solver's candidates that were not chosen (their numbers
// stay; the chosen one's offsets are the keyframe's): what a finished keyframe keeps no longer
// grows the next keyframe's peak.
void ReleaseCenterImages(KeyframeAnalysis& ka) {
  ka.toon.reset();
  ka.gbuffer = GBuffer{};
  ka.depth_field = DepthErrorField{};
  std::vector<std::int32_t>().swap(ka.segments.label);
  if (!ka.refinement) return;
  ka.refinement->field = DepthErrorField{};
  for (std::size_t c = 0; c < ka.refinement->candidates.size(); ++c) {
    if (static_cast<int>(c) == ka.refinement->chosen) continue;
    OffsetResult& r = ka.refinement->candidates[c].offset_result;
    std::vector<double>().swap(r.offset);
    std::vector<std::int32_t>().swap(r.segment);
    ka.refinement->candidates[c].eye_lines = EyeLineMasks{};
  }
}

// Step 8 and the end of the keyframe's image-sized records: the lines matcher (with the
// matcher on), then the eyes, whose memory is freed before the next keyframe (measured).
void LinesMatcherAndRelease(const AnalysisOptions& o, MeshAnalysis& a, KeyframeAnalysis& ka) {
  if (o.matcher && ka.eyes) {
    const auto t0 = Clock::now();
    LinesMatcherStep(o, a, ka);
    a.timings.matcher_lines += Seconds(t0);
  }
  ka.eyes.reset();
}

// Step 7, per keyframe: depth-adaptive ridge threshold of the final image's field, apparent
// ridges, strokes (LinesAtField); contours and borders from the keyframe's line base.
void LinesStep(const AnalysisOptions& o, const MeshAnalysis& a, const LinesInput& in,
               KeyframeLineBase&& b, KeyframeAnalysis& ka) {
  ka.feature_size = in.feature_size;
  if (!ka.depth_field_initial.error.empty()) {  // the initial light's own lines (DepthStep)
    ka.strokes_initial = LinesAtField(o, a, in, b, ka, ka.depth_field_initial).strokes;
    ka.depth_field_initial = DepthErrorField{};
  }
  FieldLines l = LinesAtField(o, a, in, b, ka, ka.depth_field);
  ka.ridge_threshold = std::move(l.threshold);
  ka.ridge_segments_uniform = b.ridge_segments_uniform;
  ka.ridges = std::move(l.ridges);
  ka.contours = std::move(b.contours);
  ka.strokes = std::move(l.strokes);
}

// The keyframes (indices into the views) analysed together, group after group. Keyframes are
// independent unless their lights are solved jointly (--coherent): then one group holds them
// all, since the joint problem needs every keyframe's evaluator at once. Otherwise each
// keyframe is its own group, so that its image-sized records (G-buffer, evaluator, eyes,
// depth fields) are released before the next one's are made and the peak memory does not grow
// with the keyframe count (issue 20). The results are the same either way.
std::vector<std::vector<std::size_t>> KeyframeGroups(const AnalysisOptions& o, int only_keyframe,
                                                     const Views& views) {
  std::vector<std::size_t> all;
  for (std::size_t k = 0; k < views.keyframes.size(); ++k)
    if (only_keyframe < 0 || static_cast<int>(k) == only_keyframe) all.push_back(k);
  if (o.coherent_weight > 0 || all.size() <= 1) return {all};
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t k : all) groups.push_back({k});
  return groups;
}

// Steps 2–8 for one group of keyframes, appended to a.keyframes; stops after
// AnalysisOptions::last_stage.
// defer_last: the report-only stereo-matcher measures of the group's last keyframe are left
// for MeasurePendingReportMetrics (AnalysisOptions::defer_report_metrics).
Status AnalyzeGroup(const AnalysisOptions& o, const std::vector<std::size_t>& views,
                    GBufferRenderer& renderer, const ProgressFn& progress,
                    std::optional<LinesInput>& lines, bool defer_last, MeshAnalysis& a) {
  const std::size_t first = a.keyframes.size();
  if (Status s = ViewStep(o, views, renderer, progress, a); !s.ok()) return s;
  // The view stage made the group's full-size renders (centre and eyes; the depth solver and
  // the depth stage render nothing): the renderer's framebuffer and read-back buffer (67 MB at
  // 1024²) are freed for the rest of it (issue 20, memory); the next group's view stage makes
  // them again.
  renderer.ReleaseBuffers();
  if (o.last_stage == "segments") return Status::Ok();

  bool edges_built = false;  // this group's (LinesInput)
  auto ensure_lines_input = [&] {
    if (!lines) {
      lines.emplace();
      lines->feature_size = o.ridges.feature_size > 0 ? o.ridges.feature_size
                                                      : DefaultFeatureSize(a.mesh, a.curvature);
    }
    if (!edges_built) lines->edges = BuildMeshEdges(a.mesh), edges_built = true;
  };
  // The keyframes' line bases (KeyframeLineBase), made before the light when the depth
  // objective runs (its acceptance draws each candidate's lines; timed as lines), else in the
  // lines step.
  std::vector<std::optional<KeyframeLineBase>> bases(a.keyframes.size() - first);
  auto ensure_base = [&](std::size_t k) {
    if (bases[k - first]) return;
    ensure_lines_input();
    bases[k - first] = LineBaseStep(o, a, *lines, a.keyframes[k]);
  };
  if (progress) progress("light", -1);
  std::vector<LightProblem> problems;
  LightStep(o, first, problems, a);
  if (o.objective.objective != LightObjective::kRatio) {
    const auto t0 = Clock::now();
    for (std::size_t k = first; k < a.keyframes.size(); ++k) ensure_base(k);
    // The edges were for the contours, all made now: not alive through the depth stages.
    lines->edges = MeshEdges{};
    a.timings.lines += Seconds(t0);
    DepthObjectiveStep(o, first, problems, *lines, bases, progress, a);
  }
  if (o.last_stage == "light") return Status::Ok();

  OffsetsStep(o, first, progress, a);
  if (o.last_stage == "offsets") return Status::Ok();

  for (std::size_t k = first; k < a.keyframes.size(); ++k) {
    const bool defer = defer_last && k + 1 == a.keyframes.size() && o.matcher &&
                       a.keyframes[k].eyes != nullptr;
    auto t0 = Clock::now();
    if (progress) progress("depth", static_cast<int>(k));
    DepthStep(o, a.keyframes[k]);
    if (!defer) DepthMatcherStep(o, a, a.keyframes[k]);
    a.timings.depth += Seconds(t0);
    t0 = Clock::now();
    if (progress) progress("lines", static_cast<int>(k));
    ensure_base(k);
    LinesStep(o, a, *lines, std::move(*bases[k - first]), a.keyframes[k]);
    bases[k - first].reset();
    if (k + 1 == a.keyframes.size()) lines->edges = MeshEdges{};  // (if still alive)
    if (!o.keep_images) ReleaseCenterImages(a.keyframes[k]);
    a.timings.lines += Seconds(t0);
    if (defer) {
      a.keyframes[k].report_metrics_pending = true;  // eyes kept for them
      continue;
    }
    if (progress && o.matcher && a.keyframes[k].eyes)
      progress("matcher_lines", static_cast<int>(k));
    LinesMatcherAndRelease(o, a, a.keyframes[k]);
  }
  return Status::Ok();
}

}  // namespace

std::string ValidateAnalysisOptions(const AnalysisOptions& o) {
  if (o.subdivide < 0 || o.subdivide > 6) return "--subdivide must be between 0 and 6";
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    return "--size must be between 16x16 and 8192x8192";
  if (o.curvature.smooth_iterations < 0) return "--smooth-iterations must be >= 0";
  if (o.segment.min_segment_pixels < 1) return "--min-segment-pixels must be >= 1";
  if (std::string e = ValidateToonParams(o.toon); !e.empty()) return e;
  if (std::string e = ValidateLightOptions(o.light); !e.empty()) return e;
  if (std::string e = ValidateOffsetOptions(o.offset); !e.empty()) return e;
  if (!(o.coherent_weight >= 0)) return "--coherent must be >= 0";
  if (std::string e = ValidateDepthObjectiveOptions(o.objective); !e.empty()) return e;
  if (std::string e = ValidateStereoMatcherOptions(o.matcher_options); !e.empty()) return e;
  if (o.last_stage != "segments" && o.last_stage != "light" && o.last_stage != "offsets" &&
      o.last_stage != "lines")
    return "internal: unknown last stage '" + o.last_stage + "'";
  return {};
}

Result<MeshAnalysis> AnalyzeMesh(const std::filesystem::path& mesh_path,
                                 const std::filesystem::path& views_path, const AnalysisOptions& o,
                                 int only_keyframe, const ProgressFn& progress) {
  auto report = [&](const char* stage, int k) {
    if (progress) progress(stage, k);
  };
  MeshAnalysis a;
  // The GL set-up that does not depend on the mesh (libOSMesa, context, G-buffer program and
  // its JIT: ≈ 0.2 s of serial work) runs on a second thread beside load and curvature when
  // the user allows two (stage overlap, issue 20); with one thread it is done where the
  // renderer is created. Waited for before the first GL call here (and by the destructor on
  // every early return). Same bytes either way.
  std::future<Status> gl_ready;
  if (ThreadCount() > 1) gl_ready = WarmUpGBufferRenderer();
  auto wait_for_gl = [&] {
    if (gl_ready.valid()) gl_ready.wait();
  };
  report("load", -1);
  if (Status s = LoadStep(mesh_path, views_path, o, only_keyframe, a); !s.ok()) return s;
  // Keyframes that name an animation (issue 22): each analysed on its own pose.
  {
    Result<std::vector<KeyframePose>> poses =
        ResolveKeyframePoses(&a, views_path.empty() ? std::string("views") : views_path.string());
    if (!poses.ok()) return poses.status();
    if (AnyAnimated(*poses)) {
      if (only_keyframe < 0) {
        wait_for_gl();  // its analyses render on this thread
        return AnalyzePoses(std::move(a), *poses, mesh_path, views_path, o, progress);
      }
      if (Status s = PoseAnalysisInput(&a, (*poses)[only_keyframe], views_path, o); !s.ok())
        return s;
    }
  }

  auto t0 = Clock::now();
  // The offsets' per-mesh record (numbering and vertex graph: compute_offsets.h), once for
  // every keyframe; timed as offsets.
  if (o.offsets && o.last_stage != "segments") {
    a.offset_mesh = std::make_shared<const OffsetMesh>(PrepareOffsetMesh(a.mesh, o.offset));
    a.timings.offsets += Seconds(t0);
    t0 = Clock::now();
  }
  report("curvature", -1);
  a.curvature = ComputeCurvature(a.mesh, o.curvature);
  a.timings.curvature = Seconds(t0);

  // Counted as G-buffer time: what is left of the GL set-up after the overlap (the whole of
  // it with one thread) and the mesh upload.
  t0 = Clock::now();
  wait_for_gl();
  Result<std::unique_ptr<GBufferRenderer>> renderer =
      GBufferRenderer::Create(a.mesh, a.curvature.normal, a.curvature.K_smooth);
  a.timings.gbuffer += Seconds(t0);
  if (!renderer.ok()) return renderer.status();
  std::optional<LinesInput> lines;
  const std::vector<std::vector<std::size_t>> groups = KeyframeGroups(o, only_keyframe, a.views);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    // The previous group's image-sized records are freed: the heap's free pages go back to the
    // system before this group's are made, so that the free memory the heap keeps for reuse
    // (up to 64 MiB, core/reuse_large_heap_blocks.h) does not add to this group's peak.
    if (g > 0) ReturnFreeHeapPages();
    // Only a whole analysis defers (AnalyzePoses' per-keyframe calls do not: their eyes would
    // all stay alive until the end).
    const bool defer = o.defer_report_metrics && only_keyframe < 0 && g + 1 == groups.size();
    if (Status s = AnalyzeGroup(o, groups[g], **renderer, progress, lines, defer, a); !s.ok())
      return s;
  }
  a.offset_mesh.reset();  // every keyframe's offsets are solved
  return a;
}

bool HasPendingReportMetrics(const MeshAnalysis& a) {
  return std::any_of(a.keyframes.begin(), a.keyframes.end(),
                     [](const KeyframeAnalysis& ka) { return ka.report_metrics_pending; });
}

void MeasurePendingReportMetrics(const AnalysisOptions& o, MeshAnalysis& a) {
  for (KeyframeAnalysis& ka : a.keyframes) {
    if (!ka.report_metrics_pending) continue;
    const auto t0 = Clock::now();
    DepthMatcherStep(o, a, ka);
    a.timings.depth += Seconds(t0);  // the matcher is part of the depth stage
    LinesMatcherAndRelease(o, a, ka);
    ka.report_metrics_pending = false;
  }
}

}  // namespace st
