#include <gtest/gtest.h>

#include <algorithm>

#include "core/parallel.h"
#include "mesh/subdivide_loop.h"
#include "shading/build_vertex_graph.h"
#include "shading/locality_order.h"
#include "support/shapes.h"

namespace st {
namespace {

// The order is a permutation, breadth-first (every vertex's BFS depth from the first one of
// its component never decreases along the order), and the renumbered graph is the same graph
// (an edge i–j of the result is the edge order[i]–order[j] of the input), neighbours ascending.
TEST(LocalityOrder, IsABreadthFirstPermutationAndKeepsTheGraph) {
  const Mesh mesh = SubdivideLoop(test::DentedSphere(1.0, 2, {}), 1);
  const VertexGraph g = BuildVertexGraph(mesh);
  const std::size_t n = g.vertex_count();
  const std::vector<std::uint32_t> order = LocalityOrder(g);
  ASSERT_EQ(order.size(), n);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);
  const std::vector<std::uint32_t> rank = InverseOrder(order);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(rank[order[i]], i);
  const VertexGraph r = RenumberVertexGraph(g, order, rank);
  ASSERT_EQ(r.vertex_count(), n);
  ASSERT_EQ(r.nbr.size(), g.nbr.size());
  std::vector<int> depth(n, -1);
  depth[0] = 0;  // the sphere is one component; the order starts at its vertex 0
  EXPECT_EQ(order[0], 0u);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(depth[i], 0) << "reached before its parent: " << i;
    if (i > 0) {
      EXPECT_GE(depth[i], depth[i - 1]);
    }
    EXPECT_TRUE(std::is_sorted(r.nbr.begin() + r.begin[i], r.nbr.begin() + r.begin[i + 1]));
    const std::uint32_t v = order[i];
    ASSERT_EQ(r.begin[i + 1] - r.begin[i], g.begin[v + 1] - g.begin[v]);
    for (std::uint32_t k = r.begin[i]; k < r.begin[i + 1]; ++k) {
      const std::uint32_t j = r.nbr[k];
      EXPECT_TRUE(
          std::binary_search(g.nbr.begin() + g.begin[v], g.nbr.begin() + g.begin[v + 1], order[j]));
      if (depth[j] < 0) depth[j] = depth[i] + 1;
    }
  }
}

// The graph built directly in the breadth-first numbering (BuildVertexGraph with an order: no
// graph in the mesh's numbering) is the mesh's graph renumbered, entry for entry, in the order
// LocalityOrder takes on the mesh's graph; the same for any thread count.
TEST(LocalityOrder, GraphBuiltInTheOrderIsTheRenumberedGraph) {
  const Mesh mesh = SubdivideLoop(test::DentedSphere(1.0, 3, {}), 1);
  const VertexGraph g = BuildVertexGraph(mesh);
  const std::vector<std::uint32_t> order = LocalityOrder(g);
  const VertexGraph want = RenumberVertexGraph(g, order, InverseOrder(order));
  for (int threads : {1, 2}) {
    SetThreadCount(threads);
    std::vector<std::uint32_t> got_order;
    const VertexGraph got = BuildVertexGraph(mesh, &got_order);
    EXPECT_EQ(got_order, order) << threads;
    EXPECT_EQ(got.begin, want.begin) << threads;
    EXPECT_EQ(got.nbr, want.nbr) << threads;
  }
  SetThreadCount(0);
  EXPECT_NE(order.back(), static_cast<std::uint32_t>(order.size() - 1));  // a real reorder
}

// Why it exists: on a Loop-subdivided mesh the mesh's own order puts most neighbours far
// apart; breadth-first keeps them within about one front.
TEST(LocalityOrder, BringsNeighboursOfASubdividedMeshClose) {
  const Mesh mesh = SubdivideLoop(test::DentedSphere(1.0, 3, {}), 2);
  const VertexGraph g = BuildVertexGraph(mesh);
  const std::vector<std::uint32_t> order = LocalityOrder(g);
  const VertexGraph r = RenumberVertexGraph(g, order, InverseOrder(order));
  auto far_share = [](const VertexGraph& x) {
    std::size_t far = 0;
    for (std::size_t v = 0; v < x.vertex_count(); ++v)
      for (std::uint32_t k = x.begin[v]; k < x.begin[v + 1]; ++k)
        far += (x.nbr[k] > v ? x.nbr[k] - v : v - x.nbr[k]) > 1024;
    return double(far) / double(x.nbr.size());
  };
  const double before = far_share(g), after = far_share(r);
  EXPECT_GT(before, 0.3);
  EXPECT_LT(after, 0.05);
}

}  // namespace
}  // namespace st
