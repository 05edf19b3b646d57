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

std::uint32_t GatherOneRing(const VertexCorners& vc, const std::vector<Tri>& T, std::size_t v,
                            std::uint32_t* buf, bool* boundary) {
  std::uint32_t len = 0;
  for (std::uint32_t i = vc.begin(v); i < vc.end(v); ++i) {
    const std::uint32_t f = vc.corner[i] / 3, k = vc.corner[i] % 3;
    buf[len++] = T[f][(k + 1) % 3];
    buf[len++] = T[f][(k + 2) % 3];
  }
  std::sort(buf, buf + len);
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
