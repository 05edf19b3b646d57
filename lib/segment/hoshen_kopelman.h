#pragma once
// Hoshen–Kopelman connected-component labelling (Hoshen & Kopelman 1976; thesis §3.5,
// §4.5.3, Listings 4.6/4.7) on a width × height image, row-major, row 0 = top.
//
// One scan, top to bottom and left to right. Each active pixel starts as its own root and
// is united with every already-visited 8-neighbour (left, up-left, up, up-right: the thesis
// adds diagonals against aliasing, §4.5.3) that is active and `join(i, j)` accepts. The
// union-find keeps the LOWEST pixel index of a set as its root and compresses paths in
// `find`. Inactive pixels never join anything (the thesis' transparent pixels).
//
// `join(i, j)` (j < i, both active) must be symmetric in meaning; it need not be
// transitive — components are the connected sets of the graph its accepted edges form.
// Returns, per pixel, the root index of its component, or -1 for an inactive pixel.
// Allocation: one int32 per pixel.

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace st {

namespace hk_detail {
inline std::int32_t Find(std::vector<std::int32_t>& parent, std::int32_t i) {
  std::int32_t root = i;
  while (parent[root] != root) root = parent[root];
  while (parent[i] != root) {  // path compression: point everything on the way at the root
    const std::int32_t next = parent[i];
    parent[i] = root;
    i = next;
  }
  return root;
}
inline void Union(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  std::int32_t ra = Find(parent, a), rb = Find(parent, b);
  if (ra == rb) return;
  if (ra < rb) std::swap(ra, rb);
  parent[ra] = rb;  // the lower index stays the root (Listing 4.6)
}
}  // namespace hk_detail

template <class Join>
std::vector<std::int32_t> HoshenKopelman(int width, int height,
                                         std::span<const std::uint8_t> active, Join&& join) {
  assert(width >= 0 && height >= 0 && active.size() == std::size_t(width) * height);
  assert(std::size_t(width) * height < std::size_t(INT32_MAX));
  std::vector<std::int32_t> parent(active.size(), -1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::int32_t i = y * width + x;
      if (!active[i]) continue;
      parent[i] = i;
      auto consider = [&](int nx, int ny) {
        if (nx < 0 || nx >= width || ny < 0) return;  // out of bounds: not the same component
        const std::int32_t j = ny * width + nx;
        if (active[j] && join(i, j)) hk_detail::Union(parent, i, j);
      };
      consider(x - 1, y);
      consider(x - 1, y - 1);
      consider(x, y - 1);
      consider(x + 1, y - 1);
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i)
    if (parent[i] >= 0) parent[i] = hk_detail::Find(parent, std::int32_t(i));
  return parent;
}

}  // namespace st
