#include "anim/pose_vertices.h"

#include <cassert>
#include <cmath>

namespace st::anim {
namespace {

// p + Σ_k w_k Δ_k for one vertex (targets without that attribute skipped).
Eigen::Vector3d Morphed(const Eigen::Vector3f& rest,
                        const std::vector<std::vector<Eigen::Vector3f>>& deltas,
                        const std::vector<double>& w, size_t v) {
  Eigen::Vector3d p = rest.cast<double>();
  const size_t n = std::min(deltas.size(), w.size());
  for (size_t k = 0; k < n; ++k) {
    if (w[k] != 0.0 && !deltas[k].empty()) p += w[k] * deltas[k][v].cast<double>();
  }
  return p;
}

Eigen::Matrix4d BlendedMatrix(const SkinInfluences& inf, const std::vector<Eigen::Matrix4d>& joints,
                              size_t v) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  const size_t base = v * static_cast<size_t>(inf.per_vertex);
  for (int i = 0; i < inf.per_vertex; ++i) {
    const float w = inf.weights[base + static_cast<size_t>(i)];
    if (w != 0.0f) m += static_cast<double>(w) * joints[static_cast<size_t>(inf.joints[base + static_cast<size_t>(i)])];
  }
  return m;
}

}  // namespace

Result<int> NormalizeInfluences(SkinInfluences* inf, int joint_count, size_t vertex_count,
                                const std::string& where) {
  const size_t k = static_cast<size_t>(inf->per_vertex);
  if (inf->per_vertex <= 0 || inf->joints.size() != k * vertex_count ||
      inf->weights.size() != k * vertex_count) {
    return InvalidInput(where + ": JOINTS_n/WEIGHTS_n do not give one set of influences per vertex");
  }
  int renormalized = 0;
  for (size_t v = 0; v < vertex_count; ++v) {
    double sum = 0;
    for (size_t i = 0; i < k; ++i) {
      const float w = inf->weights[v * k + i];
      const int j = inf->joints[v * k + i];
      if (!std::isfinite(w) || w < 0) {
        return InvalidInput(where + ": vertex " + std::to_string(v) + " has a negative or non-finite skin weight");
      }
      if (w > 0 && (j < 0 || j >= joint_count)) {
        return InvalidInput(where + ": vertex " + std::to_string(v) + " names joint " +
                            std::to_string(j) + " but the skin has " + std::to_string(joint_count));
      }
      sum += w;
    }
    if (!(sum > 0)) {
      return InvalidInput(where + ": vertex " + std::to_string(v) +
                          " has all skin weights zero; give it at least one joint with weight 1");
    }
    if (std::abs(sum - 1.0) > 1e-3) ++renormalized;
    for (size_t i = 0; i < k; ++i) {
      inf->weights[v * k + i] = static_cast<float>(inf->weights[v * k + i] / sum);
    }
  }
  return renormalized;
}

PosedVertices PoseVertices(const std::vector<Eigen::Vector3f>& rest_positions,
                           const std::vector<Eigen::Vector3f>& rest_normals,
                           const MorphTargets& morph, const std::vector<double>& morph_weights,
                           const SkinInfluences* influences,
                           const std::vector<Eigen::Matrix4d>* joint_matrices,
                           const Eigen::Matrix4d& node_global) {
  const bool skinned = influences != nullptr && joint_matrices != nullptr;
  const size_t n = rest_positions.size();
  const bool has_normals = rest_normals.size() == n;
  PosedVertices out;
  out.positions.resize(n);
  if (has_normals) out.normals.resize(n);
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
  for (long long iv = 0; iv < count; ++iv) {
    const size_t v = static_cast<size_t>(iv);
    const Eigen::Matrix4d m = skinned ? BlendedMatrix(*influences, *joint_matrices, v) : node_global;
    const Eigen::Vector3d p = Morphed(rest_positions[v], morph.position, morph_weights, v);
    out.positions[v] = (m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>()).cast<float>();
    if (has_normals) {
      const Eigen::Vector3d nm = Morphed(rest_normals[v], morph.normal, morph_weights, v);
      const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
      // Inverse transpose via the cofactor matrix (no division: fine for singular blends).
      Eigen::Matrix3d cof;
      cof.col(0) = a.col(1).cross(a.col(2));
      cof.col(1) = a.col(2).cross(a.col(0));
      cof.col(2) = a.col(0).cross(a.col(1));
      // det·A^{-T}; the sign of det restored so a mirroring transform keeps the outward side.
      const double det = a.col(0).dot(cof.col(0));
      const Eigen::Vector3d t = (det < 0 ? -1.0 : 1.0) * (cof * nm);
      const double len = t.norm();
      out.normals[v] = len > 0 ? Eigen::Vector3f((t / len).cast<float>()) : Eigen::Vector3f::Zero();
    }
  }
  return out;
}

}  // namespace st::anim
