#include "mesh/weld_vertices.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>

#include "core/huge_pages.h"
#include "core/large_blocks_on_huge_pages.h"
#include "mesh/exact_position_table.h"
#include "mesh/mesh_topology.h"

namespace st {
namespace {

// Exact: hash tables of positions filled in index order, so each vertex finds the lowest
// index with its position (exact_position_table.h), the representative; linear time. Equal
// positions have equal hashes, so the vertices are split by hash among the threads, each
// with its own table and each visiting its vertices in index order: the same groups and
// representatives for any thread count.
void GroupExact(const Mesh& mesh, std::vector<std::uint32_t>& rep) {
  using detail::ExactPositionTable;
  const auto n = static_cast<std::int64_t>(mesh.positions.size());
  // Uninitialized (each element is written by the first loop): no serial zero fill.
  std::unique_ptr<std::size_t[]> hash(new std::size_t[mesh.positions.size()]);
  AdviseHugePages(hash.get(),
                  mesh.positions.size() * sizeof(std::size_t));  // before its first write
  const bool parallel = n >= 50000;
#pragma omp parallel if (parallel)
  {
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) hash[i] = ExactPositionTable::Hash(mesh.positions[i]);
    const auto parts = static_cast<std::size_t>(omp_get_num_threads());
    const auto part = static_cast<std::size_t>(omp_get_thread_num());
    ExactPositionTable table(mesh.positions.size() / parts + 16);
    ExactPositionTable::ForEachOfPart(
        mesh.positions.size(), hash.get(), parts, part, [&](std::uint32_t i) {
          rep[i] = table.FindOrAdd(mesh.positions[i], i, mesh.positions.data(), hash[i]);
        });
  }
}

// Within eps: vertices binned on a grid of cell eps; each vertex is compared with those of
// the 27 neighbouring cells (binary search in the cell-sorted order); union-find joins.
void GroupTolerance(const Mesh& mesh, double eps, std::vector<std::uint32_t>& rep) {
  const std::size_t n = mesh.positions.size();
  using Cell = std::array<long long, 3>;
  std::vector<Cell> cell(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      cell[i][c] = static_cast<long long>(std::floor(mesh.positions[i][c] / eps));
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return cell[a] != cell[b] ? cell[a] < cell[b] : a < b;
  });
  detail::UnionFind uf(n);
  const double eps2 = eps * eps;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const Cell c{cell[i][0] + dx, cell[i][1] + dy, cell[i][2] + dz};
          auto it = std::lower_bound(order.begin(), order.end(), c,
                                     [&](std::uint32_t v, const Cell& k) { return cell[v] < k; });
          for (; it != order.end() && cell[*it] == c; ++it)
            if (*it > i && (mesh.positions[*it] - mesh.positions[i]).squaredNorm() <= eps2)
              uf.Union(i, *it);
        }
  }
  for (std::uint32_t i = 0; i < n; ++i) rep[i] = uf.Find(i);  // root = lowest index
}

}  // namespace

WeldResult IdentityWeld(std::size_t n) {
  WeldResult r;
  r.representative.resize(n);
  std::iota(r.representative.begin(), r.representative.end(), 0u);
  return r;
}

WeldResult WeldVertices(Mesh& mesh, const WeldOptions& o, bool positions_distinct) {
  const LargeBlocksOnHugePages huge_pages;  // hashes, tables (core/large_blocks_on_huge_pages.h)
  const std::size_t n = mesh.positions.size();
  WeldResult r = IdentityWeld(n);
  if (!o.enabled || n == 0 || (positions_distinct && o.tolerance == 0)) return r;
  if (o.tolerance > 0) {
    const Bounds b = ComputeBounds(mesh);
    const double eps = o.tolerance * (b.max - b.min).norm();
    if (eps > 0)
      GroupTolerance(mesh, eps, r.representative);
    else
      GroupExact(mesh, r.representative);
  } else {
    GroupExact(mesh, r.representative);
  }
  for (std::uint32_t i = 0; i < n; ++i) r.copies_joined += r.representative[i] != i;
  if (r.copies_joined == 0) return r;  // the usual input: no group sizes needed
  std::vector<std::uint32_t> group_size(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++group_size[r.representative[i]];
  for (std::uint32_t i = 0; i < n; ++i)
    if (r.representative[i] == i && group_size[i] > 1) ++r.groups_welded;
  for (Tri& t : mesh.triangles)
    for (std::uint32_t& v : t) v = r.representative[v];
  if (mesh.has_normals()) {
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    for (std::uint32_t i = 0; i < n; ++i) sum[r.representative[i]] += mesh.normals[i];
    for (std::uint32_t i = 0; i < n; ++i) {
      if (r.representative[i] != i || group_size[i] < 2) continue;
      const double len = sum[i].norm();
      if (!(len > 1e-12)) {
        mesh.normals.clear();
        r.notes.push_back("file normals ignored: the welded copies of vertex " + std::to_string(i) +
                          " have opposite normals; normals are computed on the welded surface");
        return r;
      }
      mesh.normals[i] = sum[i] / len;
    }
  }
  return r;
}

}  // namespace st
