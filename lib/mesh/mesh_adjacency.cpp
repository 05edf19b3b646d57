#include "mesh/mesh_adjacency.h"

#include <algorithm>
#include <cassert>

namespace st {

VertexCorners BuildVertexCorners(const std::vector<Tri>& triangles, std::size_t nv) {
  const std::size_t nf = triangles.size();
  VertexCorners vc;
  vc.offset.assign(nv + 1, 0);
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) {
      assert(t[k] < nv);
      ++vc.offset[t[k] + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) {
    vc.max_valence = std::max(vc.max_valence, vc.offset[v + 1]);
    vc.offset[v + 1] += vc.offset[v];
  }
  vc.corner.resize(3 * nf);
  std::vector<std::uint32_t> fill(vc.offset.begin(), vc.offset.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      vc.corner[fill[triangles[f][k]]++] = static_cast<std::uint32_t>(3 * f + k);
  return vc;
}

namespace {

// Inserts x into the sorted list a[0, n).
inline void InsertSorted(std::uint32_t* a, std::uint32_t n, std::uint32_t x) {
  while (n > 0 && a[n - 1] > x) {
    a[n] = a[n - 1];
    --n;
  }
  a[n] = x;
}

}  // namespace

std::uint32_t GatherOneRing(const VertexCorners& vc, const std::vector<Tri>& T, std::size_t v,
                            std::uint32_t* buf, bool* boundary) {
  // Each corner's next vertex (in the triangle's order) sorted into buf[0, n), its previous
  // one into buf[n, 2n): two insertion sorts of the valence (~6) instead of one of twice it.
  const std::uint32_t b = vc.begin(v), n = vc.end(v) - b;
  std::uint32_t* const prev = buf + n;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t c = vc.corner[b + i], f = c / 3, k = c % 3;
    InsertSorted(buf, i, T[f][k == 2 ? 0 : k + 1]);
    InsertSorted(prev, i, T[f][k == 0 ? 2 : k - 1]);
  }
  // A consistently oriented closed fan: both lists hold the same vertices, none twice, so
  // every neighbour is seen exactly twice and buf[0, n) is the one-ring.
  bool fan = true;
  for (std::uint32_t i = 0; i < n && fan; ++i)
    fan = buf[i] == prev[i] && (i == 0 || buf[i - 1] < buf[i]);
  if (fan) {
    if (boundary) *boundary = false;
    return n;
  }
  // Otherwise (a boundary, a repeated vertex, mixed orientation): the merged sorted list,
  // unique, with a neighbour seen once marking a boundary.
  const std::uint32_t len = 2 * n;
  for (std::uint32_t i = n; i < len; ++i) InsertSorted(buf, i, buf[i]);
  std::uint32_t w = 0;
  bool bnd = false;
  for (std::uint32_t i = 0; i < len;) {
    std::uint32_t j = i;
    while (j < len && buf[j] == buf[i]) ++j;
    bnd = bnd || j - i == 1;
    buf[w++] = buf[i];
    i = j;
  }
  if (boundary) *boundary = bnd;
  return w;
}

}  // namespace st
