#include "mesh/mesh_topology.h"

#include <omp.h>

#include <algorithm>
#include <memory>

#include "mesh/mesh_adjacency.h"

namespace st::detail {

namespace {

// Stable sort of a small range (the buckets below hold a handful of entries); large ones
// (a cone apex with thousands of triangles) go to std::stable_sort.
template <class T, class Less>
void SortBucket(T* b, T* e, Less less) {
  if (e - b < 2) return;  // also keeps `b + 1` off a null pointer when there are no entries
  if (e - b > 32) {
    std::stable_sort(b, e, less);
    return;
  }
  for (T* i = b + 1; i < e; ++i) {
    T x = *i;
    T* j = i;
    for (; j > b && less(x, j[-1]); --j) *j = j[-1];
    *j = x;
  }
}

}  // namespace

// Linear time: a counting sort of the half-edges by their lower vertex (stable, so each
// bucket is in (tri, corner) order), then a stable sort of each small bucket by the upper
// vertex. The result is the order of a full sort by (key, tri, corner).
std::vector<HalfEdge> SortedHalfEdges(const std::vector<Tri>& triangles, bool keep_self_edges) {
  std::size_t nv = 0;  // buckets for every vertex index in use
  for (const Tri& tr : triangles)
    for (std::uint32_t v : tr) nv = std::max<std::size_t>(nv, std::size_t(v) + 1);
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const Tri& tr : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tr[k], b = tr[(k + 1) % 3];
      if (a != b || keep_self_edges) ++start[std::min(a, b) + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<HalfEdge> he(start[nv]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    const Tri& tr = triangles[t];
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = tr[k], b = tr[(k + 1) % 3];
      if (a == b && !keep_self_edges) continue;
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      he[fill[lo]++] = {(std::uint64_t{lo} << 32) | hi, t, k, a == lo};
    }
  }
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(dynamic, 8192) if (he.size() > (1u << 18))
  for (std::int64_t v = 0; v < n; ++v)
    SortBucket(he.data() + start[v], he.data() + start[v + 1],
               [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  return he;
}

// Same scheme on the sorted corner triples: bucket by the smallest corner in triangle
// order, then a stable sort by the other two.
std::vector<char> RepeatedTriangles(const Mesh& mesh) {
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  struct Entry {
    std::uint64_t rest;  // (middle << 32) | largest corner
    std::uint32_t tri;
  };
  auto sorted = [](Tri c) {
    if (c[0] > c[1]) std::swap(c[0], c[1]);
    if (c[1] > c[2]) std::swap(c[1], c[2]);
    if (c[0] > c[1]) std::swap(c[0], c[1]);
    return c;
  };
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const Tri& t : mesh.triangles) ++start[std::min({t[0], t[1], t[2]}) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Entry> e(nt);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Tri c = sorted(mesh.triangles[t]);
    e[fill[c[0]]++] = {(std::uint64_t{c[1]} << 32) | c[2], t};
  }
  std::vector<char> repeated(nt, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    Entry* b = e.data() + start[v];
    Entry* end = e.data() + start[v + 1];
    SortBucket(b, end, [](const Entry& x, const Entry& y) { return x.rest < y.rest; });
    for (Entry* i = b + 1; i < end; ++i)
      if (i->rest == i[-1].rest) repeated[i->tri] = 1;
  }
  return repeated;
}

std::size_t CountFans(const Mesh& mesh, const VertexTriangles& vt, std::uint32_t v,
                      std::vector<std::uint32_t>& parent,
                      std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  const std::uint32_t b = vt.offset[v], n = vt.offset[v + 1] - b;
  if (n <= 1) return n;
  parent.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  // The usual interior vertex first: its triangles (v, x_i, y_i), wound alike, form one
  // closed cycle y_i = x_next. Walk it (in stack arrays for the usual small n); anything
  // else takes the general path below.
  constexpr std::uint32_t kSmall = 32;
  if (n <= kSmall) {
    std::uint32_t xs[kSmall], ys[kSmall];
    bool simple = true;
    for (std::uint32_t i = 0; i < n && simple; ++i) {
      const Tri& t = mesh.triangles[vt.tri[b + i]];
      const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      xs[i] = t[(k + 1) % 3];
      ys[i] = t[(k + 2) % 3];
      if (xs[i] == v || ys[i] == v || xs[i] == ys[i]) simple = false;
    }
    if (simple) {
      std::uint32_t visited = 1, cur = ys[0];
      while (true) {
        std::uint32_t j = 0;
        while (j < n && xs[j] != cur) ++j;
        if (j == n || j == 0 || visited == n) break;
        ++visited;
        cur = ys[j];
      }
      // Closed after visiting all n (the loop left at j == 0 with every triangle seen once:
      // a wrong x match would revisit and exceed n).
      if (visited == n && cur == xs[0]) return 1;
    }
  }
  // Two triangles of v are linked when they share another corner x (the edge v–x).
  pairs.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t x : mesh.triangles[vt.tri[b + i]])
      if (x != v) pairs.emplace_back(x, i);
  SortBucket(pairs.data(), pairs.data() + pairs.size(),
             [](const auto& p, const auto& q) { return p.first < q.first; });
  std::size_t fans = n;
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    if (pairs[k].first != pairs[k - 1].first) continue;
    const std::uint32_t ri = find(pairs[k - 1].second), rj = find(pairs[k].second);
    if (ri == rj) continue;
    parent[std::max(ri, rj)] = std::min(ri, rj);
    --fans;
  }
  return fans;
}

