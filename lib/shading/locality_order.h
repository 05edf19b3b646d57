#pragma once
// A locality order for the vertices of a mesh graph (docs/shading.md "Vertex order"), for the
// offsets stage's per-vertex arrays and its linear solves (compute_offsets.h).
//
// Why: a Loop-subdivided mesh lists each level's new vertices after the old ones, so most
// graph neighbours are far apart in vertex order (62 % of stanford-dragon-res2 ×2's edges join
// vertices more than 4096 apart). Once the solver's arrays outgrow the cache, every gather of
// a neighbour is a miss: the solve's cost per row and iteration grew ×1.7 from Spot ×2 (184k
// vertices) to the dragon (1.6M). Breadth-first order puts every vertex's neighbours within
// about one front (a few thousand rows on a surface mesh) of it.

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "shading/build_vertex_graph.h"

namespace st {

// Breadth-first order of `graph`: from the lowest-numbered vertex not yet reached, its
// neighbours in their (ascending) graph order, component after component. order[i] = the
// vertex at position i; a permutation of 0 .. vertex_count − 1. Deterministic, O(V + E),
// serial.
std::vector<std::uint32_t> LocalityOrder(const VertexGraph& graph);

// The same walk over `n` vertices whose neighbours `neighbours(v)` gives (a span, ascending;
// symmetric): LocalityOrder(graph) is LocalityOrderOf over graph's rows. For a builder that
// has the rings before any graph (build_vertex_graph.h BuildVertexGraph with an order).
template <typename Neighbours>
std::vector<std::uint32_t> LocalityOrderOf(std::size_t n, const Neighbours& neighbours) {
  std::vector<std::uint32_t> order;
  order.reserve(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t start = 0; start < n; ++start) {
    if (seen[start]) continue;
    seen[start] = 1;
    // `order` is the queue: [head, size) are reached and not yet expanded.
    std::size_t head = order.size();
    order.push_back(static_cast<std::uint32_t>(start));
    for (; head < order.size(); ++head)
      for (const std::uint32_t u : std::span<const std::uint32_t>(neighbours(order[head])))
        if (!seen[u]) seen[u] = 1, order.push_back(u);
  }
  assert(order.size() == n);
  return order;
}

// `graph` renumbered: vertex i of the result is order[i] of `graph` (rank = the inverse:
// rank[order[i]] = i), each vertex's neighbours ascending in the new numbers, as
// BuildVertexGraph lists them.
VertexGraph RenumberVertexGraph(const VertexGraph& graph, const std::vector<std::uint32_t>& order,
                                const std::vector<std::uint32_t>& rank);

// rank[order[i]] = i.
std::vector<std::uint32_t> InverseOrder(const std::vector<std::uint32_t>& order);

}  // namespace st
