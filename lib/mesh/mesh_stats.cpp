// Mesh statistics for `inspect` (interfaces.md "inspect --json of a mesh"). Definitions
// match the table in ../shared/assets/meshes/SOURCES.md, which a test checks.
// The usual input (closed, oriented, manifold) is recognized first by one parallel pass over
// the vertices' rings (ClosedManifoldStats); any other mesh takes the general passes: four
// independent serial parts as OpenMP sections, then the per-vertex fan count as a parallel
// loop. Both give the same numbers for any thread count; every part is linear in the mesh
// size (mesh_topology.h).
#include "mesh/mesh_stats.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/huge_pages.h"
#include "core/large_blocks_on_huge_pages.h"
#include "mesh/mesh_topology.h"

namespace st {
namespace {

using detail::HalfEdge;

// Referenced vertices, degenerate and duplicate triangles.
void CountTriangleDefects(const Mesh& mesh, std::vector<char>& used, MeshStats& s) {
  used.assign(mesh.positions.size(), 0);
  for (const Tri& t : mesh.triangles)
    for (auto v : t) used[v] = 1;
  s.vertices_used = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  s.unreferenced_vertices = mesh.positions.size() - s.vertices_used;
  for (const Tri& t : mesh.triangles)
    if (detail::IsDegenerate(mesh, t)) ++s.degenerate_triangles;
  const std::vector<char> repeated = detail::RepeatedTriangles(mesh);
  s.duplicate_triangles = static_cast<std::size_t>(std::count(repeated.begin(), repeated.end(), 1));
}

// Boundary, non-manifold edges, orientation and boundary loops from the sorted half-edges;
// returns the number of distinct edges.
std::size_t CountEdges(const Mesh& mesh, const std::vector<HalfEdge>& he, MeshStats& s) {
  bool oriented = true;
  std::size_t edges = 0;
  // Boundary half-edges, as directed edges a -> b, for loop counting.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const std::size_t n = j - i;
    ++edges;
    if (n == 1) {
      ++s.boundary_edges;
      const Tri& t = mesh.triangles[he[i].tri];
      boundary.emplace_back(t[he[i].corner], t[(he[i].corner + 1) % 3]);
    } else if (n == 2) {
      if (he[i].forward == he[i + 1].forward) oriented = false;
    } else {
      ++s.nonmanifold_edges;
    }
    i = j;
  }
  s.closed = s.boundary_edges == 0;
  s.oriented = oriented;
  if (boundary.empty()) return edges;
  // Boundary loops: connected sets of boundary edges (linked through shared vertices).
  // Two holes that touch at a pinch vertex count as one loop, as in SOURCES.md's table.
  const std::size_t nv = mesh.positions.size();
  detail::UnionFind buf(nv);
  for (const auto& [a, b] : boundary) buf.Union(a, b);
  std::vector<char> seen(nv, 0);
  for (const auto& e : boundary) {
    std::uint32_t r = buf.Find(e.first);
    if (!seen[r]) {
      seen[r] = 1;
      ++s.boundary_loops;
    }
  }
  return edges;
}

// Non-manifold vertices: the vertex's triangles, linked through the edges they share at the
// vertex, form more than one fan. Vertices are independent: split over the threads (a sum of
// counts, the same for any thread count).
std::size_t CountNonmanifoldVertices(const Mesh& mesh, const detail::VertexTriangles& vt,
                                     bool parallel) {
  const std::int64_t nv = static_cast<std::int64_t>(mesh.positions.size());
  std::size_t count = 0;
#pragma omp parallel if (parallel) reduction(+ : count)
  {
    std::vector<std::uint32_t> parent;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < nv; ++v)
      if (detail::CountFans(mesh, vt, static_cast<std::uint32_t>(v), parent, pairs) > 1) ++count;
  }
  return count;
}

// The triangles of a vertex v as seen from v: triangle (v, x, y) in its winding.
struct Corner {
  std::uint32_t x, y;
};

// Corners past the last one, so that IsClosedFan's 8-corner loads stay inside the array: they
// hold kNoVertex, which no corner names.
constexpr std::size_t kCornerPad = 8;
constexpr std::uint32_t kNoVertex = UINT32_MAX;

