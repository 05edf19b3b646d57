// The scene mesh at an animation time (pose_gltf_scene.h).
#include "gltf/pose_gltf_scene.h"

#include "anim/pose_nodes.h"
#include "anim/pose_vertices.h"

namespace st {
namespace {

std::vector<Eigen::Vector3f> Vec3f(const std::vector<float>& v) {
  std::vector<Eigen::Vector3f> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

}  // namespace

Result<SceneMesh> BuildPosedSceneMesh(const GltfAsset& a, int animation, double time,
                                      const ReadOptions& limits) {
  Result<SceneMesh> s = BuildSceneMesh(a, limits);
  if (!s.ok()) return s.status();
  const anim::NodePose pose =
      anim::PoseNodes(a.nodes, a.parents, &a.animations.at(static_cast<std::size_t>(animation)), time);
  const bool normals = s->mesh.has_normals();
  for (const ScenePrimitiveRange& r : s->ranges) {
    const GltfInstance& inst = a.instances[static_cast<std::size_t>(r.instance)];
    const GltfPrimitive& p = a.meshes[static_cast<std::size_t>(r.mesh)][static_cast<std::size_t>(r.primitive)];
    const anim::Node& node = a.nodes[static_cast<std::size_t>(inst.node)];
    std::vector<double> weights = pose.weights[static_cast<std::size_t>(inst.node)];
    if (weights.empty()) weights = a.mesh_weights[static_cast<std::size_t>(r.mesh)];
    const bool skinned = node.skin >= 0 && p.influences.per_vertex > 0;
    std::vector<Eigen::Matrix4d> joints;
    if (skinned) joints = anim::JointMatrices(a.skins[static_cast<std::size_t>(node.skin)], pose);
    const std::vector<Eigen::Vector3f> rest_n =
        normals ? Vec3f(p.attributes.at("NORMAL").values) : std::vector<Eigen::Vector3f>();
    const anim::PosedVertices posed = anim::PoseVertices(
        Vec3f(p.attributes.at("POSITION").values), rest_n, p.morph, weights,
        skinned ? &p.influences : nullptr, skinned ? &joints : nullptr,
        pose.global[static_cast<std::size_t>(inst.node)]);
    for (std::uint32_t v = 0; v < r.vertex_count; ++v) {
      const Eigen::Vector3d q = posed.positions[v].cast<double>();
      if (!q.allFinite())
        return InvalidInput(a.name + ": meshes[" + std::to_string(r.mesh) + "].primitives[" +
                            std::to_string(r.primitive) + "]: vertex " + std::to_string(v) +
                            " is not finite in the pose of animation " +
                            std::to_string(animation) + " at t=" + std::to_string(time));
      s->mesh.positions[r.first_vertex + v] = q;
      if (normals) s->mesh.normals[r.first_vertex + v] = posed.normals[v].cast<double>();
    }
  }
  return s;
}

}  // namespace st
