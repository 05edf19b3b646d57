#include "shading/build_vertex_graph.h"

#include <algorithm>
#include <memory>
#include <span>

#include "mesh/mesh_adjacency.h"
#include "shading/locality_order.h"

namespace st {

VertexGraph BuildVertexGraph(const Mesh& mesh, std::vector<std::uint32_t>* order) {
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
  auto slot = [&](std::size_t v) { return ring.get() + 2 * std::size_t{vc.offset[v]}; };
  // The ring lengths (of v in g.begin[v + 1] until the prefix sum below).
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < n; ++v) {
    std::uint32_t* buf = slot(static_cast<std::size_t>(v));
    const std::uint32_t len = GatherOneRing(vc, mesh.triangles, static_cast<std::size_t>(v), buf);
    // Without v itself (a triangle that repeats v lists it in its ring).
    g.begin[v + 1] = static_cast<std::uint32_t>(
        std::remove(buf, buf + len, static_cast<std::uint32_t>(v)) - buf);
  }
  if (order == nullptr) {
    for (std::size_t v = 0; v < nv; ++v) g.begin[v + 1] += g.begin[v];
    g.nbr.resize(g.begin[nv]);
#pragma omp parallel for schedule(static)
    for (std::int64_t v = 0; v < n; ++v)
      std::copy_n(slot(static_cast<std::size_t>(v)), g.begin[v + 1] - g.begin[v],
                  g.nbr.begin() + g.begin[v]);
    return g;
  }
  // Breadth-first over the gathered rings (each ascending, as the packed graph lists them).
  *order = LocalityOrderOf(
      nv, [&](std::size_t v) { return std::span<const std::uint32_t>(slot(v), g.begin[v + 1]); });
  const std::vector<std::uint32_t> rank = InverseOrder(*order);
  const std::vector<std::uint32_t>& at = *order;
  VertexGraph r;
  r.begin.resize(nv + 1);
  r.begin[0] = 0;
  for (std::size_t i = 0; i < nv; ++i) r.begin[i + 1] = r.begin[i] + g.begin[at[i] + 1];
  r.nbr.resize(r.begin[nv]);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint32_t v = at[i];
    const std::uint32_t* in = slot(v);
    std::uint32_t* out = r.nbr.data() + r.begin[i];
    const std::uint32_t len = g.begin[v + 1];
    for (std::uint32_t k = 0; k < len; ++k) out[k] = rank[in[k]];
    std::sort(out, out + len);
  }
  return r;
}

}  // namespace st
