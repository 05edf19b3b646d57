#pragma once
// The mesh stage's vertex adjacency: for each vertex, the triangle corners that use it, in
// increasing triangle order (CSR arrays). The one vertex→face builder of the project: the
// curvature stage gathers over it, and rtsc's finite-difference Dt1q1 (lib/lines) walks the
// faces around a vertex in this order (trimesh2's `adjacentfaces` order). Undirected edges
// with their triangles come from detail::SortedHalfEdges (mesh_topology.h), the one edge
// builder (repair, statistics, contours, the runtime-lines adjacency index buffer).
//
// A corner is 3·t + k: corner k of triangle t. A triangle that repeats a vertex lists it once
// per corner. Built by a counting sort: O(V + T), deterministic.

#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace st {

struct VertexCorners {
  std::vector<std::uint32_t> offset;  // size V + 1; corners of v: corner[offset[v] .. offset[v+1])
  std::vector<std::uint32_t> corner;  // 3·t + k, increasing t per vertex
  std::uint32_t max_valence = 0;      // the largest corner count of a vertex

  std::uint32_t begin(std::size_t v) const { return offset[v]; }
  std::uint32_t end(std::size_t v) const { return offset[v + 1]; }
};

VertexCorners BuildVertexCorners(const std::vector<Tri>& triangles, std::size_t vertex_count);
inline VertexCorners BuildVertexCorners(const Mesh& mesh) {
  return BuildVertexCorners(mesh.triangles, mesh.positions.size());
}

// The one-ring of v (sorted, unique, without v itself unless a triangle repeats it) written
// to `buf`, which must have room for 2·(its corner count) entries; returns its length.
// `boundary`, when given, is set when some neighbour is seen once: it lies across an edge
// with a single triangle.
std::uint32_t GatherOneRing(const VertexCorners& vc, const std::vector<Tri>& triangles,
                            std::size_t v, std::uint32_t* buf, bool* boundary = nullptr);

}  // namespace st
