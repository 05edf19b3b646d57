// Animated keyframes in the analysis (analyze_poses.h).
#include "pipeline/analyze_poses.h"

#include <algorithm>
#include <sstream>

#include "anim/sample_animation.h"
#include "gltf/pose_gltf_scene.h"
#include "gltf/read_gltf_animation.h"

namespace st {

Result<std::vector<KeyframePose>> ResolveKeyframePoses(MeshAnalysis* a,
                                                       const std::string& views_name) {
  std::vector<KeyframePose> poses(a->views.keyframes.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Keyframe& kf = a->views.keyframes[k];
    if (!kf.animation) continue;
    const std::string where = views_name + ": keyframes[" + std::to_string(k) + "].animation";
    if (!a->gltf || a->gltf->animations.empty() || a->gltf_ranges.empty() ||
        a->gltf->nodes.empty())
      return InvalidInput(where + ": the input has no animations (only glTF assets carry them): remove the "
                          "keyframe's \"animation\" or bake the animated .gltf/.glb");
    Result<int> idx = ResolveAnimation(*a->gltf, kf.animation->name, kf.animation->index, where);
    if (!idx.ok()) return idx.status();
    const anim::Animation& clip = a->gltf->animations[static_cast<std::size_t>(*idx)];
    const double t0 = anim::AnimationStart(clip), t1 = anim::AnimationEnd(clip);
    poses[k] = {*idx, std::clamp(kf.time, t0, t1)};
    if (kf.time < t0 || kf.time > t1) {
      std::ostringstream w;
      w << views_name << ": keyframes[" << k << "].time " << kf.time << " is outside animation "
        << *idx << (clip.name.empty() ? "" : " '" + clip.name + "'") << " [" << t0 << ", " << t1
        << "] s: the pose at " << poses[k].time << " s is used";
      a->views.warnings.push_back(w.str());
    }
  }
  return poses;
}

bool AnyAnimated(const std::vector<KeyframePose>& poses) {
  return std::any_of(poses.begin(), poses.end(), [](const KeyframePose& p) { return p.animation >= 0; });
}

Status PoseAnalysisInput(MeshAnalysis* a, const KeyframePose& pose,
                         const std::filesystem::path& views_path, const AnalysisOptions& o) {
  if (pose.animation < 0) return Status::Ok();
  Result<SceneMesh> scene = BuildPosedSceneMesh(*a->gltf, pose.animation, pose.time, o.load.read);
  if (!scene.ok()) return scene.status();
  ReadInfo info;
  info.normals_from_file = scene->mesh.has_normals();
  for (const auto& n : scene->mesh.normals)
    if (n.squaredNorm() == 0) {
      scene->mesh.normals.clear();
      break;
    }
  // The pose welded and repaired like any static mesh (load_mesh.h).
  Mesh rest_positions = scene->mesh;
  Result<LoadedMesh> posed = PrepareLoadedMesh(std::move(scene->mesh), info, a->gltf->name, o.load);
  // a->mesh is the rest pose here (LoadStep moved the loaded mesh into it: glTF input is never
  // subdivided).
  const bool same = posed.ok() && posed->mesh.triangles == a->mesh.triangles &&
                    posed->weld.representative == a->loaded.weld.representative;
  if (same) {
    a->mesh = std::move(posed->mesh);
  } else {
    // Keep the rest topology: positions of each vertex's source record, normals computed.
    a->mesh.normals.clear();
    const auto& src = a->loaded.repair.source_vertex;
    for (std::size_t v = 0; v < a->mesh.vertex_count(); ++v)
      a->mesh.positions[v] = rest_positions.positions[src.empty() ? v : src[v]];
    a->views.warnings.push_back(a->gltf->name + ": the pose of animation " +
                                std::to_string(pose.animation) + " at t=" +
                                std::to_string(pose.time) +
                                " welds differently from the rest pose: its normals are computed");
  }
  a->bounds = ComputeBounds(a->mesh);
  if (!views_path.empty()) {
    std::vector<std::string> warnings = std::move(a->views.warnings);
    Result<Views> v = LoadViews(views_path, a->bounds);
    if (!v.ok()) return v.status();
    a->views = std::move(*v);
    a->views.warnings = std::move(warnings);
  }
  return Status::Ok();
}

Result<MeshAnalysis> AnalyzePoses(MeshAnalysis rest, const std::vector<KeyframePose>& poses,
                                  const std::filesystem::path& mesh_path,
                                  const std::filesystem::path& views_path,
                                  const AnalysisOptions& o, const ProgressFn& progress) {
  MeshAnalysis a = std::move(rest);
  if (o.coherent_weight > 0)
    a.views.warnings.push_back(
        "--coherent: keyframes on different animation poses are solved one by one (no joint "
        "light solve across poses)");
  if (progress) progress("curvature", -1);
  a.curvature = ComputeCurvature(a.mesh, o.curvature);  // the rest pose's, for the bake
  for (std::size_t k = 0; k < poses.size(); ++k) {
    Result<MeshAnalysis> one = AnalyzeMesh(mesh_path, views_path, o, static_cast<int>(k), progress);
    if (!one.ok()) return one.status();
    KeyframeAnalysis ka = std::move(one->keyframes.at(0));
    ka.animation = poses[k].animation;
    ka.animation_time = poses[k].time;
    if (poses[k].animation >= 0) ka.posed_mesh = std::make_shared<const Mesh>(std::move(one->mesh));
    for (const std::string& w : one->views.warnings)
      if (std::find(a.views.warnings.begin(), a.views.warnings.end(), w) == a.views.warnings.end())
        a.views.warnings.push_back(w);
    const StageTimings& t = one->timings;
    a.timings.load += t.load;
    a.timings.curvature += t.curvature;
    a.timings.gbuffer += t.gbuffer;
    a.timings.segments += t.segments;
    a.timings.light += t.light;
    a.timings.offsets += t.offsets;
    a.timings.depth += t.depth;
    a.timings.lines += t.lines;
    a.timings.light_depth += t.light_depth;
    a.timings.matcher += t.matcher;
    a.timings.matcher_lines += t.matcher_lines;
    a.keyframes.push_back(std::move(ka));
  }
  return a;
}

}  // namespace st
