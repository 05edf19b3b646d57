#pragma once
// Test-only per-vertex normals and K for the G-buffer and segmentation tests, independent of
// lib/curvature: analytic for spheres, a simple local estimate otherwise (angle-deficit
// Gaussian curvature over the barycentric area, smoothed once over the one-ring with area
// weights — enough for the sign of K on smooth test shapes).

#include <cmath>
#include <vector>

#include "mesh/mesh.h"

namespace st::test {

struct SurfaceFields {
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> k;
};

inline Mesh Merge(const std::vector<Mesh>& parts) {
  Mesh m;
  for (const Mesh& p : parts) {
    const auto base = std::uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    for (Tri t : p.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  m.triangle_source.resize(m.triangles.size());
  return m;
}

inline Mesh Translated(Mesh m, const Eigen::Vector3d& d) {
  for (auto& p : m.positions) p += d;
  return m;
}

inline SurfaceFields SphereFields(const Mesh& m, const Eigen::Vector3d& c, double r) {
  SurfaceFields f;
  for (const auto& p : m.positions) {
    f.normal.push_back((p - c).normalized());
    f.k.push_back(1 / (r * r));
  }
  return f;
}

inline SurfaceFields EstimateFields(const Mesh& m) {
  const std::size_t n = m.vertex_count();
  SurfaceFields f;
  f.normal.assign(n, Eigen::Vector3d::Zero());
  std::vector<double> angle(n, 0), area(n, 0);
  std::vector<int> boundary_count(n, 0);
  std::vector<std::vector<std::uint32_t>> ring(n);
  for (const Tri& t : m.triangles) {
    const Eigen::Vector3d e1 = m.positions[t[1]] - m.positions[t[0]],
                          e2 = m.positions[t[2]] - m.positions[t[0]];
    const Eigen::Vector3d fn = e1.cross(e2);  // |fn| = 2 · area: area weighting
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = t[c], a = t[(c + 1) % 3], b = t[(c + 2) % 3];
      f.normal[v] += fn;
      const Eigen::Vector3d da = (m.positions[a] - m.positions[v]).normalized(),
                            db = (m.positions[b] - m.positions[v]).normalized();
      angle[v] += std::acos(std::clamp(da.dot(db), -1.0, 1.0));
      area[v] += fn.norm() / 6;
      ring[v].push_back(a);
      ring[v].push_back(b);
      // an edge v->a used once only marks a boundary; counted crudely below
    }
  }
  // Boundary vertices: an edge in one triangle only. Their angle deficit is meaningless: K = 0.
  std::vector<std::uint8_t> on_boundary(n, 0);
  {
    std::vector<std::pair<std::uint64_t, int>> edges;
    for (const Tri& t : m.triangles)
      for (int c = 0; c < 3; ++c) {
        const std::uint64_t a = std::min(t[c], t[(c + 1) % 3]), b = std::max(t[c], t[(c + 1) % 3]);
        edges.push_back({a << 32 | b, 1});
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j].first == edges[i].first) ++j;
      if (j - i == 1) {
        on_boundary[edges[i].first >> 32] = 1;
        on_boundary[edges[i].first & 0xffffffffu] = 1;
      }
      i = j;
    }
  }
  std::vector<double> k(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    f.normal[v].normalize();
    if (!on_boundary[v] && area[v] > 0) k[v] = (2 * M_PI - angle[v]) / area[v];
  }
  f.k.assign(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    double sum = k[v] * area[v], w = area[v];
    for (std::uint32_t u : ring[v]) {  // each neighbour appears twice on a closed fan: fine
      sum += k[u] * area[u];
      w += area[u];
    }
    f.k[v] = w > 0 ? sum / w : 0;
  }
  return f;
}

}  // namespace st::test
