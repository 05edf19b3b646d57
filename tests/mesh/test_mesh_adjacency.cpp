// The one edge builder (mesh_topology.h SortedHalfEdges) and the one vertex adjacency
// (mesh_adjacency.h BuildVertexCorners, its BuildVertexTriangles view, GatherOneRing), and
// Loop subdivision on them, against brute-force references built with std::map / std::set on
// meshes that repeat vertices in a triangle, repeat triangles and share an edge three ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "core/parallel.h"
#include "mesh/mesh_adjacency.h"
#include "mesh/mesh_topology.h"
#include "mesh/subdivide_loop.h"

namespace st {
namespace {

// A grid of quads (two triangles each, a few flipped), plus a degenerate triangle (a vertex
// repeated), a duplicated triangle and a fin on an interior edge (three triangles on it).
Mesh AwkwardMesh(int n, unsigned seed) {
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.emplace_back(x + jitter(rng), y + jitter(rng), jitter(rng));
  auto id = [n](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::uint32_t a = id(x, y), b = id(x + 1, y), c = id(x + 1, y + 1), d = id(x, y + 1);
      if ((x + y) % 5 == 0) {
        m.triangles.push_back({a, c, b});  // flipped
      } else {
        m.triangles.push_back({a, b, c});
      }
      m.triangles.push_back({a, c, d});
    }
  m.positions.emplace_back(0.5, 0.5, 3.0);
  const auto apex = static_cast<std::uint32_t>(m.positions.size() - 1);
  m.triangles.push_back({id(1, 1), id(2, 2), apex});  // a third triangle on the edge (1,1)-(2,2)
  m.triangles.push_back({id(2, 1), id(2, 1), id(3, 2)});  // repeats a vertex
  m.triangles.push_back(m.triangles[7]);                  // a duplicate
  m.positions.emplace_back(9, 9, 9);                      // unreferenced
  return m;
}

struct RefHalfEdge {
  std::uint64_t key;
  std::uint32_t tri;
  std::uint8_t corner;
  bool forward;
  bool operator<(const RefHalfEdge& o) const {
    return std::tie(key, tri, corner) < std::tie(o.key, o.tri, o.corner);
  }
};

TEST(SortedHalfEdges, IsTheFullSortByKeyTriangleCornerForAnyThreadCount) {
  const Mesh m = AwkwardMesh(40, 3);
  for (bool self : {false, true}) {
    std::vector<RefHalfEdge> want;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
      for (std::uint8_t k = 0; k < 3; ++k) {
        const std::uint32_t a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
        if (a == b && !self) continue;
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        want.push_back({(lo << 32) | hi, t, k, a == lo});
      }
    std::sort(want.begin(), want.end());
    for (int threads : {1, 2}) {
      SetThreadCount(threads);
      const std::vector<detail::HalfEdge> got = detail::SortedHalfEdges(m.triangles, self);
      ASSERT_EQ(got.size(), want.size()) << "self edges " << self;
      for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].key, want[i].key) << i;
        ASSERT_EQ(got[i].tri, want[i].tri) << i;
        ASSERT_EQ(got[i].corner, want[i].corner) << i;
        ASSERT_EQ(got[i].forward, want[i].forward) << i;
      }
    }
    SetThreadCount(0);
  }
}

// Corners, triangles per vertex, one-rings and boundary flags against std::set / std::map.
void ExpectAdjacencyMatchesSets(const Mesh& m) {
  const std::size_t nv = m.positions.size();
  std::vector<std::vector<std::uint32_t>> corners(nv), tris(nv);
  std::vector<std::set<std::uint32_t>> ring(nv);
  std::vector<std::map<std::uint32_t, int>> seen(nv);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.triangles[t][k];
      corners[v].push_back(3 * t + k);
      if (tris[v].empty() || tris[v].back() != t) tris[v].push_back(t);
      for (std::uint32_t u : {m.triangles[t][(k + 1) % 3], m.triangles[t][(k + 2) % 3]}) {
        ring[v].insert(u);
        ++seen[v][u];
      }
    }
  const VertexCorners vc = BuildVertexCorners(m);
  const detail::VertexTriangles vt = detail::BuildVertexTriangles(m);
  std::vector<std::uint32_t> buf(2 * vc.max_valence + 2);
  for (std::uint32_t v = 0; v < nv; ++v) {
    ASSERT_EQ(std::vector<std::uint32_t>(vc.corner.begin() + vc.begin(v), vc.corner.begin() + vc.end(v)),
              corners[v])
        << v;
    ASSERT_EQ(std::vector<std::uint32_t>(vt.tri.begin() + vt.offset[v], vt.tri.begin() + vt.offset[v + 1]),
              tris[v])
        << v;
    bool boundary = false;
    const std::uint32_t len = GatherOneRing(vc, m.triangles, v, buf.data(), &boundary);
    ASSERT_EQ(std::vector<std::uint32_t>(buf.begin(), buf.begin() + len),
              std::vector<std::uint32_t>(ring[v].begin(), ring[v].end()))
        << v;
    bool once = false;
    for (const auto& [u, count] : seen[v]) once = once || count == 1;
    EXPECT_EQ(boundary, once) << v;
  }
}

