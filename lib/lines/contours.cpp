// Contour edges between front- and back-facing triangles (thesis §4.2.2, Fig. 4.12).
#include "lines/contours.h"

#include <cstdint>

#include "mesh/mesh_topology.h"

namespace st {

MeshEdges BuildMeshEdges(const Mesh& mesh) {
  MeshEdges e;
  const std::vector<detail::HalfEdge> he = detail::SortedHalfEdges(mesh);
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const std::uint32_t a = detail::KeyLo(he[i].key), b = detail::KeyHi(he[i].key);
    if (j - i == 1) {
      e.border.push_back({a, b, he[i].tri});
    } else if (j - i == 2) {
      e.interior.push_back({a, b, he[i].tri, he[i + 1].tri});
    } else {
      ++e.nonmanifold;
    }
    i = j;
  }
  return e;
}

ContourLines FindContours(const Mesh& mesh, const MeshEdges& edges, const Eigen::Vector3d& eye) {
  // Facing per triangle first (a gather per triangle), then one pass over the edges.
  const std::int64_t nt = static_cast<std::int64_t>(mesh.triangle_count());
  std::vector<std::uint8_t> front(nt);
#pragma omp parallel for schedule(static)
  for (std::int64_t f = 0; f < nt; ++f) {
    const Tri& t = mesh.triangles[f];
    const Eigen::Vector3d& p0 = mesh.positions[t[0]];
    const Eigen::Vector3d n = (mesh.positions[t[1]] - p0).cross(mesh.positions[t[2]] - p0);
    front[f] = n.dot(p0 - eye) < 0;
  }
  ContourLines out;
  for (const auto& e : edges.interior)
    if (front[e.f0] != front[e.f1]) out.contours.push_back({e.v0, e.v1});
  out.borders.reserve(edges.border.size());
  for (const auto& e : edges.border) out.borders.push_back({e.v0, e.v1});
  return out;
}

}  // namespace st
