// Mesh statistics for `inspect` (interfaces.md "inspect --json of a mesh"). Definitions
// match the table in ../shared/assets/meshes/SOURCES.md, which a test checks.
// Four independent serial parts run as OpenMP sections, then the per-vertex fan count as a
// parallel loop (the same numbers for any thread count); every part is linear in the mesh
// size (mesh_topology.h).
#include "mesh/mesh_stats.h"

#include <algorithm>

#include "mesh/mesh_topology.h"

namespace st {
namespace {

using detail::HalfEdge;

// Referenced vertices, degenerate and duplicate triangles.
void CountTriangleDefects(const Mesh& mesh, std::vector<char>& used, MeshStats& s) {
  used.assign(mesh.positions.size(), 0);
  for (const Tri& t : mesh.triangles)
    for (auto v : t) used[v] = 1;
  s.vertices_used = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  s.unreferenced_vertices = mesh.positions.size() - s.vertices_used;
  for (const Tri& t : mesh.triangles)
    if (detail::IsDegenerate(mesh, t)) ++s.degenerate_triangles;
  const std::vector<char> repeated = detail::RepeatedTriangles(mesh);
  s.duplicate_triangles = static_cast<std::size_t>(std::count(repeated.begin(), repeated.end(), 1));
}

// Boundary, non-manifold edges, orientation and boundary loops from the sorted half-edges;
// returns the number of distinct edges.
std::size_t CountEdges(const Mesh& mesh, const std::vector<HalfEdge>& he, MeshStats& s) {
  bool oriented = true;
  std::size_t edges = 0;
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
  if (boundary.empty()) return edges;
  // Boundary loops: connected sets of boundary edges (linked through shared vertices).
  // Two holes that touch at a pinch vertex count as one loop, as in SOURCES.md's table.
  const std::size_t nv = mesh.positions.size();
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
  return edges;
}

// Non-manifold vertices: the vertex's triangles, linked through the edges they share at the
// vertex, form more than one fan. Vertices are independent: split over the threads (a sum of
// counts, the same for any thread count).
std::size_t CountNonmanifoldVertices(const Mesh& mesh, const detail::VertexTriangles& vt,
                                     bool parallel) {
  const std::int64_t nv = static_cast<std::int64_t>(mesh.positions.size());
  std::size_t count = 0;
#pragma omp parallel if (parallel) reduction(+ : count)
  {
    std::vector<std::uint32_t> parent;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < nv; ++v)
      if (detail::CountFans(mesh, vt, static_cast<std::uint32_t>(v), parent, pairs) > 1) ++count;
  }
  return count;
}

}  // namespace

MeshStats ComputeMeshStats(const Mesh& mesh) {
  MeshStats s;
  const std::size_t nv = mesh.positions.size();
  s.vertices = nv;
  s.triangles = mesh.triangles.size();

  std::vector<char> used;
  std::vector<HalfEdge> he;
  detail::VertexTriangles vt;
  MeshStats edge_part;               // sections write disjoint records, merged below
  std::size_t edges = 0;             // distinct edges
  detail::UnionFind uf(nv);          // components: triangles connected through a vertex
  const bool parallel = mesh.triangles.size() >= 20000;
#pragma omp parallel sections if (parallel)
  {
#pragma omp section
    {
      s.bbox = ComputeBounds(mesh);
      CountTriangleDefects(mesh, used, s);
    }
#pragma omp section
    {
      he = detail::SortedHalfEdges(mesh);
      edges = CountEdges(mesh, he, edge_part);
    }
#pragma omp section
    vt = detail::BuildVertexTriangles(mesh);
#pragma omp section
    for (const Tri& t : mesh.triangles) {
      uf.Union(t[0], t[1]);
      uf.Union(t[1], t[2]);
    }
  }
  s.boundary_edges = edge_part.boundary_edges;
  s.nonmanifold_edges = edge_part.nonmanifold_edges;
  s.boundary_loops = edge_part.boundary_loops;
  s.closed = edge_part.closed;
  s.oriented = edge_part.oriented;
  s.nonmanifold_vertices = CountNonmanifoldVertices(mesh, vt, parallel);

  // Components numbered in order of their lowest used vertex; `comp` holds every used
  // vertex's number (one Find per vertex; the genus below only looks numbers up).
  std::vector<std::uint32_t> comp_of(nv, UINT32_MAX), comp(nv, UINT32_MAX);
  std::size_t ncomp = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    std::uint32_t r = uf.Find(static_cast<std::uint32_t>(v));
    if (comp_of[r] == UINT32_MAX) comp_of[r] = static_cast<std::uint32_t>(ncomp++);
    comp[v] = comp_of[r];
  }
  s.components = ncomp;

  // Genus from the Euler characteristic of each component (closed, manifold meshes only).
  if (s.closed && s.nonmanifold_edges == 0 && s.nonmanifold_vertices == 0 &&
      s.degenerate_triangles == 0) {
    std::vector<long long> V(ncomp, 0), E(ncomp, 0), F(ncomp, 0);
    if (ncomp == 1) {  // the usual input: the totals, no per-element pass
      V[0] = static_cast<long long>(s.vertices_used);
      E[0] = static_cast<long long>(edges);
      F[0] = static_cast<long long>(mesh.triangles.size());
    } else {
      for (std::size_t v = 0; v < nv; ++v)
        if (used[v]) ++V[comp[v]];
      for (const Tri& t : mesh.triangles) ++F[comp[t[0]]];
      for (std::size_t i = 0; i < he.size();) {
        std::size_t j = i;
        while (j < he.size() && he[j].key == he[i].key) ++j;
        ++E[comp[detail::KeyLo(he[i].key)]];
        i = j;
      }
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
  return s;
}

}  // namespace st