// Vertex -> its corners (x, y), CSR, by a counting sort split over (at most 8) threads: each
// thread counts and then scatters its own static range of triangles (per-thread counts, so
// no atomics); the prefix sum between the two is split over the threads by vertex blocks (a
// block's total first, then its offsets from the blocks' prefix: issue 20 session 14, it was
// one thread's ~2 M instructions at 184k vertices while the others waited). The order inside
// a vertex's range depends on the thread count; nothing below depends on that order. Also
// counts the degenerate triangles (a per-triangle sum). Both arrays are left uninitialized
// until written here (every element is): no serial zero fill of 8.8 MB of corners at 369k
// triangles, whose pages the scattering threads first touch instead. `corner` has kCornerPad
// more elements than corners, set to kNoVertex.
void BuildCorners(const Mesh& mesh, bool parallel, std::unique_ptr<std::uint32_t[]>& offset,
                  std::unique_ptr<Corner[]>& corner, std::size_t& degenerate) {
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  offset.reset(new std::uint32_t[nv + 1]);
  corner.reset(new Corner[3 * nt + kCornerPad]);
  AdviseHugePages(corner.get(), 3 * nt * sizeof(Corner));  // (a large block is advised already)
  std::fill_n(corner.get() + 3 * nt, kCornerPad, Corner{kNoVertex, kNoVertex});
  std::vector<std::uint32_t> block_base;  // per vertex block: its first corner
  // Thread-major: count[thread * nv + v]; each thread zeroes (and so first touches) its own.
  std::unique_ptr<std::uint32_t[]> count;
  std::size_t degen = 0;
  // At most 8 count arrays (32 B per vertex): `--threads 64` must not ask for 64 of them.
  const int threads = std::min(8, omp_get_max_threads());
#pragma omp parallel if (parallel) num_threads(threads) reduction(+ : degen)
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t id = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    count.reset(new std::uint32_t[threads * nv]);
    const std::size_t b = nt * id / threads, e = nt * (id + 1) / threads;
    std::uint32_t* c = count.get() + id * nv;
    std::fill_n(c, nv, 0u);
    for (std::size_t t = b; t < e; ++t) {
      const Tri& tr = mesh.triangles[t];
      ++c[tr[0]];
      ++c[tr[1]];
      ++c[tr[2]];
      if (detail::IsDegenerate(mesh, tr)) ++degen;
    }
#pragma omp single
    block_base.assign(threads + 1, 0);
    // (the single's barrier: every count is made.) This thread's block of vertices: its total,
    // the blocks' prefix, then the offsets and every thread's cursor in the block.
    const std::size_t vb = nv * id / threads, ve = nv * (id + 1) / threads;
    std::uint32_t total = 0;
    for (std::size_t k = 0; k < threads; ++k)
      for (std::size_t v = vb; v < ve; ++v) total += count[k * nv + v];
    block_base[id + 1] = total;
#pragma omp barrier
#pragma omp single
    for (std::size_t k = 0; k < threads; ++k) block_base[k + 1] += block_base[k];
    std::uint32_t run = block_base[id];
    for (std::size_t v = vb; v < ve; ++v) {
      offset[v] = run;
      for (std::size_t k = 0; k < threads; ++k) {
        const std::uint32_t n = count[k * nv + v];
        count[k * nv + v] = run;
        run += n;
      }
    }
    if (id + 1 == threads) offset[nv] = run;
#pragma omp barrier
    for (std::size_t t = b; t < e; ++t) {
      const Tri& tr = mesh.triangles[t];
      corner[c[tr[0]]++] = {tr[1], tr[2]};
      corner[c[tr[1]]++] = {tr[2], tr[0]};
      corner[c[tr[2]]++] = {tr[0], tr[1]};
    }
  }
  degenerate = degen;
}

