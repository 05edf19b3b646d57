#include "mesh/mesh_topology.h"

#include <algorithm>

namespace st::detail {

std::vector<HalfEdge> SortedHalfEdges(const std::vector<Tri>& triangles) {
  std::vector<HalfEdge> he;
  he.reserve(triangles.size() * 3);
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    const Tri& tr = triangles[t];
    for (std::uint8_t k = 0; k < 3; ++k) {
      std::uint32_t a = tr[k], b = tr[(k + 1) % 3];
      if (a == b) continue;
      std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      he.push_back({(std::uint64_t{lo} << 32) | hi, t, k, a == lo});
    }
  }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    if (x.key != y.key) return x.key < y.key;
    if (x.tri != y.tri) return x.tri < y.tri;
    return x.corner < y.corner;
  });
  return he;
}

bool IsDegenerate(const Mesh& mesh, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d& a = mesh.positions[t[0]];
  const Eigen::Vector3d n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
  return n.squaredNorm() == 0.0;
}

UnionFind::UnionFind(std::size_t n) : parent_(n) {
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
}

std::uint32_t UnionFind::Find(std::uint32_t a) {
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];
    a = parent_[a];
  }
  return a;
}

void UnionFind::Union(std::uint32_t a, std::uint32_t b) {
  a = Find(a);
  b = Find(b);
  if (a == b) return;
  if (a < b)
    parent_[b] = a;
  else
    parent_[a] = b;
}

VertexTriangles BuildVertexTriangles(const Mesh& mesh) {
  VertexTriangles vt;
  const std::size_t nv = mesh.positions.size();
  vt.offset.assign(nv + 1, 0);
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      if (k > 0 && t[k] == t[0]) continue;
      if (k == 2 && t[2] == t[1]) continue;
      ++vt.offset[t[k] + 1];
    }
  for (std::size_t i = 0; i < nv; ++i) vt.offset[i + 1] += vt.offset[i];
  vt.tri.resize(vt.offset[nv]);
  std::vector<std::uint32_t> fill(vt.offset.begin(), vt.offset.end() - 1);
  for (std::uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const Tri& t = mesh.triangles[ti];
    for (int k = 0; k < 3; ++k) {
      if (k > 0 && t[k] == t[0]) continue;
      if (k == 2 && t[2] == t[1]) continue;
      vt.tri[fill[t[k]]++] = ti;
    }
  }
  return vt;
}

}  // namespace st::detail
