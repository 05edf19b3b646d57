#include "shading/build_vertex_graph.h"

#include <algorithm>

#include "mesh/mesh_adjacency.h"

namespace st {
namespace {

// Neighbours of v (the one-ring of lib/mesh's adjacency, sorted and unique) without v itself
// (a triangle that repeats v lists it in its ring), written to `buf`; returns the count.
std::uint32_t Neighbours(const VertexCorners& vc, const std::vector<Tri>& triangles,
                         std::uint32_t v, std::uint32_t* buf) {
  const std::uint32_t len = GatherOneRing(vc, triangles, v, buf);
  std::uint32_t* end = std::remove(buf, buf + len, v);
  return static_cast<std::uint32_t>(end - buf);
}

}  // namespace

VertexGraph BuildVertexGraph(const Mesh& mesh) {
  const std::size_t nv = mesh.positions.size();
  const VertexCorners vc = BuildVertexCorners(mesh);
  VertexGraph g;
  g.begin.assign(nv + 1, 0);
  const std::int64_t n = static_cast<std::int64_t>(nv);
  // Two gathers per vertex (count, then fill): no per-vertex allocation, one scratch ring
  // per thread (GatherOneRing needs two entries per corner).
#pragma omp parallel
  {
    std::vector<std::uint32_t> ring(2 * std::size_t{vc.max_valence});
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < n; ++v)
      g.begin[v + 1] = Neighbours(vc, mesh.triangles, static_cast<std::uint32_t>(v), ring.data());
  }
  for (std::size_t v = 0; v < nv; ++v) g.begin[v + 1] += g.begin[v];
  g.nbr.resize(g.begin[nv]);
#pragma omp parallel
  {
    std::vector<std::uint32_t> ring(2 * std::size_t{vc.max_valence});
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < n; ++v) {
      const std::uint32_t len =
          Neighbours(vc, mesh.triangles, static_cast<std::uint32_t>(v), ring.data());
      std::copy_n(ring.data(), len, g.nbr.begin() + g.begin[v]);
    }
  }
  return g;
}

}  // namespace st
