// The scene mesh at an animation time (pose_gltf_scene.h).
#include "gltf/pose_gltf_scene.h"

#include "anim/pose_nodes.h"
#include "anim/pose_vertices.h"
#include "gltf/scene_skinning.h"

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
    const PrimitivePoseInputs in = PoseInputsOf(a, pose, r);
    const GltfPrimitive& p = *in.primitive;
    const std::vector<Eigen::Vector3f> rest_n =
        normals ? Vec3f(p.attributes.at("NORMAL").values) : std::vector<Eigen::Vector3f>();
    const anim::PosedVertices posed = anim::PoseVertices(
        Vec3f(p.attributes.at("POSITION").values), rest_n, p.morph, in.weights,
        in.skinned ? &p.influences : nullptr, in.skinned ? &in.joints : nullptr, in.node_global);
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