TEST(VertexAdjacency, CornersTrianglesAndOneRingsMatchSets) {
  ExpectAdjacencyMatchesSets(AwkwardMesh(12, 5));
}

// A closed, consistently oriented mesh: every vertex takes GatherOneRing's fan path (each
// neighbour once as a next and once as a previous vertex); the awkward mesh above takes the
// merged path at its flips, fin, repeated vertex and border.
TEST(VertexAdjacency, OneRingsOfAClosedOrientedMeshMatchSets) {
  Mesh octahedron;
  octahedron.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octahedron.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                          {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const Mesh m = SubdivideLoop(octahedron, 3);
  std::set<std::pair<std::uint32_t, std::uint32_t>> directed;  // oriented: each edge once
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(directed.insert({t[k], t[(k + 1) % 3]}).second);
  for (const auto& [a, b] : directed) ASSERT_TRUE(directed.count({b, a}));  // closed
  ExpectAdjacencyMatchesSets(m);
}

// Loop subdivision against a reference that finds the edges with a std::map and numbers
// them by first appearance (the numbering contract of subdivide_loop.h), accumulating in the
// same order: the positions must be bit-identical, the triangles equal.
Mesh ReferenceLoop(const Mesh& in) {
  const auto& P = in.positions;
  const auto& T = in.triangles;
  const std::size_t nv = P.size();
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> id;
  std::vector<std::uint32_t> ea, eb, count, of_corner(3 * T.size());
  std::vector<Eigen::Vector3d> opp;
  for (std::size_t c = 0; c < 3 * T.size(); ++c) {
    const std::uint32_t a = T[c / 3][c % 3], b = T[c / 3][(c % 3 + 1) % 3];
    const auto key = std::minmax(a, b);
    auto [it, fresh] = id.try_emplace({key.first, key.second}, static_cast<std::uint32_t>(ea.size()));
    if (fresh) {
      ea.push_back(a), eb.push_back(b), count.push_back(0);
      opp.push_back(Eigen::Vector3d::Zero());
    }
    of_corner[c] = it->second;
    ++count[it->second];
    opp[it->second] += P[T[c / 3][(c % 3 + 2) % 3]];
  }
  const std::size_t ne = ea.size();
  std::vector<Eigen::Vector3d> nsum(nv, Eigen::Vector3d::Zero()), bsum(nv, Eigen::Vector3d::Zero());
  std::vector<std::uint32_t> valence(nv, 0), bcount(nv, 0);
  std::vector<bool> pinned(nv, false);
  for (std::size_t e = 0; e < ne; ++e) {
    nsum[ea[e]] += P[eb[e]], nsum[eb[e]] += P[ea[e]];
    ++valence[ea[e]], ++valence[eb[e]];
    if (count[e] == 1) bsum[ea[e]] += P[eb[e]], bsum[eb[e]] += P[ea[e]], ++bcount[ea[e]], ++bcount[eb[e]];
    if (count[e] > 2) pinned[ea[e]] = pinned[eb[e]] = true;
  }
  Mesh out;
  out.positions.resize(nv + ne);
  for (std::size_t v = 0; v < nv; ++v) {
    if (valence[v] == 0 || pinned[v] || (bcount[v] != 0 && bcount[v] != 2)) {
      out.positions[v] = P[v];
    } else if (bcount[v] == 2) {
      out.positions[v] = 0.75 * P[v] + 0.125 * bsum[v];
    } else {
      const double n = valence[v], c = 0.375 + 0.25 * std::cos(2 * 3.14159265358979323846 / n);
      const double beta = (0.625 - c * c) / n;
      out.positions[v] = (1 - n * beta) * P[v] + beta * nsum[v];
    }
  }
  for (std::size_t e = 0; e < ne; ++e)
    out.positions[nv + e] = count[e] == 2 ? Eigen::Vector3d(0.375 * (P[ea[e]] + P[eb[e]]) + 0.125 * opp[e])
                                          : Eigen::Vector3d(0.5 * (P[ea[e]] + P[eb[e]]));
  for (std::size_t f = 0; f < T.size(); ++f) {
    const auto m01 = static_cast<std::uint32_t>(nv + of_corner[3 * f]);
    const auto m12 = static_cast<std::uint32_t>(nv + of_corner[3 * f + 1]);
    const auto m20 = static_cast<std::uint32_t>(nv + of_corner[3 * f + 2]);
    out.triangles.push_back({T[f][0], m01, m20});
    out.triangles.push_back({T[f][1], m12, m01});
    out.triangles.push_back({T[f][2], m20, m12});
    out.triangles.push_back({m01, m12, m20});
  }
  return out;
}

TEST(SubdivideLoop, EqualsTheMapReferenceBitForBit) {
  const Mesh m = AwkwardMesh(20, 11);
  const Mesh got = SubdivideLoop(m, 1);
  const Mesh want = ReferenceLoop(m);
  ASSERT_EQ(got.triangles, want.triangles);
  ASSERT_EQ(got.positions.size(), want.positions.size());
  for (std::size_t v = 0; v < got.positions.size(); ++v)
    ASSERT_EQ(got.positions[v], want.positions[v]) << "vertex " << v;
}

}  // namespace
}  // namespace st