#if defined(__SSE2__)
// IsClosedFan (below) for 3 <= n <= 8 corners at c (which kCornerPad keeps readable 8 corners
// on), the same answer without a data-dependent branch: the 8 corners' x in two registers,
// the lanes from n on set to kNoVertex, so that each step of the walk finds the first j with
// x_j = want by one compare and a lowest set bit (issue 20 session 14: the scalar search's
// exit was a mispredicted branch per step, ~290 instructions a vertex).
bool IsClosedFanOf8(const Corner* c, std::uint32_t n, std::uint32_t v) {
  static_assert(sizeof(Corner) == 8);
  const auto* p = reinterpret_cast<const __m128i*>(c);
  const __m128 c01 = _mm_castsi128_ps(_mm_loadu_si128(p)),
               c23 = _mm_castsi128_ps(_mm_loadu_si128(p + 1)),
               c45 = _mm_castsi128_ps(_mm_loadu_si128(p + 2)),
               c67 = _mm_castsi128_ps(_mm_loadu_si128(p + 3));
  const __m128i ones = _mm_set1_epi32(-1);
  const __m128i nn = _mm_set1_epi32(static_cast<int>(n));
  const __m128i in0 = _mm_cmpgt_epi32(nn, _mm_setr_epi32(0, 1, 2, 3));
  const __m128i in1 = _mm_cmpgt_epi32(nn, _mm_setr_epi32(4, 5, 6, 7));
  __m128i x0 = _mm_castps_si128(_mm_shuffle_ps(c01, c23, _MM_SHUFFLE(2, 0, 2, 0)));
  __m128i x1 = _mm_castps_si128(_mm_shuffle_ps(c45, c67, _MM_SHUFFLE(2, 0, 2, 0)));
  const __m128i y0 = _mm_castps_si128(_mm_shuffle_ps(c01, c23, _MM_SHUFFLE(3, 1, 3, 1)));
  const __m128i y1 = _mm_castps_si128(_mm_shuffle_ps(c45, c67, _MM_SHUFFLE(3, 1, 3, 1)));
  // A corner that names v, or whose x is its y.
  const __m128i vv = _mm_set1_epi32(static_cast<int>(v));
  const __m128i bad0 = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi32(x0, vv), _mm_cmpeq_epi32(y0, vv)),
                                    _mm_cmpeq_epi32(x0, y0));
  const __m128i bad1 = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi32(x1, vv), _mm_cmpeq_epi32(y1, vv)),
                                    _mm_cmpeq_epi32(x1, y1));
  if (_mm_movemask_epi8(_mm_or_si128(_mm_and_si128(bad0, in0), _mm_and_si128(bad1, in1))))
    return false;
  x0 = _mm_or_si128(x0, _mm_xor_si128(in0, ones));  // lanes >= n: kNoVertex
  x1 = _mm_or_si128(x1, _mm_xor_si128(in1, ones));
  std::uint32_t at = 0;
  for (std::uint32_t step = 1; step <= n; ++step) {
    const __m128i want = _mm_set1_epi32(static_cast<int>(c[at].y));
    const unsigned m =
        static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(x0, want)))) |
        static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(x1, want)))) << 4;
    if (m == 0) return false;
    const auto j = static_cast<std::uint32_t>(std::countr_zero(m));
    if ((j == 0) != (step == n)) return false;
    at = j;
  }
  return true;
}
#endif

// True when the n >= 3 corners (v, x_i, y_i) of v form one closed fan: y_i = x_j for exactly
// one j, and following i -> j from the first corner visits all n before it returns. Then the
// x_i are distinct, and so are the y_i: every edge v-w lies in exactly two triangles of v,
// traversed once v->w and once w->v. The answer does not depend on the corners' order.
// `scratch` serves fans of more than 32 triangles (a cone's apex).
bool IsClosedFan(const Corner* c, std::uint32_t n, std::uint32_t v, std::vector<Corner>& scratch) {
  if (n < 3) return false;
#if defined(__SSE2__)
  if (n <= 8) return IsClosedFanOf8(c, n, v);
#endif
  for (std::uint32_t i = 0; i < n; ++i)
    if (c[i].x == v || c[i].y == v || c[i].x == c[i].y) return false;
  if (n <= 32) {
    // The first corner whose x is y, n times; back at the start exactly at the end.
    std::uint32_t at = 0;
    for (std::uint32_t step = 1; step <= n; ++step) {
      const std::uint32_t want = c[at].y;
      std::uint32_t j = 0;
      while (j < n && c[j].x != want) ++j;
      if (j == n || (j == 0) != (step == n)) return false;
      at = j;
    }
    // A repeated x would leave its later corners unreachable: n distinct steps exclude it.
    return true;
  }
  scratch.assign(c, c + n);
  std::sort(scratch.begin(), scratch.end(), [](Corner a, Corner b) { return a.x < b.x; });
  for (std::uint32_t i = 1; i < n; ++i)
    if (scratch[i].x == scratch[i - 1].x) return false;
  std::uint32_t at = 0;
  for (std::uint32_t step = 1; step <= n; ++step) {
    const std::uint32_t want = scratch[at].y;
    auto it = std::lower_bound(scratch.begin(), scratch.end(), want,
                               [](Corner a, std::uint32_t x) { return a.x < x; });
    if (it == scratch.end() || it->x != want) return false;
    const auto j = static_cast<std::uint32_t>(it - scratch.begin());
    if ((j == 0) != (step == n)) return false;
    at = j;
  }
  return true;
}

