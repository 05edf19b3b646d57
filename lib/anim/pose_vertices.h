#pragma once
// Posed vertex positions and normals of one primitive (glTF 2.0 §3.7.2.2 morph targets,
// §3.7.3 skins): morph deltas first (p' = p + Σ_k w_k · Δp_k, same for normals), then either
// linear-blend skinning in world space (p'' = Σ_j w_j · J_j · p', J_j from JointMatrices) or,
// for an unskinned primitive, the instancing node's global matrix. Normals are transformed by
// the inverse transpose of the blended 3×3 matrix and renormalised. Parallel over vertices,
// each vertex computed from its own data in a fixed order: identical for any thread count.

#include <string>
#include <vector>

#include "anim/animation.h"
#include "core/status.h"

namespace st::anim {

// Checks influences against the skin and the vertex count, and normalises every vertex's
// weights to sum 1 (glTF requires it; exporters round). Returns how many vertices had to be
// normalised by more than 1e-3 (for a warning). Errors: joint index out of range, negative or
// non-finite weight, all weights zero, sizes that do not match `vertex_count`.
Result<int> NormalizeInfluences(SkinInfluences* influences, int joint_count, size_t vertex_count,
                                const std::string& where);

struct PosedVertices {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // unit (or zero where the rest normal was zero)
};

// Poses one primitive. `morph_weights` may be shorter than the target count (missing
// weights are 0). With `influences` and `joint_matrices` the primitive is skinned;
// otherwise `node_global` places it. Preconditions: sizes checked by the reader and by
// NormalizeInfluences.
PosedVertices PoseVertices(const std::vector<Eigen::Vector3f>& rest_positions,
                           const std::vector<Eigen::Vector3f>& rest_normals,
                           const MorphTargets& morph, const std::vector<double>& morph_weights,
                           const SkinInfluences* influences,
                           const std::vector<Eigen::Matrix4d>* joint_matrices,
                           const Eigen::Matrix4d& node_global);

}  // namespace st::anim
