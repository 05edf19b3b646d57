#pragma once
// Topology and defect statistics of a mesh as read (interfaces.md, `inspect --json`):
// vertices are file records, no welding of equal positions.

#include <optional>

#include "mesh/mesh.h"

namespace st {

struct MeshStats {
  std::size_t vertices = 0;           // vertex records
  std::size_t vertices_used = 0;      // referenced by a triangle
  std::size_t unreferenced_vertices = 0;
  std::size_t triangles = 0;
  std::size_t components = 0;         // triangles connected through an edge or a vertex
  std::size_t boundary_edges = 0;     // edges in exactly one triangle
  std::size_t boundary_loops = 0;     // cycles of boundary edges
  std::size_t nonmanifold_edges = 0;  // edges in three or more triangles
  std::size_t nonmanifold_vertices = 0;  // vertex whose triangles form more than one fan
  std::size_t degenerate_triangles = 0;  // repeated corner or exactly zero area
  std::size_t duplicate_triangles = 0;   // same corner set as an earlier triangle
  bool closed = false;    // no boundary edges
  bool oriented = false;  // every 2-triangle edge traversed in opposite directions
  std::optional<long long> genus;  // closed and manifold only: sum over components
  Bounds bbox;
};

MeshStats ComputeMeshStats(const Mesh& mesh);

}  // namespace st
