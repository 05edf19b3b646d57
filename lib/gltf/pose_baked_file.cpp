// Animated bakes on the consumer side (pose_baked_file.h).
#include "gltf/pose_baked_file.h"

#include <cmath>

#include "gltf/pose_gltf_scene.h"
#include "gltf/read_enriched_gltf.h"
#include "gltf/read_gltf.h"

namespace st {

bool AnimatedBake::animated() const {
  for (const BakedKeyframe& k : asset.keyframes)
    if (k.animation >= 0) return true;
  return false;
}

Result<AnimatedBake> ReadAnimatedBake(const std::filesystem::path& path, const ReadOptions& limits) {
  AnimatedBake b;
  Result<BakedAsset> a = ReadAnyBakedFile(path, limits, &b.albedo);
  if (!a.ok()) return a.status();
  b.asset = std::move(*a);
  if (!b.animated()) return b;
  Result<GltfAsset> g = IsGltfPath(path) ? ReadGltfFile(path, limits)
                                         : Result<GltfAsset>(InvalidInput(
                                               path.string() + ": keyframes name animations but "
                                                               "the file is not a glTF document"));
  if (!g.ok()) return g.status();
  for (std::size_t k = 0; k < b.asset.keyframes.size(); ++k) {
    const int an = b.asset.keyframes[k].animation;
    if (an >= static_cast<int>(g->animations.size()))
      return InvalidInput(path.string() + ": keyframe " + std::to_string(k) + " names animation " +
                          std::to_string(an) + " but the document has " +
                          std::to_string(g->animations.size()) + ": the file was edited after the bake");
  }
  b.gltf = std::make_shared<const GltfAsset>(std::move(*g));
  return b;
}

Result<BakedAsset> PoseBake(const AnimatedBake& b, int animation, double time) {
  if (animation < 0 || !b.gltf) return b.asset;
  Result<SceneMesh> s = BuildPosedSceneMesh(*b.gltf, animation, time);
  if (!s.ok()) return s.status();
  if (s->mesh.vertex_count() != b.asset.vertex_count())
    return InvalidInput(b.gltf->name + ": the posed scene has " +
                        std::to_string(s->mesh.vertex_count()) + " vertices, the bake " +
                        std::to_string(b.asset.vertex_count()));
  BakedAsset posed = b.asset;
  for (std::size_t v = 0; v < posed.positions.size(); ++v)
    posed.positions[v] = s->mesh.positions[v].cast<float>();
  if (s->mesh.has_normals()) {
    for (std::size_t v = 0; v < posed.normals.size(); ++v) {
      const Eigen::Vector3d& n = s->mesh.normals[v];
      posed.normals[v] = n.norm() > 0 ? Eigen::Vector3f(n.normalized().cast<float>())
                                      : Eigen::Vector3f::UnitZ();
    }
  } else {
    ComputeAreaWeightedNormals(s->mesh, posed.normals);
  }
  return posed;
}

}  // namespace st
