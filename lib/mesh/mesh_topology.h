#pragma once
// Shared topology helpers of the mesh stage: THE edge builder (undirected edges with the
// triangles that use them, found by bucketing half-edges by vertex: no hash maps and no
// global sort, linear time, deterministic and cache-friendly for millions of triangles) that
// repair, statistics, Loop subdivision, contours (lib/lines) and the runtime-lines adjacency
// (lib/render) use; and the vertex→triangle view of the one vertex→corner builder
// (mesh_adjacency.h BuildVertexCorners).

#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh.h"

namespace st::detail {

struct HalfEdge {
  std::uint64_t key;    // (min << 32) | max of the two vertices
  std::uint32_t tri;    // triangle index
  std::uint8_t corner;  // edge from corner k to corner k+1
  bool forward;         // traversed min -> max
};

// All half-edges sorted by (key, tri, corner): the project's one edge builder. The half-edges
// of one undirected edge are consecutive, in increasing corner order 3·tri + corner (so the
// first is the edge's first appearance when scanning triangles and their edges in order).
// Self edges (a == b, in a triangle that repeats a vertex) are left out unless
// `keep_self_edges` (Loop subdivision numbers every corner's edge). The per-vertex bucket
// sorts run in parallel (each bucket alone: the same result for any thread count).
std::vector<HalfEdge> SortedHalfEdges(const std::vector<Tri>& triangles,
                                      bool keep_self_edges = false);
inline std::vector<HalfEdge> SortedHalfEdges(const Mesh& mesh) {
  return SortedHalfEdges(mesh.triangles);
}

inline std::uint32_t KeyLo(std::uint64_t k) {
  return static_cast<std::uint32_t>(k >> 32);
}
inline std::uint32_t KeyHi(std::uint64_t k) {
  return static_cast<std::uint32_t>(k);
}

// A repeated corner or exactly zero area (inline: every check of every triangle calls it).
inline bool IsDegenerate(const Mesh& mesh, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d& a = mesh.positions[t[0]];
  const Eigen::Vector3d n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
  return n.squaredNorm() == 0.0;
}

// Simple union-find with path halving; the root of a set is its lowest index.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n);
  std::uint32_t Find(std::uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }
  void Union(std::uint32_t a, std::uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (a < b)
      parent_[b] = a;
    else
      parent_[a] = b;
  }
  bool IsRoot(std::uint32_t a) const { return parent_[a] == a; }

 private:
  std::vector<std::uint32_t> parent_;
};

// Joins the vertices of every triangle in `uf` (the components through shared vertices;
// `uf` sized for the mesh's vertices). When `parallel`, each thread (at most 8) links a
// static block of the triangles in a union-find of its own (no shared writes: a shared one
// lost to cache-line traffic, issue 20 session 8), the first thread's being `uf`, and every
// vertex that a later block linked is then joined with its root there, serially (about one
// Union per vertex and later block, instead of two per triangle). The sets, and so their
// lowest-index roots, are those of the serial pass for any thread count.
void UniteTriangles(const Mesh& mesh, bool parallel, UnionFind& uf);

// Min and max of points met in index order (a block of ComputeBounds): of two equal values
// (0.0 and -0.0) the first stays. `finite`: no coordinate met was inf or nan.
struct PointBounds {
  Bounds box;
  bool any = false;
  bool finite = true;
  void Add(const Eigen::Vector3d& p) {  // inline: once per vertex
    finite = finite && p.allFinite();
    if (!any) {
      box.min = box.max = p;
      any = true;
    } else {
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  }
};
// Blocks of consecutive vertices merged in block order: the bounds of one pass in index order
// when every block is finite.
Bounds MergeInOrder(const std::vector<PointBounds>& blocks);

// ComputeBounds (mesh.h) of a mesh whose referenced vertices are known: used[v] != 0 for
// every vertex a triangle names (all of them when there is no triangle). Defined beside
// ComputeBounds (read_mesh.cpp), which marks `used` and calls it.
Bounds BoundsOfUsed(const Mesh& mesh, const std::vector<char>& used, bool parallel);

// Vertex -> incident triangles in CSR form (triangles in increasing order, each once even
// when it repeats the vertex): BuildVertexCorners (mesh_adjacency.h) with the corners of one
// triangle merged, in place.
struct VertexTriangles {
  std::vector<std::uint32_t> offset;  // size V+1
  std::vector<std::uint32_t> tri;
};
VertexTriangles BuildVertexTriangles(const Mesh& mesh);

// Per triangle: 1 when an earlier triangle has the same corner set (a duplicate), else 0.
std::vector<char> RepeatedTriangles(const Mesh& mesh);

// Number of fans of vertex v: its triangles (vt) linked through the edges they share at v
// (1 on a manifold vertex; 0 when unused). `parent` and `pairs` are scratch space.
std::size_t CountFans(const Mesh& mesh, const VertexTriangles& vt, std::uint32_t v,
                      std::vector<std::uint32_t>& parent,
                      std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs);

}  // namespace st::detail
