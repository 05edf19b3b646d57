// Helpers of the runtime lines pass (runtime_lines.h; docs/rendering.md).
#include "render/runtime_lines.h"

#include <algorithm>
#include <array>
#include <cassert>

#include "lines/view_dependent_curvature.h"
#include "mesh/mesh_adjacency.h"
#include "mesh/mesh_topology.h"

namespace st {

std::vector<std::uint32_t> TrianglesAdjacencyIndices(const std::vector<Tri>& triangles) {
  std::vector<std::uint32_t> out(triangles.size() * 6);
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      out[6 * f + 2 * k] = triangles[f][k];
      out[6 * f + 2 * k + 1] = triangles[f][(k + 2) % 3];  // "no neighbour" until found
    }
  // The mesh stage's one edge builder: half-edges sorted by undirected edge, then triangle.
  const std::vector<detail::HalfEdge> he = detail::SortedHalfEdges(triangles);
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    if (j - i == 2) {  // a manifold interior edge: each side gets the other's apex
      for (int s = 0; s < 2; ++s) {
        const detail::HalfEdge& self = he[i + s];
        const detail::HalfEdge& other = he[i + 1 - s];
        out[6 * self.tri + 2 * self.corner + 1] = triangles[other.tri][(other.corner + 2) % 3];
      }
    }
    i = j;
  }
  return out;
}

VertexFans BuildVertexFans(const std::vector<Tri>& triangles, std::size_t vertex_count) {
  const VertexCorners vc = BuildVertexCorners(triangles, vertex_count);
  VertexFans f;
  f.offset = vc.offset;
  f.pairs.resize(2 * vc.corner.size());
  for (std::size_t i = 0; i < vc.corner.size(); ++i) {
    const Tri& t = triangles[vc.corner[i] / 3];
    const std::uint32_t k = vc.corner[i] % 3;
    f.pairs[2 * i] = t[(k + 1) % 3];
    f.pairs[2 * i + 1] = t[(k + 2) % 3];
  }
  return f;
}

bool HasRuntimeCurvature(const BakedAsset& a) {
  const std::size_t n = a.vertex_count();
  return n > 0 && a.curvature.size() == n && a.principal_dir.size() == n &&
         a.curvature_deriv.size() == n && a.normals.size() == n;
}

BakedGeometry BakedMeshAndCurvature(const BakedAsset& a) {
  assert(HasRuntimeCurvature(a));
  const std::size_t n = a.vertex_count();
  BakedGeometry g;
  g.mesh.positions.resize(n);
  for (std::size_t v = 0; v < n; ++v) g.mesh.positions[v] = a.positions[v].cast<double>();
  g.mesh.triangles = a.triangles;
  CurvatureField& c = g.curvature;
  c.normal.resize(n);
  c.k1.resize(n);
  c.k2.resize(n);
  c.d1.resize(n);
  c.d2.resize(n);
  c.dcurv.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    c.normal[v] = a.normals[v].cast<double>();
    c.k1[v] = a.curvature[v].x();
    c.k2[v] = a.curvature[v].y();
    c.d1[v] = a.principal_dir[v].cast<double>();
    c.d2[v] = c.normal[v].cross(c.d1[v]);
    c.dcurv[v] = a.curvature_deriv[v].cast<double>();
  }
  return g;
}

double UniformRidgeT(const BakedAsset& asset, double threshold) {
  if (!HasRuntimeCurvature(asset)) return 0;
  const BakedGeometry g = BakedMeshAndCurvature(asset);
  const double fs = DefaultFeatureSize(g.mesh, g.curvature);
  return fs > 0 ? threshold / (fs * fs) : 0;
}

}  // namespace st
