#include "shading/locality_order.h"

#include <algorithm>
#include <cassert>

namespace st {

std::vector<std::uint32_t> LocalityOrder(const VertexGraph& g) {
  return LocalityOrderOf(g.vertex_count(), [&g](std::size_t v) {
    return std::span<const std::uint32_t>(g.nbr.data() + g.begin[v], g.begin[v + 1] - g.begin[v]);
  });
}

std::vector<std::uint32_t> InverseOrder(const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> rank(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<std::uint32_t>(i);
  return rank;
}

VertexGraph RenumberVertexGraph(const VertexGraph& g, const std::vector<std::uint32_t>& order,
                                const std::vector<std::uint32_t>& rank) {
  const std::size_t n = g.vertex_count();
  assert(order.size() == n && rank.size() == n);
  VertexGraph r;
  r.begin.resize(n + 1);
  r.begin[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = order[i];
    r.begin[i + 1] = r.begin[i] + (g.begin[v + 1] - g.begin[v]);
  }
  r.nbr.resize(g.nbr.size());
  const std::int64_t nn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) {
    const std::uint32_t v = order[i];
    std::uint32_t* out = r.nbr.data() + r.begin[i];
    std::uint32_t len = 0;
    for (std::uint32_t k = g.begin[v]; k < g.begin[v + 1]; ++k) out[len++] = rank[g.nbr[k]];
    std::sort(out, out + len);
  }
  return r;
}

}  // namespace st