UnionFind::UnionFind(std::size_t n) : parent_(n) {
  for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
}

namespace {
void UniteRange(const Mesh& mesh, std::size_t b, std::size_t e, UnionFind& uf) {
  for (std::size_t t = b; t < e; ++t) {
    const Tri& tr = mesh.triangles[t];
    uf.Union(tr[0], tr[1]);
    uf.Union(tr[1], tr[2]);
  }
}
}  // namespace

void UniteTriangles(const Mesh& mesh, bool parallel, UnionFind& uf) {
  const std::size_t nt = mesh.triangles.size(), nv = mesh.positions.size();
  const int blocks = parallel ? std::clamp(omp_get_max_threads(), 1, 8) : 1;
  if (blocks == 1) return UniteRange(mesh, 0, nt, uf);
  std::vector<std::unique_ptr<UnionFind>> part(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(static, 1) num_threads(blocks)
  for (int k = 0; k < blocks; ++k) {
    UnionFind* f = &uf;
    if (k > 0) f = (part[k] = std::make_unique<UnionFind>(nv)).get();
    UniteRange(mesh, nt * k / blocks, nt * (k + 1) / blocks, *f);
  }
  for (std::size_t k = 1; k < part.size(); ++k)
    for (std::uint32_t v = 0; v < nv; ++v)
      if (!part[k]->IsRoot(v)) uf.Union(v, part[k]->Find(v));
}

VertexTriangles BuildVertexTriangles(const Mesh& mesh) {
  VertexCorners vc = BuildVertexCorners(mesh);
  // Corner 3t + k → triangle t, merging the corners of one triangle (adjacent: a vertex's
  // corners are in increasing order), compacted in place (the write index never passes the
  // read index).
  VertexTriangles vt;
  vt.offset = std::move(vc.offset);
  vt.tri = std::move(vc.corner);
  const std::size_t nv = mesh.positions.size();
  std::uint32_t w = 0, read = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t end = vt.offset[v + 1], first = w;
    vt.offset[v] = w;
    for (; read < end; ++read) {
      const std::uint32_t t = vt.tri[read] / 3;
      if (w == first || vt.tri[w - 1] != t) vt.tri[w++] = t;
    }
  }
  vt.offset[nv] = w;
  vt.tri.resize(w);
  return vt;
}

}  // namespace st::detail
