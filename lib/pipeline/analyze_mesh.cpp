#include "pipeline/analyze_mesh.h"

#include <chrono>

#include "depth/harmonic_depth.h"
#include "depth/toon_image.h"
#include "gbuffer/render_gbuffer.h"
#include "gltf/read_gltf.h"
#include "lines/view_dependent_curvature.h"
#include "mesh/subdivide_loop.h"
#include "pipeline/analyze_poses.h"

namespace st {
namespace {

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

}  // namespace

std::string ValidateAnalysisOptions(const AnalysisOptions& o) {
  if (o.subdivide < 0 || o.subdivide > 6) return "--subdivide must be between 0 and 6";
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    return "--size must be between 16x16 and 8192x8192";
  if (o.curvature.smooth_iterations < 0) return "--smooth-iterations must be >= 0";
  if (std::string e = ValidateLightOptions(o.light); !e.empty()) return e;
  if (std::string e = ValidateOffsetOptions(o.offset); !e.empty()) return e;
  if (!(o.aggressiveness >= 0 && o.aggressiveness <= 1))
    return "--aggressiveness must be in [0, 1]";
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
  auto t0 = std::chrono::steady_clock::now();
  report("load", -1);
  {
    Result<LoadedInput> in = LoadInput(mesh_path, o.load);
    if (!in.ok()) return in.status();
    a.loaded = std::move(in->loaded);
    a.gltf = std::move(in->gltf);
    a.gltf_ranges = std::move(in->ranges);
  }
  if (a.gltf && o.subdivide > 0 && !IsGltfPath(mesh_path)) {
    // An OBJ's UVs and material (gltf_from_obj.h) belong to its own vertices.
    a.gltf.reset();
    a.gltf_ranges.clear();
    a.loaded.read_info.notes.push_back(
        "texture coordinates and material not carried: --subdivide makes new vertices");
  }
  if (a.gltf && o.subdivide > 0)
    return InvalidInput(mesh_path.string() +
                        ": --subdivide is not available for glTF input: the asset's own vertices "
                        "carry the results (drop --subdivide)");
  a.mesh = o.subdivide > 0 ? SubdivideLoop(a.loaded.mesh, o.subdivide) : a.loaded.mesh;
  a.bounds = ComputeBounds(a.mesh);
  a.timings.load = Seconds(t0);

  // The views file is validated before the expensive stages, so a typo fails fast.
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
  // Keyframes that name an animation (issue 22): each analysed on its own pose.
  {
    Result<std::vector<KeyframePose>> poses =
        ResolveKeyframePoses(&a, views_path.empty() ? std::string("views") : views_path.string());
    if (!poses.ok()) return poses.status();
    if (AnyAnimated(*poses)) {
      if (only_keyframe < 0)
        return AnalyzePoses(std::move(a), *poses, mesh_path, views_path, o, progress);
      if (Status s = PoseAnalysisInput(&a, (*poses)[only_keyframe], views_path, o); !s.ok())
        return s;
    }
  }

  t0 = std::chrono::steady_clock::now();
  report("curvature", -1);
  a.curvature = ComputeCurvature(a.mesh, o.curvature);
  a.timings.curvature = Seconds(t0);

  Result<std::unique_ptr<GBufferRenderer>> renderer =
      GBufferRenderer::Create(a.mesh, a.curvature.normal, a.curvature.K_smooth);
  if (!renderer.ok()) return renderer.status();

  const double aspect = static_cast<double>(o.width) / o.height;
  for (std::size_t k = 0; k < a.views.keyframes.size(); ++k) {
    if (only_keyframe >= 0 && static_cast<int>(k) != only_keyframe) continue;
    KeyframeAnalysis ka;
    ka.keyframe = a.views.keyframes[k];
    ka.rig = MakeStereoRig(a.views, k, a.bounds);
    ka.center = ka.rig.View(Eye::kCenter, aspect);
    t0 = std::chrono::steady_clock::now();
    report("gbuffer", static_cast<int>(k));
    Result<GBuffer> g = (*renderer)->Render(ka.center, o.width, o.height);
    if (!g.ok()) return g.status();
    ka.gbuffer = std::move(*g);
    a.timings.gbuffer += Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    report("segments", static_cast<int>(k));
    ka.segments = o.segment_by_depth_only ? SegmentGBuffer(ka.gbuffer, o.segment)
                                          : SegmentGBuffer(ka.gbuffer, o.segment, a.mesh.triangles);
    a.timings.segments += Seconds(t0);
    a.keyframes.push_back(std::move(ka));
  }
  if (o.last_stage == "segments") return a;

  // Light: one problem per keyframe, solved alone or jointly (coherent).
  t0 = std::chrono::steady_clock::now();
  report("light", -1);
  std::vector<LightProblem> problems;
  {
    problems.reserve(a.keyframes.size());
    std::vector<const LightProblem*> ptrs;
    std::vector<CameraFrame> frames;
    std::vector<LightOptions> opts;
    for (auto& ka : a.keyframes) {
      problems.emplace_back(ka.gbuffer, ka.segments);
      LightOptions lo = o.light;
      lo.start_light = ka.keyframe.light;
      lo.scene_radius = a.bounds.radius();
      lo.scene_center = a.bounds.center();
      opts.push_back(lo);
      frames.push_back(
          CameraFrame::LookAt(ka.rig.center.eye, ka.keyframe.target, ka.rig.center.up));
    }
    for (auto& p : problems) ptrs.push_back(&p);
    std::vector<LightSolution> sol = OptimizeLightKeyframes(ptrs, frames, opts, o.coherent_weight);
    for (std::size_t k = 0; k < a.keyframes.size(); ++k) a.keyframes[k].light = std::move(sol[k]);
  }
  a.timings.light = Seconds(t0);

  // Depth objective: refine each keyframe's light on the harmonic perceived-depth error of a
  // reduced-size center-eye render (refine_light_depth.h). It computes the offsets of the
  // lights it compares, so the offsets stage reuses the chosen one's.
  if (o.objective.objective != LightObjective::kRatio) {
    t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
      report("light_depth", static_cast<int>(k));
      KeyframeAnalysis& ka = a.keyframes[k];
      const int side = std::max(o.width, o.height);
      GBuffer reduced;
      const GBuffer* small = &ka.gbuffer;
      if (o.objective.size < side) {
        const int rw = std::max(16, int(std::lround(double(o.width) * o.objective.size / side)));
        const int rh = std::max(16, int(std::lround(double(o.height) * o.objective.size / side)));
        const EyeView ev = ka.rig.View(Eye::kCenter, double(rw) / rh);
        if (Status s = (*renderer)->Render(ev, rw, rh, &reduced); !s.ok()) return s;
        small = &reduced;
      }
      DepthProblem dp;
      dp.mesh = &a.mesh;
      dp.normals = a.curvature.normal;
      dp.gbuffer = &ka.gbuffer;
      dp.reduced = small;
      dp.segments = &ka.segments;
      dp.light_problem = &problems[k];
      dp.center = ka.center;
      dp.camera_up = ka.rig.center.up;
      dp.scene_center = a.bounds.center();
      dp.scene_radius = a.bounds.radius();
      dp.light = o.light;
      dp.offsets = o.offsets;
      dp.offset = o.offset;
      dp.aggressiveness = o.aggressiveness;
      ka.refinement = RefineLightForDepth(dp, ka.light, OffsetResult{}, o.objective);
      ApplyLight(problems[k], o.light, ka.refinement->light, &ka.light);
    }
    a.timings.light_depth = Seconds(t0);
  }
  if (o.last_stage == "light") return a;

