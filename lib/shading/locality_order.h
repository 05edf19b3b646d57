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

#include <cstdint>
#include <vector>

#include "shading/build_vertex_graph.h"

namespace st {

// Breadth-first order of `graph`: from the lowest-numbered vertex not yet reached, its
// neighbours in their (ascending) graph order, component after component. order[i] = the
// vertex at position i; a permutation of 0 .. vertex_count − 1. Deterministic, O(V + E),
// serial.
std::vector<std::uint32_t> LocalityOrder(const VertexGraph& graph);

// `graph` renumbered: vertex i of the result is order[i] of `graph` (rank = the inverse:
// rank[order[i]] = i), each vertex's neighbours ascending in the new numbers, as
// BuildVertexGraph lists them.
VertexGraph RenumberVertexGraph(const VertexGraph& graph, const std::vector<std::uint32_t>& order,
                                const std::vector<std::uint32_t>& rank);

// rank[order[i]] = i.
std::vector<std::uint32_t> InverseOrder(const std::vector<std::uint32_t>& order);

}  // namespace st
