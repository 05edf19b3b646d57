#include "mesh/mesh_stats.h"
namespace st {
MeshStats ComputeMeshStats(const Mesh& mesh) {
  MeshStats s;
  s.vertices = mesh.positions.size();
  s.triangles = mesh.triangles.size();
  s.bbox = ComputeBounds(mesh);
  return s;
}
}  // namespace st
