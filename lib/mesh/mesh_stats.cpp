// Mesh statistics for `inspect` (interfaces.md "inspect --json of a mesh"). Definitions
// match the table in ../shared/assets/meshes/SOURCES.md, which a test checks.
#include "mesh/mesh_stats.h"

#include <algorithm>
#include <map>

#include "mesh/mesh_topology.h"

namespace st {

using detail::HalfEdge;

MeshStats ComputeMeshStats(const Mesh& mesh) {
  MeshStats s;
  const std::size_t nv = mesh.positions.size();
  s.vertices = nv;
  s.triangles = mesh.triangles.size();
  s.bbox = ComputeBounds(mesh);

  std::vector<char> used(nv, 0);
  for (const Tri& t : mesh.triangles)
    for (auto v : t) used[v] = 1;
  s.vertices_used = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  s.unreferenced_vertices = nv - s.vertices_used;

  // Degenerate and duplicate triangles.
  std::vector<Tri> sorted_corners;
  sorted_corners.reserve(mesh.triangles.size());
  for (const Tri& t : mesh.triangles) {
    if (detail::IsDegenerate(mesh, t)) ++s.degenerate_triangles;
    Tri c = t;
    std::sort(c.begin(), c.end());
    sorted_corners.push_back(c);
  }
  std::sort(sorted_corners.begin(), sorted_corners.end());
  for (std::size_t i = 1; i < sorted_corners.size(); ++i)
    if (sorted_corners[i] == sorted_corners[i - 1]) ++s.duplicate_triangles;

  // Edges.
  const std::vector<HalfEdge> he = detail::SortedHalfEdges(mesh);
  std::size_t edges = 0;
  bool oriented = true;
  // Boundary half-edges, as directed edges a -> b, for loop counting.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const std::size_t n = j - i;
    ++edges;
    if (n == 1) {
      ++s.boundary_edges;
      const Tri& t = mesh.triangles[he[i].tri];
      boundary.emplace_back(t[he[i].corner], t[(he[i].corner + 1) % 3]);
    } else if (n == 2) {
      if (he[i].forward == he[i + 1].forward) oriented = false;
    } else {
      ++s.nonmanifold_edges;
    }
    i = j;
  }
  s.closed = s.boundary_edges == 0;
  s.oriented = oriented;

  // Boundary loops: connected sets of boundary edges (linked through shared vertices).
  // Two holes that touch at a pinch vertex count as one loop, as in SOURCES.md's table.
  {
    detail::UnionFind buf(nv);
    for (const auto& [a, b] : boundary) buf.Union(a, b);
    std::vector<char> seen(nv, 0);
    for (const auto& e : boundary) {
      std::uint32_t r = buf.Find(e.first);
      if (!seen[r]) {
        seen[r] = 1;
        ++s.boundary_loops;
      }
    }
  }

  // Non-manifold vertices: the vertex's triangles, linked through the edges they share at
  // the vertex, form more than one fan.
  const detail::VertexTriangles vt = detail::BuildVertexTriangles(mesh);
  {
    std::vector<std::uint32_t> parent;
    for (std::size_t v = 0; v < nv; ++v) {
      const std::uint32_t b = vt.offset[v], e = vt.offset[v + 1];
      const std::uint32_t n = e - b;
      if (n <= 1) continue;
      parent.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
      auto find = [&](std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
      };
      for (std::uint32_t i = 0; i < n; ++i) {
        const Tri& ti = mesh.triangles[vt.tri[b + i]];
        for (std::uint32_t j = i + 1; j < n; ++j) {
          const Tri& tj = mesh.triangles[vt.tri[b + j]];
          bool share = false;
          for (auto x : ti) {
            if (x == v) continue;
            for (auto y : tj)
              if (x == y) share = true;
          }
          if (share) {
            std::uint32_t ri = find(i), rj = find(j);
            if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
          }
        }
      }
      std::uint32_t fans = 0;
      for (std::uint32_t i = 0; i < n; ++i)
        if (find(i) == i) ++fans;
      if (fans > 1) ++s.nonmanifold_vertices;
    }
  }

  // Components: triangles connected through a shared vertex.
  detail::UnionFind uf(nv);
  for (const Tri& t : mesh.triangles) {
    uf.Union(t[0], t[1]);
    uf.Union(t[1], t[2]);
  }
  std::vector<std::uint32_t> comp_of(nv, UINT32_MAX);
  std::size_t ncomp = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    std::uint32_t r = uf.Find(static_cast<std::uint32_t>(v));
    if (comp_of[r] == UINT32_MAX) comp_of[r] = static_cast<std::uint32_t>(ncomp++);
  }
  s.components = ncomp;

  // Genus from the Euler characteristic of each component (closed, manifold meshes only).
  if (s.closed && s.nonmanifold_edges == 0 && s.nonmanifold_vertices == 0 &&
      s.degenerate_triangles == 0) {
    std::vector<long long> V(ncomp, 0), E(ncomp, 0), F(ncomp, 0);
    for (std::size_t v = 0; v < nv; ++v)
      if (used[v]) ++V[comp_of[uf.Find(static_cast<std::uint32_t>(v))]];
    for (const Tri& t : mesh.triangles) ++F[comp_of[uf.Find(t[0])]];
    for (std::size_t i = 0; i < he.size();) {
      std::size_t j = i;
      while (j < he.size() && he[j].key == he[i].key) ++j;
      ++E[comp_of[uf.Find(detail::KeyLo(he[i].key))]];
      i = j;
    }
    long long g = 0;
    bool integral = true;
    for (std::size_t c = 0; c < ncomp; ++c) {
      long long chi = V[c] - E[c] + F[c];
      if ((2 - chi) % 2 != 0) integral = false;
      g += (2 - chi) / 2;
    }
    if (integral) s.genus = g;
  }
  (void)edges;
  return s;
}

}  // namespace st
