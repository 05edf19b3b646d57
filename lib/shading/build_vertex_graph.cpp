#include "shading/build_vertex_graph.h"

#include <algorithm>

namespace st {
namespace {

// Neighbours of v from its triangles, ascending and unique, into `out` (reused scratch).
void Neighbours(const Mesh& mesh, const std::vector<std::uint32_t>& tri_begin,
                const std::vector<std::uint32_t>& tri, std::uint32_t v,
                std::vector<std::uint32_t>& out) {
  out.clear();
  for (std::uint32_t k = tri_begin[v]; k < tri_begin[v + 1]; ++k)
    for (std::uint32_t u : mesh.triangles[tri[k]])
      if (u != v) out.push_back(u);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace

VertexGraph BuildVertexGraph(const Mesh& mesh) {
  const std::size_t nv = mesh.positions.size();
  // Vertex -> triangles (counting sort; a corner repeated in a degenerate triangle once).
  std::vector<std::uint32_t> tri_begin(nv + 1, 0);
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if ((k == 0 || t[k] != t[0]) && (k != 2 || t[2] != t[1])) ++tri_begin[t[k] + 1];
  for (std::size_t v = 0; v < nv; ++v) tri_begin[v + 1] += tri_begin[v];
  std::vector<std::uint32_t> tri(tri_begin[nv]);
  {
    std::vector<std::uint32_t> fill(tri_begin.begin(), tri_begin.end() - 1);
    for (std::uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
      const Tri& t = mesh.triangles[ti];
      for (int k = 0; k < 3; ++k)
        if ((k == 0 || t[k] != t[0]) && (k != 2 || t[2] != t[1])) tri[fill[t[k]]++] = ti;
    }
  }
  VertexGraph g;
  g.begin.assign(nv + 1, 0);
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel
  {
    std::vector<std::uint32_t> scratch;
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < n; ++v) {
      Neighbours(mesh, tri_begin, tri, static_cast<std::uint32_t>(v), scratch);
      g.begin[v + 1] = static_cast<std::uint32_t>(scratch.size());
    }
  }
  for (std::size_t v = 0; v < nv; ++v) g.begin[v + 1] += g.begin[v];
  g.nbr.resize(g.begin[nv]);
#pragma omp parallel
  {
    std::vector<std::uint32_t> scratch;
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < n; ++v) {
      Neighbours(mesh, tri_begin, tri, static_cast<std::uint32_t>(v), scratch);
      std::copy(scratch.begin(), scratch.end(), g.nbr.begin() + g.begin[v]);
    }
  }
  return g;
}

}  // namespace st
