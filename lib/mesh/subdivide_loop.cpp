// Loop subdivision: see subdivide_loop.h for the rules and the numbering contract.
// Deterministic: edges come from the one edge builder (mesh_topology.h SortedHalfEdges), then
// are numbered by first appearance; every accumulation runs in that fixed order.
#include "mesh/subdivide_loop.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>

#include "mesh/mesh_topology.h"

namespace st {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The edges of a mesh numbered by first appearance: per edge its endpoints (as first seen),
// how many faces share it and the sum of its opposite corners' positions; per corner
// c = 3f + k (the edge (T[f][k], T[f][k+1])) its edge.
struct EdgeTable {
  std::vector<std::uint32_t> a, b, faces;
  std::vector<Eigen::Vector3d> opposite_sum;
  std::vector<std::uint32_t> of_corner;
  std::size_t size() const { return a.size(); }
};

EdgeTable NumberEdges(const Mesh& in) {
  const auto& P = in.positions;
  const auto& T = in.triangles;
  const std::size_t nf = T.size();
  // The one edge builder (mesh_topology.h) groups the corners of each edge, in increasing
  // corner order; a corner that starts its edge's group is the edge's first appearance.
  const std::vector<detail::HalfEdge> he = detail::SortedHalfEdges(T, /*keep_self_edges=*/true);
  assert(he.size() == 3 * nf);
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> group_of_corner(3 * nf);
  std::uint32_t groups = 0;
  for (std::size_t i = 0; i < he.size(); ++i) {
    if (i > 0 && he[i].key != he[i - 1].key) ++groups;
    group_of_corner[3 * he[i].tri + he[i].corner] = groups;
  }
  const std::size_t ne = he.empty() ? 0 : groups + 1;
  EdgeTable t;
  t.a.resize(ne);
  t.b.resize(ne);
  t.faces.assign(ne, 0);
  t.opposite_sum.assign(ne, Eigen::Vector3d::Zero());
  t.of_corner.resize(3 * nf);
  std::vector<std::uint32_t> edge_id(ne, kNone);
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < 3 * nf; ++c) {
    const std::uint32_t g = group_of_corner[c];
    if (edge_id[g] == kNone) {
      edge_id[g] = next;
      t.a[next] = T[c / 3][c % 3];
      t.b[next] = T[c / 3][(c % 3 + 1) % 3];
      ++next;
    }
    const std::uint32_t e = edge_id[g];
    t.of_corner[c] = e;
    ++t.faces[e];
    t.opposite_sum[e] += P[T[c / 3][(c % 3 + 2) % 3]];
  }
  assert(next == ne);
  return t;
}

// Even (old) vertices: boundary vertices (two boundary edges) by the boundary mask, interior
// ones by Loop's β; isolated vertices, corners (not two boundary edges) and vertices of a
// non-manifold edge stay where they are.
void PlaceEvenVertices(const Mesh& in, const EdgeTable& edges, Mesh& out) {
  const auto& P = in.positions;
  const std::size_t nv = P.size();
  std::vector<Eigen::Vector3d> nsum(nv, Eigen::Vector3d::Zero()), bsum(nv, Eigen::Vector3d::Zero());
  std::vector<std::uint32_t> valence(nv, 0), bcount(nv, 0);
  std::vector<std::uint8_t> pinned(nv, 0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::uint32_t a = edges.a[e], b = edges.b[e];
    nsum[a] += P[b];
    nsum[b] += P[a];
    ++valence[a];
    ++valence[b];
    if (edges.faces[e] == 1) {
      bsum[a] += P[b];
      bsum[b] += P[a];
      ++bcount[a];
      ++bcount[b];
    } else if (edges.faces[e] > 2) {
      pinned[a] = pinned[b] = 1;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d& p = P[v];
    if (valence[v] == 0 || pinned[v] || (bcount[v] != 0 && bcount[v] != 2)) {
      out.positions[v] = p;
    } else if (bcount[v] == 2) {
      out.positions[v] = 0.75 * p + 0.125 * bsum[v];
    } else {
      const double n = valence[v];
      const double c = 0.375 + 0.25 * std::cos(2 * kPi / n);
      const double beta = (0.625 - c * c) / n;
      out.positions[v] = (1 - n * beta) * p + beta * nsum[v];
    }
  }
}

// Odd (edge) vertices, after the even ones: 3/8 – 1/8 on interior edges, midpoints elsewhere.
void PlaceOddVertices(const Mesh& in, const EdgeTable& edges, Mesh& out) {
  const auto& P = in.positions;
  const std::size_t nv = P.size();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Eigen::Vector3d& a = P[edges.a[e]];
    const Eigen::Vector3d& b = P[edges.b[e]];
    out.positions[nv + e] = edges.faces[e] == 2
                                ? Eigen::Vector3d(0.375 * (a + b) + 0.125 * edges.opposite_sum[e])
                                : Eigen::Vector3d(0.5 * (a + b));
  }
}

// Faces 4t..4t+3 of input face t (three corners, then the middle), each keeping t's source.
void SplitFaces(const Mesh& in, const EdgeTable& edges, Mesh& out) {
  const auto& T = in.triangles;
  const std::size_t nv = in.positions.size(), nf = T.size();
  out.triangles.resize(4 * nf);
  out.triangle_source.resize(4 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t t0 = T[f][0], t1 = T[f][1], t2 = T[f][2];
    const auto m01 = static_cast<std::uint32_t>(nv + edges.of_corner[3 * f]);
    const auto m12 = static_cast<std::uint32_t>(nv + edges.of_corner[3 * f + 1]);
    const auto m20 = static_cast<std::uint32_t>(nv + edges.of_corner[3 * f + 2]);
    out.triangles[4 * f] = {t0, m01, m20};
    out.triangles[4 * f + 1] = {t1, m12, m01};
    out.triangles[4 * f + 2] = {t2, m20, m12};
    out.triangles[4 * f + 3] = {m01, m12, m20};
    const std::uint32_t src = f < in.triangle_source.size() ? in.triangle_source[f] : 0;
    for (int k = 0; k < 4; ++k) out.triangle_source[4 * f + k] = src;
  }
}

Mesh SubdivideOnce(const Mesh& in) {
  const EdgeTable edges = NumberEdges(in);
  Mesh out;
  out.positions.resize(in.positions.size() + edges.size());
  PlaceEvenVertices(in, edges, out);
  PlaceOddVertices(in, edges, out);
  SplitFaces(in, edges, out);
  return out;
}

}  // namespace

Mesh SubdivideLoop(const Mesh& mesh, int steps) {
  assert(steps >= 0);
  if (steps <= 0) return mesh;
  Mesh m = SubdivideOnce(mesh);
  for (int s = 1; s < steps; ++s) m = SubdivideOnce(m);
  return m;
}

}  // namespace st