// The usual input in one parallel pass over the vertices: every used vertex has >= 3
// triangles forming one closed fan (IsClosedFan). Then every edge lies in exactly two
// triangles traversed in opposite directions: closed, oriented, no boundary or non-manifold
// edge, no non-manifold vertex, no triangle repeating a corner. No two triangles share a
// corner set either: at a shared corner they would form a fan of two (opposite windings) or
// repeat an x (equal windings). Fills every field of `s` but `components` and `genus` and
// returns true; returns false (s unspecified) for any other mesh, which the general passes
// then measure.
bool ClosedManifoldStats(const Mesh& mesh, bool parallel, std::vector<char>& used, MeshStats& s) {
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  if (nt == 0 || 3 * nt >= UINT32_MAX || nv >= UINT32_MAX) return false;
  std::unique_ptr<std::uint32_t[]> offset;
  std::unique_ptr<Corner[]> corner;
  BuildCorners(mesh, parallel, offset, corner, s.degenerate_triangles);
  used.resize(nv);  // every element written below
  std::size_t bad = 0, used_count = 0;
  bool finite = true;
  // The bounds of the used vertices in the same pass (session 14; BoundsOfUsed's pass
  // before): per block of vertices in index order, merged in block order (mesh.h ComputeBounds:
  // the zero kept of 0.0 and -0.0 is the one pass's).
  std::vector<detail::PointBounds> part;
#pragma omp parallel if (parallel) reduction(+ : bad, used_count) reduction(&& : finite)
  {
    const auto blocks = static_cast<std::size_t>(omp_get_num_threads());
    const auto id = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    part.resize(blocks);
    std::vector<Corner> scratch;
    detail::PointBounds box;
    for (std::size_t v = nv * id / blocks, e = nv * (id + 1) / blocks; v < e; ++v) {
      const std::uint32_t b = offset[v], k = offset[v + 1] - b;
      used[v] = k != 0;
      if (k == 0) continue;
      ++used_count;
      if (!IsClosedFan(corner.get() + b, k, static_cast<std::uint32_t>(v), scratch)) ++bad;
      box.Add(mesh.positions[v]);
    }
    finite = finite && box.finite;
    part[id] = box;
  }
  if (bad) return false;
  s.vertices_used = used_count;
  s.unreferenced_vertices = nv - used_count;
  // A non-finite coordinate (no reader lets one through): BoundsOfUsed's one pass.
  s.bbox = finite ? detail::MergeInOrder(part) : detail::BoundsOfUsed(mesh, used, parallel);
  s.closed = s.oriented = true;  // boundary, non-manifold and duplicate counts stay 0
  return true;
}

