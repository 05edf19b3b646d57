// A document's posing data for the GPU (scene_skinning.h).
#include "gltf/scene_skinning.h"

#include <algorithm>
#include <cassert>

namespace st {

PrimitivePoseInputs PoseInputsOf(const GltfAsset& a, const anim::NodePose& pose,
                                 const ScenePrimitiveRange& r) {
  PrimitivePoseInputs in;
  const GltfInstance& inst = a.instances[static_cast<std::size_t>(r.instance)];
  in.primitive = &a.meshes[static_cast<std::size_t>(r.mesh)][static_cast<std::size_t>(r.primitive)];
  const anim::Node& node = a.nodes[static_cast<std::size_t>(inst.node)];
  in.weights = pose.weights[static_cast<std::size_t>(inst.node)];
  if (in.weights.empty()) in.weights = a.mesh_weights[static_cast<std::size_t>(r.mesh)];
  in.skinned = node.skin >= 0 && in.primitive->influences.per_vertex > 0;
  if (in.skinned) in.joints = anim::JointMatrices(a.skins[static_cast<std::size_t>(node.skin)], pose);
  in.node_global = pose.global[static_cast<std::size_t>(inst.node)];
  return in;
}

namespace {

int MatrixSlotsOf(const PrimitivePoseInputs& in) {
  return in.skinned ? static_cast<int>(in.joints.size()) : 1;
}
int WeightSlotsOf(const GltfPrimitive& p) {
  return static_cast<int>(std::max(p.morph.position.size(), p.morph.normal.size()));
}
Eigen::Vector3f Vec3(const std::vector<float>& v, std::size_t i) {
  return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}
Eigen::Vector3f DeltaOf(const std::vector<std::vector<Eigen::Vector3f>>& deltas, std::size_t k,
                        std::size_t v) {
  return k < deltas.size() && !deltas[k].empty() ? deltas[k][v] : Eigen::Vector3f::Zero();
}

}  // namespace

Result<GltfSceneSkinning> BuildSceneSkinning(const GltfAsset& a, const ReadOptions& limits) {
  Result<SceneMesh> s = BuildSceneMesh(a, limits);
  if (!s.ok()) return s.status();
  GltfSceneSkinning out;
  out.ranges = s->ranges;
  anim::SceneSkinning& d = out.data;
  const std::size_t n = s->mesh.vertex_count();
  d.positions.resize(n);
  d.normals.resize(n);
  d.influence_first.reserve(n + 1);
  d.influence_first.push_back(0);
  d.morph_first.assign(n, 0);
  d.morph_count.assign(n, 0);
  d.morph_weight_first.assign(n, 0);
  const anim::NodePose rest = anim::PoseNodes(a.nodes, a.parents, nullptr, 0.0);
  // As BuildPosedSceneMesh + PoseBake: the document's normals posed when every analysed
  // primitive has them, else area-weighted normals of the posed triangles.
  d.recompute_normals = !s->mesh.has_normals();
  if (d.recompute_normals) d.triangles.assign(s->mesh.triangles.begin(), s->mesh.triangles.end());
  for (const ScenePrimitiveRange& r : s->ranges) {
    const PrimitivePoseInputs in = PoseInputsOf(a, rest, r);
    const GltfPrimitive& p = *in.primitive;
    const std::vector<float>& pos = p.attributes.at("POSITION").values;
    const int targets = WeightSlotsOf(p);
    const int per_vertex = in.skinned ? p.influences.per_vertex : 1;
    for (std::uint32_t v = 0; v < r.vertex_count; ++v) {
      const std::size_t sv = r.first_vertex + v;
      d.positions[sv] = Vec3(pos, v);
      if (!d.recompute_normals) d.normals[sv] = Vec3(p.attributes.at("NORMAL").values, v);
      for (int i = 0; i < per_vertex; ++i) {
        const std::size_t k = static_cast<std::size_t>(v) * per_vertex + i;
        d.influence_matrix.push_back(d.matrix_slots + (in.skinned ? p.influences.joints[k] : 0));
        d.influence_weight.push_back(in.skinned ? p.influences.weights[k] : 1.0f);
      }
      assert(d.influence_first.size() == sv + 1);  // the ranges tile the vertices in order
      d.influence_first.push_back(static_cast<std::uint32_t>(d.influence_matrix.size()));
      d.morph_first[sv] = static_cast<std::uint32_t>(d.morph_position.size());
      d.morph_count[sv] = static_cast<std::uint32_t>(targets);
      d.morph_weight_first[sv] = static_cast<std::uint32_t>(d.weight_slots);
      for (int k = 0; k < targets; ++k) {
        d.morph_position.push_back(DeltaOf(p.morph.position, static_cast<std::size_t>(k), v));
        d.morph_normal.push_back(DeltaOf(p.morph.normal, static_cast<std::size_t>(k), v));
      }
    }
    d.matrix_slots += MatrixSlotsOf(in);
    d.weight_slots += targets;
  }
  return out;
}

anim::SkinningPose SceneSkinningPose(const GltfAsset& a, const GltfSceneSkinning& skinning,
                                     int animation, double time) {
  const anim::NodePose pose = anim::PoseNodes(
      a.nodes, a.parents, &a.animations.at(static_cast<std::size_t>(animation)), time);
  anim::SkinningPose out;
  out.matrices.reserve(static_cast<std::size_t>(skinning.data.matrix_slots));
  out.morph_weights.reserve(static_cast<std::size_t>(skinning.data.weight_slots));
  for (const ScenePrimitiveRange& r : skinning.ranges) {
    const PrimitivePoseInputs in = PoseInputsOf(a, pose, r);
    if (in.skinned) out.matrices.insert(out.matrices.end(), in.joints.begin(), in.joints.end());
    else out.matrices.push_back(in.node_global);
    const int targets = WeightSlotsOf(*in.primitive);
    for (int k = 0; k < targets; ++k)
      out.morph_weights.push_back(k < static_cast<int>(in.weights.size()) ? in.weights[static_cast<std::size_t>(k)] : 0.0);
  }
  return out;
}

}  // namespace st
