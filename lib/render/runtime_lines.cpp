// Helpers of the runtime lines pass (runtime_lines.h; docs/rendering.md).
#include "render/runtime_lines.h"

#include <algorithm>
#include <array>
#include <cassert>

#include "lines/view_dependent_curvature.h"

namespace st {

std::vector<std::uint32_t> TrianglesAdjacencyIndices(const std::vector<Tri>& triangles) {
  // Every directed edge (lo, hi, triangle, apex), sorted by the undirected edge: the
  // triangles of an edge are then adjacent in the list, in triangle order.
  struct Half {
    std::uint32_t lo, hi, tri, apex;
  };
  std::vector<Half> half;
  half.reserve(triangles.size() * 3);
  for (std::uint32_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      half.push_back({std::min(a, b), std::max(a, b), f, t[(k + 2) % 3]});
    }
  }
  std::sort(half.begin(), half.end(), [](const Half& x, const Half& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.tri < y.tri;
  });
  std::vector<std::uint32_t> out(triangles.size() * 6);
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      out[6 * f + 2 * k] = triangles[f][k];
      out[6 * f + 2 * k + 1] = triangles[f][(k + 2) % 3];  // "no neighbour" until found
    }
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    if (j - i == 2) {  // a manifold interior edge
      for (int s = 0; s < 2; ++s) {
        const Half& self = half[i + s];
        const Half& other = half[i + 1 - s];
        const Tri& t = triangles[self.tri];
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = t[k], b = t[(k + 1) % 3];
          if (std::min(a, b) == self.lo && std::max(a, b) == self.hi)
            out[6 * self.tri + 2 * k + 1] = other.apex;
        }
      }
    }
    i = j;
  }
  return out;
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