  t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < a.keyframes.size() && o.offsets; ++k) {
    report("offsets", static_cast<int>(k));
    KeyframeAnalysis& ka = a.keyframes[k];
    if (ka.refinement &&
        ka.refinement->best().offset_result.offset.size() == a.mesh.vertex_count()) {
      ka.offsets = ka.refinement->best().offset_result;  // computed by the refinement
      continue;
    }
    OffsetOptions oo = o.offset;
    oo.threshold = o.light.threshold;
    oo.ratio_lo = o.light.ratio_lo;
    oo.ratio_hi = o.light.ratio_hi;
    oo.aggressiveness = o.aggressiveness;
    ka.offsets = ComputeOffsets(a.mesh, a.curvature.normal, ka.gbuffer, ka.segments, ka.center,
                                ka.light.light, oo);
  }
  a.timings.offsets = Seconds(t0);
  if (o.last_stage == "offsets") return a;

  // Depth error of the center-eye toon images, and the lines. The feature size is a property
  // of the mesh (rtsc), computed once.
  const MeshEdges edges = BuildMeshEdges(a.mesh);
  const double feature_size =
      o.ridges.feature_size > 0 ? o.ridges.feature_size : DefaultFeatureSize(a.mesh, a.curvature);
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    KeyframeAnalysis& ka = a.keyframes[k];
    t0 = std::chrono::steady_clock::now();
    report("depth", static_cast<int>(k));
    const std::vector<std::uint8_t> object = ObjectMask(ka.gbuffer);
    MeasureDepthOptions mo;
    mo.threshold = o.light.threshold;
    auto measure = [&](const Eigen::Vector3d& light, std::span<const double> offsets, double aggr,
                       DepthErrorField* keep) {
      MeasureDepthOptions m = mo;
      m.aggressiveness = aggr;
      return MeasureDepth(ka.gbuffer, a.mesh, object, light, offsets, m, keep);
    };
    if (ka.refinement) {
      // The refinement measured these lights at this size already (same function).
      const DepthRefinement& r = *ka.refinement;
      ka.depth_initial = r.candidates[0].plain;
      ka.depth_light = r.best().plain;
      ka.depth_offsets = r.best().offsets;
      measure(ka.light.light,
              o.offsets ? std::span<const double>(ka.offsets.offset) : std::span<const double>(),
              o.offsets ? o.aggressiveness : 0.0, &ka.depth_field);
    } else {
      ka.depth_initial = measure(ka.light.light_initial, {}, 0.0, nullptr);
      ka.depth_light = measure(ka.light.light, {}, 0.0, o.offsets ? nullptr : &ka.depth_field);
      if (o.offsets) {
        ka.depth_offsets =
            measure(ka.light.light, ka.offsets.offset, o.aggressiveness, &ka.depth_field);
      } else {
        ka.depth_offsets = ka.depth_light;
      }
    }
    if (o.matcher) {
      const auto tm = std::chrono::steady_clock::now();
      StereoGBuffers eyes;
      if (Status s = RenderStereoGBuffers(**renderer, ka.rig, o.width, o.height, &eyes); !s.ok())
        return s;
      std::span<const double> off;
      if (o.offsets) off = ka.offsets.offset;
      const MatcherShading shadings[] = {
          {ka.light.light_initial, {}, 0.0}, {ka.light.light, {}, 0.0},
          {ka.light.light, off, o.aggressiveness}};
      const std::vector<StereoMatchScore> m =
          MeasureMatcher(eyes, a.mesh, shadings, o.light.threshold, o.matcher_options);
      ka.matcher_initial = m[0];
      ka.matcher_light = m[1];
      ka.matcher_offsets = o.offsets ? m[2] : m[1];
      a.timings.matcher += Seconds(tm);
    }
    a.timings.depth += Seconds(t0);

    t0 = std::chrono::steady_clock::now();
    report("lines", static_cast<int>(k));
    ka.feature_size = feature_size;
    AdaptiveThresholdOptions ao = o.adaptive;
    ao.threshold = o.ridges.threshold;
    ka.ridge_threshold = ComputeAdaptiveThreshold(a.mesh, ka.depth_field, ka.gbuffer.depth, object,
                                                  ka.center.view, ka.center.projection, ao);
    const ViewDependentCurvature vdc =
        ComputeViewDependentCurvature(a.mesh, a.curvature, ka.center.position);
    RidgeOptions ro = o.ridges;
    ro.feature_size = feature_size;
    ro.vertex_threshold.clear();
    ka.ridge_segments_uniform = FindApparentRidges(a.mesh, a.curvature, vdc, ro).segments.size();
    ro.vertex_threshold = ka.ridge_threshold.vertex_threshold;
    ka.ridges = FindApparentRidges(a.mesh, a.curvature, vdc, ro);
    ka.contours = FindContours(a.mesh, edges, ka.center.position);
    StrokeOptions so = o.strokes;
    so.view_projection = ka.center.projection * ka.center.view;
    so.width = o.width;
    so.height = o.height;
    ka.strokes = ClusterStrokes(ka.ridges.segments, so);
    a.timings.lines += Seconds(t0);
  }
  return a;
}

}  // namespace st
