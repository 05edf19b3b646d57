// The offsets' vertex graph (build_vertex_graph.h) on lib/mesh's one vertex adjacency, against
// neighbour sets built by hand, on a mesh with a triangle that repeats a vertex, a duplicated
// triangle, an edge shared by three triangles and an unreferenced vertex.
#include <gtest/gtest.h>

#include <set>

#include "core/parallel.h"
#include "shading/build_vertex_graph.h"
#include "support/shapes.h"

namespace st {
namespace {

TEST(BuildVertexGraph, NeighbourSetsWithoutSelfForAnyThreadCount) {
  Mesh m = test::Icosphere(1.0, 2);
  const auto nv = static_cast<std::uint32_t>(m.positions.size());
  m.positions.emplace_back(0, 0, 3);
  m.positions.emplace_back(5, 5, 5);  // unreferenced
  m.triangles.push_back({m.triangles[0][0], m.triangles[0][1], nv});  // a fin: 3 on one edge
  m.triangles.push_back({m.triangles[5][0], m.triangles[5][0], m.triangles[5][2]});  // repeats
  m.triangles.push_back(m.triangles[9]);  // duplicate
  std::vector<std::set<std::uint32_t>> want(m.positions.size());
  for (const Tri& t : m.triangles)
    for (std::uint32_t a : t)
      for (std::uint32_t b : t)
        if (a != b) want[a].insert(b);
  for (int threads : {1, 2}) {
    SetThreadCount(threads);
    const VertexGraph g = BuildVertexGraph(m);
    ASSERT_EQ(g.vertex_count(), m.positions.size());
    for (std::size_t v = 0; v < m.positions.size(); ++v)
      ASSERT_EQ(std::vector<std::uint32_t>(g.nbr.begin() + g.begin[v], g.nbr.begin() + g.begin[v + 1]),
                std::vector<std::uint32_t>(want[v].begin(), want[v].end()))
          << "vertex " << v << ", " << threads << " threads";
  }
  SetThreadCount(0);
}

}  // namespace
}  // namespace st