// Every other mesh: four independent serial parts as OpenMP sections (sections write
// disjoint records), then the per-vertex fan count as a parallel loop. Returns the number of
// distinct edges.
std::size_t GeneralStats(const Mesh& mesh, bool parallel, std::vector<char>& used,
                         std::vector<HalfEdge>& he, detail::UnionFind& uf, MeshStats& s) {
  detail::VertexTriangles vt;
  MeshStats edge_part;
  std::size_t edges = 0;
#pragma omp parallel sections if (parallel)
  {
#pragma omp section
    {
      s.bbox = ComputeBounds(mesh);
      CountTriangleDefects(mesh, used, s);
    }
#pragma omp section
    {
      he = detail::SortedHalfEdges(mesh);
      edges = CountEdges(mesh, he, edge_part);
    }
#pragma omp section
    vt = detail::BuildVertexTriangles(mesh);
#pragma omp section
    for (const Tri& t : mesh.triangles) {
      uf.Union(t[0], t[1]);
      uf.Union(t[1], t[2]);
    }
  }
  s.boundary_edges = edge_part.boundary_edges;
  s.nonmanifold_edges = edge_part.nonmanifold_edges;
  s.boundary_loops = edge_part.boundary_loops;
  s.closed = edge_part.closed;
  s.oriented = edge_part.oriented;
  s.nonmanifold_vertices = CountNonmanifoldVertices(mesh, vt, parallel);
  return edges;
}

}  // namespace

MeshStats ComputeMeshStats(const Mesh& mesh) {
  const LargeBlocksOnHugePages huge_pages;  // the corners (core/large_blocks_on_huge_pages.h)
  MeshStats s;
  const std::size_t nv = mesh.positions.size();
  s.vertices = nv;
  s.triangles = mesh.triangles.size();

  std::vector<char> used;
  std::vector<HalfEdge> he;  // the general path's sorted half-edges
  std::size_t edges = 0;     // distinct edges
  detail::UnionFind uf(nv);  // components: triangles connected through a vertex
  const bool parallel = mesh.triangles.size() >= 20000;
  const bool clean = ClosedManifoldStats(mesh, parallel, used, s);
  if (clean) {
    edges = 3 * mesh.triangles.size() / 2;  // every edge in exactly two triangles
    detail::UniteTriangles(mesh, parallel, uf);
  } else {
    s = MeshStats{};
    s.vertices = nv;
    s.triangles = mesh.triangles.size();
    edges = GeneralStats(mesh, parallel, used, he, uf, s);
  }

  // Components, numbered in order of their lowest used vertex: a set's root is its lowest
  // vertex (UnionFind), used when any member is (only triangles' corners are joined), so the
  // count is the used roots' (a read-only pass: no Find, no per-vertex array).
  std::size_t ncomp = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v] && uf.IsRoot(static_cast<std::uint32_t>(v))) ++ncomp;
  s.components = ncomp;

  // Genus from the Euler characteristic of each component (closed, manifold meshes only).
  if (s.closed && s.nonmanifold_edges == 0 && s.nonmanifold_vertices == 0 &&
      s.degenerate_triangles == 0) {
    std::vector<long long> V(ncomp, 0), E(ncomp, 0), F(ncomp, 0);
    if (ncomp == 1) {  // the usual input: the totals, no per-element pass
      V[0] = static_cast<long long>(s.vertices_used);
      E[0] = static_cast<long long>(edges);
      F[0] = static_cast<long long>(mesh.triangles.size());
    } else {
      // Every used vertex's component number (its root's: the root comes first).
      std::vector<std::uint32_t> comp(nv, UINT32_MAX);
      std::uint32_t next = 0;
      for (std::size_t v = 0; v < nv; ++v) {
        if (!used[v]) continue;
        const std::uint32_t r = uf.Find(static_cast<std::uint32_t>(v));
        comp[v] = r == v ? next++ : comp[r];
      }
      for (std::size_t v = 0; v < nv; ++v)
        if (used[v]) ++V[comp[v]];
      for (const Tri& t : mesh.triangles) ++F[comp[t[0]]];
      if (clean)  // every edge in exactly two triangles of its component
        for (std::size_t c = 0; c < ncomp; ++c) E[c] = 3 * F[c] / 2;
      for (std::size_t i = 0; i < he.size();) {
        std::size_t j = i;
        while (j < he.size() && he[j].key == he[i].key) ++j;
        ++E[comp[detail::KeyLo(he[i].key)]];
        i = j;
      }
    }
    long long g = 0;
    bool integral = true;
    for (std::size_t c = 0; c < ncomp; ++c) {
      long long chi = V[c] - E[c] + F[c];
      if ((2 - chi) % 2 != 0) integral = false;
      g += (2 - chi) / 2;
    }
    if (integral) s.genus = g;
  }
  return s;
}

}  // namespace st
