#pragma once
// The vertex adjacency of a mesh as one flat array (CSR), for the offsets' smoothing
// (solve_screened_poisson.h). Depends on the triangles only: build it once per mesh.

#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace st {

// Symmetric vertex adjacency in CSR form: the neighbours of v are nbr[begin[v] .. begin[v+1]),
// ascending, without v itself (degenerate triangles add no self-edge).
struct VertexGraph {
  std::vector<std::uint32_t> begin;  // vertex_count() + 1
  std::vector<std::uint32_t> nbr;
  std::size_t vertex_count() const { return begin.empty() ? 0 : begin.size() - 1; }
};

// O(triangles), parallel over vertices: the one-rings of lib/mesh's vertex adjacency
// (mesh_adjacency.h BuildVertexCorners, GatherOneRing) packed into CSR; one gather per vertex
// into a scratch of two entries per corner (6 per triangle, freed on return).
//
// `order` non-null: the graph in breadth-first numbering instead (locality_order.h
// LocalityOrder of the mesh's graph, the same order and the same graph as
// RenumberVertexGraph(BuildVertexGraph(mesh), order, rank) give), built directly in it: the
// one-rings gathered as above, the breadth-first walk over them (serial, O(V + E)), then each
// vertex's ring written once, in its new place and numbers (parallel). *order = order[i], the
// mesh vertex that is vertex i of the result. No graph in the mesh's numbering is built.
VertexGraph BuildVertexGraph(const Mesh& mesh, std::vector<std::uint32_t>* order = nullptr);

}  // namespace st
