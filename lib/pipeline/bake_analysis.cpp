#include "pipeline/bake_analysis.h"

#include "bake/analysis_record.h"
#include "bake/make_baked_asset.h"

namespace st {
namespace {

void AddEdges(BakedPolylines& out, const Mesh& mesh, const std::vector<EdgeSegment>& edges) {
  for (const EdgeSegment& e : edges)
    out.Add({mesh.positions[e.v0].cast<float>(), mesh.positions[e.v1].cast<float>()});
}

}  // namespace

KeyframeLines BakedKeyframeLines(const KeyframeAnalysis& ka, const Mesh& surface) {
  return BakedKeyframeLines(ka.strokes, ka.contours, surface);
}

KeyframeLines BakedKeyframeLines(const StrokeSet& strokes, const ContourLines& contours,
                                 const Mesh& surface) {
  KeyframeLines out;
  for (const Stroke& s : strokes.strokes) {
    if (s.points.size() < 2) continue;
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(s.points.size() + 1);
    for (const auto& p : s.points) pts.push_back(p.cast<float>());
    if (s.closed) pts.push_back(pts.front());
    out.strokes.Add(pts);
  }
  AddEdges(out.contours, surface, contours.contours);
  AddEdges(out.borders, surface, contours.borders);
  return out;
}

BakedAsset BakedAssetFromAnalysis(const MeshAnalysis& a, const AnalysisOptions& o) {
  BakedAsset asset = BakedAssetFromMesh(a.mesh, a.curvature);
  for (std::size_t i = 0; i < a.keyframes.size(); ++i) {
    const KeyframeAnalysis& ka = a.keyframes[i];
    // The keyframe's index in the views file (all keyframes are analysed by bake).
    BakedKeyframe f = BakedKeyframeFromViews(a.views, i);
    f.animation = ka.animation;
    // A posed keyframe's lines lie on its pose (analyze_poses.h).
    const Mesh& surface = ka.posed_mesh ? *ka.posed_mesh : a.mesh;
    f.ipd = ka.rig.ipd;
    f.convergence = ka.rig.convergence;
    ToonParams toon = o.toon;
    toon.aggressiveness = ka.final_aggressiveness();  // per keyframe (depth objective's choice)
    StoreToonParams(toon, f);
    f.light_initial = ka.final_light().light_initial;
    f.light = ka.final_light().light;
    f.shading_offset.assign(a.mesh.vertex_count(), 0.f);
    if (ka.offsets.offset.size() == a.mesh.vertex_count())
      for (std::size_t v = 0; v < a.mesh.vertex_count(); ++v)
        f.shading_offset[v] = static_cast<float>(ka.offsets.offset[v]);
    if (ka.feature_size > 0 &&
        ka.ridge_threshold.vertex_threshold.size() == a.mesh.vertex_count()) {
      const double fs2 = ka.feature_size * ka.feature_size;
      f.ridge_threshold.resize(a.mesh.vertex_count());
      for (std::size_t v = 0; v < a.mesh.vertex_count(); ++v)
        f.ridge_threshold[v] = static_cast<float>(ka.ridge_threshold.vertex_threshold[v] / fs2);
    }
    KeyframeLines lines = BakedKeyframeLines(ka, surface);
    f.strokes = std::move(lines.strokes);
    f.contours = std::move(lines.contours);
    f.borders = std::move(lines.borders);
    StoreSegmentRecord({o.width, o.height, o.segment, o.segment_by_depth_only}, f);
    f.objective = LightObjectiveName(o.objective.objective);
    f.solver = LightSolverName(o.light.solver);
    f.offsets = o.offsets;
    const std::vector<double>& r = ka.offsets.ratio_offsets_default.empty()
                                       ? std::vector<double>()
                                       : ka.offsets.ratio_offsets_default;
    if (ka.refinement && ka.refinement->acceptance && o.offsets) {
      // At the keyframe's chosen aggressiveness (the depth solver's record).
      f.segment_ratio.assign(ka.refinement->ratio_offsets.begin(),
                             ka.refinement->ratio_offsets.end());
    } else if (!r.empty()) {
      f.segment_ratio.assign(r.begin(), r.end());
    } else {
      for (const auto& s : ka.final_light().segments)
        f.segment_ratio.push_back(static_cast<float>(s.ratio));
    }
    if (f.segment_ratio.size() == ka.segments.count() &&
        ka.segment_anchors.size() == ka.segments.count()) {
      f.segment_pixels = ka.segments.sizes;
      f.segment_anchor = ka.segment_anchors;
    }
    asset.keyframes.push_back(std::move(f));
  }
  return asset;
}

}  // namespace st
