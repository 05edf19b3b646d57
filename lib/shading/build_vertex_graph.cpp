#include "shading/build_vertex_graph.h"

#include <algorithm>
#include <memory>

#include "mesh/mesh_adjacency.h"

namespace st {

VertexGraph BuildVertexGraph(const Mesh& mesh) {
  const std::size_t nv = mesh.positions.size();
  const VertexCorners vc = BuildVertexCorners(mesh);
  VertexGraph g;
  g.begin.assign(nv + 1, 0);
  const std::int64_t n = static_cast<std::int64_t>(nv);
  // One gather per vertex into its own slot of a scratch array (GatherOneRing needs two
  // entries per corner: slot v starts at 2·vc.offset[v]), then the slots packed into CSR.
  // The sort inside the gather is the cost: once per vertex, not twice.
  // Every entry read below is written first: no zero fill (9 MB at 369k triangles).
  const std::unique_ptr<std::uint32_t[]> ring(new std::uint32_t[2 * std::size_t{vc.offset[nv]}]);
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < n; ++v) {
    std::uint32_t* buf = ring.get() + 2 * std::size_t{vc.offset[v]};
    const std::uint32_t len = GatherOneRing(vc, mesh.triangles, static_cast<std::size_t>(v), buf);
    // Without v itself (a triangle that repeats v lists it in its ring).
    g.begin[v + 1] = static_cast<std::uint32_t>(
        std::remove(buf, buf + len, static_cast<std::uint32_t>(v)) - buf);
  }
  for (std::size_t v = 0; v < nv; ++v) g.begin[v + 1] += g.begin[v];
  g.nbr.resize(g.begin[nv]);
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < n; ++v)
    std::copy_n(ring.get() + 2 * std::size_t{vc.offset[v]}, g.begin[v + 1] - g.begin[v],
                g.nbr.begin() + g.begin[v]);
  return g;
}

}  // namespace st
