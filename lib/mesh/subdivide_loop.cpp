// Loop subdivision: see subdivide_loop.h for the rules and the numbering contract.
// Deterministic: edges come from the one edge builder (mesh_topology.h SortedHalfEdges), then
// are numbered by first appearance; every accumulation runs in that fixed order.
#include "mesh/subdivide_loop.h"

#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>

namespace st {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mesh SubdivideOnce(const Mesh& in) {
  const std::size_t nv = in.positions.size(), nf = in.triangles.size();
  const auto& P = in.positions;
  const auto& T = in.triangles;

  // Corner c = 3f + k stands for the edge (T[f][k], T[f][k+1]). The one edge builder
  // (mesh_topology.h) groups the corners of each edge, in increasing corner order; a corner
  // that starts its edge's group is the edge's first appearance.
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
  // Edge ids by first appearance; per edge its endpoints, face count, opposite corners.
  std::vector<std::uint32_t> edge_id(ne, kNone), edge_of_corner(3 * nf);
  std::vector<std::uint32_t> ea(ne), eb(ne), ecount(ne, 0);
  std::vector<Eigen::Vector3d> eopp(ne, Eigen::Vector3d::Zero());
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < 3 * nf; ++c) {
    const std::uint32_t g = group_of_corner[c];
    if (edge_id[g] == kNone) {
      edge_id[g] = next;
      ea[next] = T[c / 3][c % 3];
      eb[next] = T[c / 3][(c % 3 + 1) % 3];
      ++next;
    }
    const std::uint32_t e = edge_id[g];
    edge_of_corner[c] = e;
    ++ecount[e];
    eopp[e] += P[T[c / 3][(c % 3 + 2) % 3]];
  }
  assert(next == ne);

  // Even (old) vertices.
  std::vector<Eigen::Vector3d> nsum(nv, Eigen::Vector3d::Zero()), bsum(nv, Eigen::Vector3d::Zero());
  std::vector<std::uint32_t> valence(nv, 0), bcount(nv, 0);
  std::vector<std::uint8_t> pinned(nv, 0);
  for (std::size_t e = 0; e < ne; ++e) {
    const std::uint32_t a = ea[e], b = eb[e];
    nsum[a] += P[b];
    nsum[b] += P[a];
    ++valence[a];
    ++valence[b];
    if (ecount[e] == 1) {
      bsum[a] += P[b];
      bsum[b] += P[a];
      ++bcount[a];
      ++bcount[b];
    } else if (ecount[e] > 2) {
      pinned[a] = pinned[b] = 1;
    }
  }
  Mesh out;
  out.positions.resize(nv + ne);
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
  // Odd (edge) vertices.
  for (std::size_t e = 0; e < ne; ++e) {
    const Eigen::Vector3d& a = P[ea[e]];
    const Eigen::Vector3d& b = P[eb[e]];
    out.positions[nv + e] = ecount[e] == 2 ? Eigen::Vector3d(0.375 * (a + b) + 0.125 * eopp[e])
                                           : Eigen::Vector3d(0.5 * (a + b));
  }
  // Faces: 4t..4t+3.
  out.triangles.resize(4 * nf);
  out.triangle_source.resize(4 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t t0 = T[f][0], t1 = T[f][1], t2 = T[f][2];
    const auto m01 = static_cast<std::uint32_t>(nv + edge_of_corner[3 * f]);
    const auto m12 = static_cast<std::uint32_t>(nv + edge_of_corner[3 * f + 1]);
    const auto m20 = static_cast<std::uint32_t>(nv + edge_of_corner[3 * f + 2]);
    out.triangles[4 * f] = {t0, m01, m20};
    out.triangles[4 * f + 1] = {t1, m12, m01};
    out.triangles[4 * f + 2] = {t2, m20, m12};
    out.triangles[4 * f + 3] = {m01, m12, m20};
    const std::uint32_t src = f < in.triangle_source.size() ? in.triangle_source[f] : 0;
    for (int k = 0; k < 4; ++k) out.triangle_source[4 * f + k] = src;
  }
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
