#include "shading/solve_screened_poisson.h"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace st {
namespace {

constexpr std::int64_t kBlock = 4096;
// Below this many free rows one thread does it all: a parallel region costs more than the
// work (and much more on a loaded machine).
constexpr std::int64_t kParallelMin = 32768;

// Per-block partials of up to three sums (and a max), added in block order: the same bits
// for any thread count (a max is exact in any order).
using Partial = ScreenedPoissonBlockSums;

// The per-block partials added in block order (c is a max).
Partial SumInOrder(const std::vector<Partial>& partial) {
  Partial s;
  for (const Partial& p : partial) {
    s.a += p.a;
    s.b += p.b;
    s.c = std::max(s.c, p.c);  // c is a max
  }
  return s;
}

template <typename F>
Partial Blocks(std::int64_t n, std::vector<Partial>& partial, F f) {
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  partial.resize(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t b = 0; b < nb; ++b)
    partial[static_cast<std::size_t>(b)] = f(b * kBlock, std::min(n, (b + 1) * kBlock));
  return SumInOrder(partial);
}

// Blocks in block order on this thread (the same partial sums and order as Blocks), for a pass
// whose rows also accumulate across blocks (UpdateRows with the restriction).
template <typename F>
Partial SerialBlocks(std::int64_t n, std::vector<Partial>& partial, F f) {
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  partial.resize(static_cast<std::size_t>(nb));
  for (std::int64_t b = 0; b < nb; ++b)
    partial[static_cast<std::size_t>(b)] = f(b * kBlock, std::min(n, (b + 1) * kBlock));
  return SumInOrder(partial);
}

// The free rows as their own system (the workspace's members): rows renumbered 0..m in
// vertex order, only edges between free rows with a weight > 0, the fixed neighbours' share
// moved into b.
using Compact = ScreenedPoissonWorkspace;
constexpr std::int32_t kFixedZero = -1, kHeld = -2;

// Row i's diagonal w_i + Σ λ_ij (all neighbours, fixed ones included).
double Diagonal(const ScreenedPoissonProblem& P, std::int64_t i) {
  const VertexGraph& g = *P.graph;
  double d = P.data_weight[i];
  for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) d += P.edge_weight[k];
  return d;
}

// Whether row i has any weight (its diagonal is > 0: the weights are ≥ 0), without summing.
bool HasWeight(const ScreenedPoissonProblem& P, std::int64_t i) {
  if (P.data_weight[i] > 0) return true;
  const VertexGraph& g = *P.graph;
  for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k)
    if (P.edge_weight[k] > 0) return true;
  return false;
}

// The compact index of every vertex: its row, or kFixedZero (no weight at all: x = 0) or
// kHeld (x = its target).
void FixRows(const ScreenedPoissonProblem& P, std::int64_t n, Compact& c) {
  std::vector<std::int32_t>& index = c.index;
  index.resize(static_cast<std::size_t>(n));
  // Per block: mark the free rows (0) and the fixed ones; then number in vertex order.
  Blocks(n, c.partial, [&](std::int64_t lo, std::int64_t hi) {
    for (std::int64_t i = lo; i < hi; ++i) {
      const bool held = !P.held.empty() && P.held[i];
      index[i] = !HasWeight(P, i) ? kFixedZero : held ? kHeld : 0;
    }
    return Partial{};
  });
  c.vertex.clear();
  c.fixed_vertex.clear();
  for (std::int64_t i = 0; i < n; ++i) {
    if (index[i] >= 0) {
      index[i] = static_cast<std::int32_t>(c.vertex.size());
      c.vertex.push_back(static_cast<std::uint32_t>(i));
    } else {
      c.fixed_vertex.push_back(static_cast<std::uint32_t>(i));
    }
  }
}

// The fixed rows' values in x (held: the target; no weight at all: 0).
void SetFixed(const ScreenedPoissonProblem& P, const Compact& c, std::vector<double>& x) {
  const std::int64_t n = static_cast<std::int64_t>(c.fixed_vertex.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint32_t i = c.fixed_vertex[k];
    x[i] = c.index[i] == kHeld ? P.target[i] : 0.0;
  }
}

// The compact system's rows: entries (free neighbours with a weight > 0), diagonal,
// preconditioner, and one weight for all entries when they share it.
void AssembleRows(const ScreenedPoissonProblem& P, Compact& c) {
  const VertexGraph& g = *P.graph;
  const std::vector<std::int32_t>& index = c.index;
  const std::int64_t m = static_cast<std::int64_t>(c.vertex.size());
  c.begin.assign(static_cast<std::size_t>(m) + 1, 0);
  c.fixed_begin.assign(static_cast<std::size_t>(m) + 1, 0);
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::int64_t r = 0; r < m; ++r) {
    const std::uint32_t i = c.vertex[r];
    std::uint32_t count = 0, fixed = 0;
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) {
      const bool weighted = P.edge_weight[k] > 0, free = index[g.nbr[k]] >= 0;
      count += weighted && free;
      fixed += weighted && !free;
    }
    c.begin[r + 1] = count;
    c.fixed_begin[r + 1] = fixed;
  }
  for (std::int64_t r = 0; r < m; ++r) {
    c.begin[r + 1] += c.begin[r];
    c.fixed_begin[r + 1] += c.fixed_begin[r];
  }
  c.fixed_edge.resize(c.fixed_begin[m]);
  c.col.resize(c.begin[m]);
  c.weight.resize(c.begin[m]);
  c.diag.resize(static_cast<std::size_t>(m));
  c.inv_diag.resize(static_cast<std::size_t>(m));
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::int64_t r = 0; r < m; ++r) {
    const std::uint32_t i = c.vertex[r];
    std::uint32_t out = c.begin[r], fixed = c.fixed_begin[r];
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) {
      const std::uint32_t j = g.nbr[k];
      const double w = P.edge_weight[k];
      if (w > 0 && index[j] >= 0) {
        c.col[out] = static_cast<std::uint32_t>(index[j]);
        c.weight[out++] = static_cast<float>(w);
      } else if (w > 0) {
        c.fixed_edge[fixed++] = k;
      }
    }
    c.diag[r] = Diagonal(P, i);
    c.inv_diag[r] = static_cast<float>(1.0 / c.diag[r]);
  }
  // One weight on every edge (the offsets' λ, the blend's 1): no weight array to stream.
  c.uniform = 0;
  if (!c.weight.empty()) {
    const float w0 = c.weight[0];
    const Partial other = Blocks(static_cast<std::int64_t>(c.weight.size()), c.partial,
                                 [&](std::int64_t lo, std::int64_t hi) {
                                   Partial t;
                                   for (std::int64_t k = lo; k < hi; ++k) t.a += c.weight[k] != w0;
                                   return t;
                                 });
    if (other.a == 0) {
      c.uniform = w0;
      c.weight.clear();
    }
  }
}

// The right-hand side, and the range of what the solution is a weighted mean of: the data
// rows' targets and the fixed neighbours' values (discrete maximum principle: every free
// value lies inside it).
void AssembleRhs(const ScreenedPoissonProblem& P, const std::vector<double>& x, Compact& c) {
  const VertexGraph& g = *P.graph;
  const std::int64_t m = static_cast<std::int64_t>(c.vertex.size());
  c.b.resize(static_cast<std::size_t>(m));
  const std::int64_t nb = (m + kBlock - 1) / kBlock;
  c.lo_hi.resize(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::int64_t blk = 0; blk < nb; ++blk) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::int64_t r = blk * kBlock; r < std::min(m, (blk + 1) * kBlock); ++r) {
      const std::uint32_t i = c.vertex[r];
      double b = P.data_weight[i] * P.target[i];
      if (P.data_weight[i] > 0) lo = std::min(lo, P.target[i]), hi = std::max(hi, P.target[i]);
      // The weighted edges to fixed vertices, in the graph's order (AssembleRows).
      for (std::uint32_t f = c.fixed_begin[r]; f < c.fixed_begin[r + 1]; ++f) {
        const std::uint32_t k = c.fixed_edge[f], j = g.nbr[k];
        b += P.edge_weight[k] * x[j];
        lo = std::min(lo, x[j]), hi = std::max(hi, x[j]);
      }
      c.b[r] = b;
    }
    c.lo_hi[static_cast<std::size_t>(blk)] = {lo, hi, 0};
  }
  c.lo = INFINITY, c.hi = -INFINITY;
  for (const Partial& p : c.lo_hi) c.lo = std::min(c.lo, p.a), c.hi = std::max(c.hi, p.b);
}

// (A v)_r of the compact system: the diagonal times v_r minus the free neighbours.
template <bool kUniform>
inline double Row(const Compact& c, const std::vector<double>& v, std::int64_t r) {
  if constexpr (kUniform) {
    double s = 0;
    for (std::uint32_t k = c.begin[r]; k < c.begin[r + 1]; ++k) s += v[c.col[k]];
    return c.diag[r] * v[r] - c.uniform * s;
  } else {
    double s = c.diag[r] * v[r];
    for (std::uint32_t k = c.begin[r]; k < c.begin[r + 1]; ++k) s -= c.weight[k] * v[c.col[k]];
    return s;
  }
}

// Rows [lo, hi) of q = A p and their share of p·q. Row<kUniform>'s sums, row after row with
// every array as a local pointer (parameters: nothing a store to q could alias is reloaded)
// and each row's entries following the last row's (its begin is the last row's end): the
// same additions in the same order, so the same bits, with half the instructions per row
// outside the entries' loop (session 13).
template <bool kUniform>
double ProductRows(const std::uint32_t* begin, const std::uint32_t* col, const float* weight,
                   const double* diag, double u, const double* p, double* q, std::int64_t lo,
                   std::int64_t hi) {
  double dot = 0;
  const std::uint32_t* j = col + begin[lo];  // the next entry
  for (std::int64_t r = lo; r < hi; ++r) {
    const std::uint32_t* const end = col + begin[r + 1];
    double s;
    if constexpr (kUniform) {
      // The entries in order, the last (up to) 8 through one jump into the switch (most rows
      // of a triangle mesh have 4–8 free neighbours): no loop test per entry.
      double sum = 0;
      for (; end - j > 8; ++j) sum += p[*j];
      // clang-format off
      switch (end - j) {
        case 8: sum += p[end[-8]]; [[fallthrough]];
        case 7: sum += p[end[-7]]; [[fallthrough]];
        case 6: sum += p[end[-6]]; [[fallthrough]];
        case 5: sum += p[end[-5]]; [[fallthrough]];
        case 4: sum += p[end[-4]]; [[fallthrough]];
        case 3: sum += p[end[-3]]; [[fallthrough]];
        case 2: sum += p[end[-2]]; [[fallthrough]];
        case 1: sum += p[end[-1]]; [[fallthrough]];
        default: break;
      }
      // clang-format on
      j = end;
      s = diag[r] * p[r] - u * sum;
    } else {
      const float* w = weight + (j - col);
      s = diag[r] * p[r];
      for (; j < end; ++j, ++w) s -= *w * p[*j];
    }
    q[r] = s;
    dot += p[r] * s;
  }
  return dot;
}

// q = A p, returning p·q (block sums): CG's product.
template <bool kUniform>
double ProductDot(Compact& c) {
  const std::uint32_t* begin = c.begin.data();
  const std::uint32_t* col = c.col.data();
  const float* weight = c.weight.data();
  const double* diag = c.diag.data();
  const double* p = c.p.data();
  double* q = c.q.data();
  const double u = c.uniform;
  return Blocks(static_cast<std::int64_t>(c.p.size()), c.partial,
                [=](std::int64_t lo, std::int64_t hi) {
                  Partial t;
                  t.a = ProductRows<kUniform>(begin, col, weight, diag, u, p, q, lo, hi);
                  return t;
                })
      .a;
}

void Assemble(const ScreenedPoissonProblem& P, Compact& c) {
  c.structure = 0;
  c.levels.clear();  // rebuilt by the next multilevel solve
  FixRows(P, static_cast<std::int64_t>(P.graph->vertex_count()), c);
  AssembleRows(P, c);
  c.structure = P.structure;
}

// ---- aggregation preconditioner ----
using Level = ScreenedPoissonLevel;
constexpr std::uint32_t kNoAggregate = 0xffffffffu;
constexpr std::int64_t kCoarsest = 256;  // rows: below, the level is the coarsest
constexpr int kCoarsestSweeps = 8;
constexpr double kOmega = 2.0 / 3;  // damped Jacobi

// Greedy aggregation in row order (Vaněk et al.): a row whose neighbours are all free starts
// an aggregate with them; the rows left join the aggregate of their first aggregated
// neighbour. Serial: the same aggregates for any thread count.
void Aggregate(std::int64_t n, const std::vector<std::uint32_t>& begin,
               const std::vector<std::uint32_t>& col, Level& L) {
  std::vector<std::uint32_t>& agg = L.aggregate;
  agg.assign(static_cast<std::size_t>(n), kNoAggregate);
  std::uint32_t nc = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    if (agg[i] != kNoAggregate) continue;
    bool free = true;
    for (std::uint32_t k = begin[i]; k < begin[i + 1] && free; ++k)
      free = agg[col[k]] == kNoAggregate;
    if (!free) continue;
    agg[i] = nc;
    for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k) agg[col[k]] = nc;
    ++nc;
  }
  for (std::int64_t i = 0; i < n; ++i) {
    if (agg[i] != kNoAggregate) continue;
    for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k)
      if (agg[col[k]] != kNoAggregate) {
        agg[i] = agg[col[k]];
        break;
      }
    if (agg[i] == kNoAggregate) agg[i] = nc++;
  }
  L.member_begin.assign(nc + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) ++L.member_begin[agg[i] + 1];
  for (std::uint32_t a = 0; a < nc; ++a) L.member_begin[a + 1] += L.member_begin[a];
  L.member.resize(static_cast<std::size_t>(n));
  std::vector<std::uint32_t> fill(L.member_begin.begin(), L.member_begin.end() - 1);
  for (std::int64_t i = 0; i < n; ++i) L.member[fill[agg[i]]++] = static_cast<std::uint32_t>(i);
}

// The Galerkin system of L's aggregates over the finer system (begin, col, weight(k), diag):
// summed member by member in row order, entries in order of first appearance.
template <typename W>
void Galerkin(const std::vector<std::uint32_t>& begin, const std::vector<std::uint32_t>& col,
              W weight, const std::vector<double>& diag, Level& L) {
  const std::size_t nc = L.member_begin.size() - 1;
  L.begin.assign(nc + 1, 0);
  L.col.clear();
  L.weight.clear();
  L.col.reserve(begin.back() / 2);
  L.weight.reserve(begin.back() / 2);
  L.diag.assign(nc, 0.0);
  L.inv_diag.resize(nc);
  std::vector<std::int64_t> pos(nc, -1);
  std::vector<std::pair<std::uint32_t, double>> row;
  for (std::size_t I = 0; I < nc; ++I) {
    row.clear();
    double d = 0;
    for (std::uint32_t m = L.member_begin[I]; m < L.member_begin[I + 1]; ++m) {
      const std::uint32_t i = L.member[m];
      d += diag[i];
      for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k) {
        const std::uint32_t J = L.aggregate[col[k]];
        const double w = weight(k);
        if (J == I) {
          d -= w;
        } else if (pos[J] < 0) {
          pos[J] = static_cast<std::int64_t>(row.size());
          row.push_back({J, w});
        } else {
          row[static_cast<std::size_t>(pos[J])].second += w;
        }
      }
    }
    for (const auto& e : row) {
      pos[e.first] = -1;
      L.col.push_back(e.first);
      L.weight.push_back(e.second);
    }
    L.begin[I + 1] = static_cast<std::uint32_t>(L.col.size());
    L.diag[I] = d;
    L.inv_diag[I] = d > 0 ? 1.0 / d : 0.0;
  }
  L.b.resize(nc);
  L.x.resize(nc);
  L.t.resize(nc);
}

void BuildLevels(Compact& c) {
  c.levels.clear();
  const std::int64_t m = static_cast<std::int64_t>(c.vertex.size());
  {
    Level L;
    Aggregate(m, c.begin, c.col, L);
    if (c.weight.empty())
      Galerkin(
          c.begin, c.col, [&](std::uint32_t) { return double(c.uniform); }, c.diag, L);
    else
      Galerkin(
          c.begin, c.col, [&](std::uint32_t k) { return double(c.weight[k]); }, c.diag, L);
    c.levels.push_back(std::move(L));
  }
  while (static_cast<std::int64_t>(c.levels.back().diag.size()) > kCoarsest &&
         c.levels.size() < 12) {
    const Level& F = c.levels.back();
    const std::int64_t n = static_cast<std::int64_t>(F.diag.size());
    Level L;
    Aggregate(n, F.begin, F.col, L);
    if (static_cast<std::int64_t>(L.member_begin.size() - 1) * 10 > n * 8) break;  // stalls
    Galerkin(
        F.begin, F.col, [&](std::uint32_t k) { return F.weight[k]; }, F.diag, L);
    c.levels.push_back(std::move(L));
  }
  c.z.resize(static_cast<std::size_t>(m));
}

// t = b − A x on a coarse level (each row: the diagonal term first, then the entries in
// order), every array a local pointer (nothing reloaded per row; the same bits).
void CoarseResidual(Level& L, bool par) {
  const std::int64_t n = static_cast<std::int64_t>(L.diag.size());
  const std::uint32_t *begin = L.begin.data(), *col = L.col.data();
  const double *weight = L.weight.data(), *diag = L.diag.data(), *b = L.b.data();
  const double* x = L.x.data();
  double* t = L.t.data();
#pragma omp parallel for schedule(static) if (par)
  for (std::int64_t r = 0; r < n; ++r) {
    double s = diag[r] * x[r];
    for (std::uint32_t k = begin[r]; k < begin[r + 1]; ++k) s -= weight[k] * x[col[k]];
    t[r] = b[r] - s;
  }
}

// C.b = P^T v: each aggregate's sum over its members (ascending), from 0.
void Restrict(const double* v, Level& C) {
  const std::int64_t nc = static_cast<std::int64_t>(C.diag.size());
  const std::uint32_t* member_begin = C.member_begin.data();
  const std::uint32_t* member = C.member.data();
  double* b = C.b.data();
#pragma omp parallel for schedule(static) if (nc >= kParallelMin)
  for (std::int64_t I = 0; I < nc; ++I) {
    double sum = 0;
    for (std::uint32_t k = member_begin[I]; k < member_begin[I + 1]; ++k) sum += v[member[k]];
    b[I] = sum;
  }
}

// x_l ≈ A_l⁻¹ b_l by one symmetric V-cycle (damped Jacobi from 0, coarse correction, damped
// Jacobi); the coarsest level by a fixed number of sweeps. Linear in b: a fixed operator.
void CoarseCycle(std::vector<Level>& levels, std::size_t l) {
  constexpr double omega = kOmega;
  Level& L = levels[l];
  const std::int64_t n = static_cast<std::int64_t>(L.diag.size());
  const bool par = n >= kParallelMin;
  // The level's vectors as locals (the same operations in the same order).
  double *x = L.x.data(), *t = L.t.data();
  const double *b = L.b.data(), *inv_diag = L.inv_diag.data();
#pragma omp parallel for schedule(static) if (par)
  for (std::int64_t r = 0; r < n; ++r) x[r] = omega * b[r] * inv_diag[r];
  if (l + 1 == levels.size()) {
    for (int sweep = 0; sweep < kCoarsestSweeps; ++sweep) {
      CoarseResidual(L, false);
      for (std::int64_t r = 0; r < n; ++r) x[r] += omega * t[r] * inv_diag[r];
    }
    return;
  }
  CoarseResidual(L, par);
  Level& C = levels[l + 1];
  Restrict(t, C);
  CoarseCycle(levels, l + 1);
  const double* cx = C.x.data();
  const std::uint32_t* aggregate = C.aggregate.data();
#pragma omp parallel for schedule(static) if (par)
  for (std::int64_t r = 0; r < n; ++r) x[r] += cx[aggregate[r]];
  CoarseResidual(L, par);
#pragma omp parallel for schedule(static) if (par)
  for (std::int64_t r = 0; r < n; ++r) x[r] += omega * t[r] * inv_diag[r];
}

// z = M r on the fine (compact) system, returning r·z (block sums): the additive two-level
// form z = ω D⁻¹ r + P M_c P^T r, M_c ≈ A_c⁻¹ one V-cycle of the coarse levels. Symmetric
// positive definite (a sum of two, the V-cycle's damped Jacobi convergent: ω λ_max(D⁻¹A) ≤
// 4/3 < 2 for these diagonally dominant systems), so CG stays CG. Additive rather than a
// fine-level V-cycle: no matrix product on the fine rows (measured: 1.3× a Jacobi iteration's
// cost, against about 3× with smoothing on the fine rows; docs/shading.md "Solver").
// `restricted`: C.b = P^T r already (CG's update pass folded it in).
double Precondition(Compact& c, bool restricted) {
  const std::int64_t m = static_cast<std::int64_t>(c.r.size());
  const double* r = c.r.data();
  double* z = c.z.data();
  const float* inv_diag = c.inv_diag.data();
  Level& C = c.levels.front();
  if (!restricted) Restrict(r, C);
  CoarseCycle(c.levels, 0);
  const double* cx = C.x.data();
  const std::uint32_t* aggregate = C.aggregate.data();
  return Blocks(m, c.partial,
                [=](std::int64_t lo, std::int64_t hi) {
                  Partial s;
                  for (std::int64_t k = lo; k < hi; ++k) {
                    z[k] = kOmega * r[k] * inv_diag[k] + cx[aggregate[k]];
                    s.a += r[k] * z[k];
                  }
                  return s;
                })
      .a;
}

// The two preconditioners as CG sees them. Jacobi is pointwise: z_k = r_k / A_kk is formed
// row by row inside CG's own passes (no z vector, no extra pass over the rows). The
// aggregation preconditioner is not: Apply forms z = M r over all rows (Precondition) and
// returns r·z.
struct JacobiPreconditioner {
  static constexpr bool kPointwise = true;
  static double Apply(Compact&, bool) { return 0; }  // never called: z is formed row by row
};
struct AggregationPreconditioner {
  static constexpr bool kPointwise = false;
  static double Apply(Compact& c, bool restricted) { return Precondition(c, restricted); }
};

// Rows [lo, hi) of CG's update x += α p, r −= α q, with their share of the residual's sums
// (a = r·z when pointwise, b = r·r, c = max |r_i| / A_ii: add_residual's), every array a
// parameter so that nothing is reloaded per row (the same operations in the same order).
// kRestrict: each new r_k also added to its aggregate's coarse right-hand side (cb[aggregate[k]],
// zeroed before the pass): run over the rows in order, that is Restrict's sum, each
// aggregate's members ascending from 0, so the same bits without the restriction's own pass
// over r (serial passes only: SerialBlocks).
template <bool kPointwise, bool kRestrict>
Partial UpdateRows(double alpha, const double* p, const double* q, const float* inv_diag, double* x,
                   double* r, const std::uint32_t* aggregate, double* cb, std::int64_t lo,
                   std::int64_t hi) {
  double a = 0, b = 0, c = 0;
  for (std::int64_t k = lo; k < hi; ++k) {
    x[k] += alpha * p[k];
    const double rk = r[k] -= alpha * q[k];
    const double zk = rk * inv_diag[k];
    if constexpr (kPointwise) a += rk * zk;
    b += rk * rk;
    c = std::max(c, std::abs(zk));
    if constexpr (kRestrict) cb[aggregate[k]] += rk;
  }
  return Partial{a, b, c};
}

// Preconditioned CG on the compact system from x until max_i |r_i| / A_ii ≤ stop or
// ‖r‖₂² ≤ rr_stop (the same rule for every preconditioner M). Per iteration: q = A p with
// p·q; x, r with r·r and max |r_i| / A_ii (and r·z when M is pointwise); z = M r with r·z
// (M not pointwise); p = z + β p.
template <bool kUniform, typename M>
void ConjugateGradient(Compact& c, double stop, double rr_stop, int max_iterations,
                       ConjugateGradientStats& st) {
  std::vector<double>& x = c.x;
  const std::int64_t m = static_cast<std::int64_t>(x.size());
  c.r.resize(x.size()), c.p.resize(x.size()), c.q.resize(x.size());
  std::vector<double>&r = c.r, &p = c.p, &q = c.q, &z = c.z;
  std::vector<Partial>& partial = c.partial;
  // Row k's share of the residual's sums (a = r·z when pointwise, b = r·r, c = max |r_i| / A_ii),
  // added in the same pass that updates r (one pass over the rows, as before session 10).
  auto add_residual = [&](Partial& t, std::int64_t k) {
    const double zk = r[k] * c.inv_diag[k];
    if constexpr (M::kPointwise) t.a += r[k] * zk;
    t.b += r[k] * r[k];
    t.c = std::max(t.c, std::abs(zk));
  };
  Partial s = Blocks(m, partial, [&](std::int64_t lo, std::int64_t hi) {
    Partial t;
    for (std::int64_t k = lo; k < hi; ++k) {
      r[k] = c.b[k] - Row<kUniform>(c, x, k);
      if constexpr (M::kPointwise) p[k] = r[k] * c.inv_diag[k];
      add_residual(t, k);
    }
    return t;
  });
  auto done = [&] { return s.c <= stop || s.b <= rr_stop; };
  double rz = s.a;
  if (!M::kPointwise && !done()) {
    rz = M::Apply(c, false);
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
    for (std::int64_t k = 0; k < m; ++k) p[k] = z[k];
  }
  // The passes below with the vectors' data as locals (no reload per row; same bits).
  double *xd = x.data(), *rd = r.data(), *pd = p.data();
  const double* qd = q.data();
  const float* inv_diag = c.inv_diag.data();
  // Where the passes run on this thread alone (a small system, one thread, or inside another
  // parallel region: the bake's offsets solves), the update pass also forms the coarse
  // right-hand side P^T r (UpdateRows kRestrict): one pass over r less per iteration, the same
  // bits as the parallel passes (session 13).
  const bool fold =
      !M::kPointwise && (m < kParallelMin || omp_get_max_threads() == 1 || omp_in_parallel());
  const std::uint32_t* aggregate = fold ? c.levels.front().aggregate.data() : nullptr;
  double* cb = fold ? c.levels.front().b.data() : nullptr;
  const std::size_t nc = fold ? c.levels.front().b.size() : 0;
  while (!done() && st.iterations < max_iterations) {
    const double pq = ProductDot<kUniform>(c);
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    if (fold) {
      std::fill(cb, cb + nc, 0.0);
      s = SerialBlocks(m, partial, [=](std::int64_t lo, std::int64_t hi) {
        return UpdateRows<M::kPointwise, true>(alpha, pd, qd, inv_diag, xd, rd, aggregate, cb, lo,
                                               hi);
      });
    } else {
      s = Blocks(m, partial, [=](std::int64_t lo, std::int64_t hi) {
        return UpdateRows<M::kPointwise, false>(alpha, pd, qd, inv_diag, xd, rd, nullptr, nullptr,
                                                lo, hi);
      });
    }
    ++st.iterations;
    if (done()) break;
    const double rz_new = M::kPointwise ? s.a : M::Apply(c, fold);
    const double beta = rz_new / rz;
    rz = rz_new;
    const double* zd = z.data();
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
    for (std::int64_t k = 0; k < m; ++k) {
      if constexpr (M::kPointwise)
        pd[k] = rd[k] * inv_diag[k] + beta * pd[k];
      else
        pd[k] = zd[k] + beta * pd[k];
    }
  }
  st.max_correction = s.c;
  st.relative_residual = s.b;  // ‖r‖₂², normalized by the caller
}

// Whether a solve of m free rows uses the aggregation levels.
bool UseLevels(const ConjugateGradientOptions& o, std::int64_t m) {
  return o.preconditioner == Preconditioner::kAggregation && m >= o.aggregation_min_rows;
}

}  // namespace

void AssembleScreenedPoisson(const ScreenedPoissonProblem& P, const ConjugateGradientOptions& o,
                             ScreenedPoissonWorkspace* ws) {
  assert(P.graph != nullptr && ws != nullptr && P.structure != 0);
  assert(P.edge_weight.size() == P.graph->nbr.size());
  assert(P.data_weight.size() == P.graph->vertex_count());
  Assemble(P, *ws);
  if (UseLevels(o, static_cast<std::int64_t>(ws->vertex.size()))) BuildLevels(*ws);
}

double SolutionQuantum(double lo, double hi, int bits) {
  if (!(hi > lo)) return 0;
  return (hi - lo) / static_cast<double>((std::uint64_t(1) << bits) - 1);
}

ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& P,
                                            const ConjugateGradientOptions& o,
                                            std::vector<double>* xp) {
  ScreenedPoissonWorkspace ws;
  return SolveScreenedPoisson(P, o, xp, &ws);
}

ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& P,
                                            const ConjugateGradientOptions& o,
                                            std::vector<double>* xp, ScreenedPoissonWorkspace* ws) {
  assert(P.graph != nullptr && ws != nullptr);
  const std::size_t nv = P.graph->vertex_count();
  assert(P.edge_weight.size() == P.graph->nbr.size());
  assert(P.data_weight.size() == nv);
  assert(P.target.size() == nv);
  assert(P.held.empty() || P.held.size() == nv);
  assert(o.quantum_bits > 0 && o.quantum_bits < 53 && o.quantum_fraction > 0);
  std::vector<double>& xv = *xp;
  if (xv.size() != nv) xv.assign(nv, 0.0);

  Compact& c = *ws;
  if (P.structure == 0 || c.structure != P.structure || c.index.size() != nv) Assemble(P, c);
  SetFixed(P, c, xv);
  AssembleRhs(P, xv, c);
  const std::int64_t m = static_cast<std::int64_t>(c.vertex.size());
  ConjugateGradientStats st;
  st.free_rows = static_cast<std::size_t>(m);
  st.quantum = SolutionQuantum(c.lo, c.hi, o.quantum_bits);
  if (m == 0) return st;
  if (!(st.quantum > 0)) {
    // Nothing to mix: every free value is the one value in range (all targets and fixed
    // neighbours equal), or 0 where nothing reaches the free rows at all.
    const double v = c.lo <= c.hi ? c.lo : 0.0;
    for (std::uint32_t i : c.vertex) xv[i] = v;
    return st;
  }
  const double bb = Blocks(m, c.partial, [&](std::int64_t lo, std::int64_t hi) {
                      Partial t;
                      for (std::int64_t k = lo; k < hi; ++k) t.a += c.b[k] * c.b[k];
                      return t;
                    }).a;
  c.x.resize(static_cast<std::size_t>(m));
  for (std::int64_t k = 0; k < m; ++k) c.x[k] = xv[c.vertex[k]];
  const double stop = o.quantum_fraction * st.quantum;
  const double rr_stop = o.tolerance * o.tolerance * bb;
  const bool multilevel = UseLevels(o, m);
  if (multilevel && c.levels.empty()) BuildLevels(c);
  if (multilevel && c.weight.empty())
    ConjugateGradient<true, AggregationPreconditioner>(c, stop, rr_stop, o.max_iterations, st);
  else if (multilevel)
    ConjugateGradient<false, AggregationPreconditioner>(c, stop, rr_stop, o.max_iterations, st);
  else if (c.weight.empty())
    ConjugateGradient<true, JacobiPreconditioner>(c, stop, rr_stop, o.max_iterations, st);
  else
    ConjugateGradient<false, JacobiPreconditioner>(c, stop, rr_stop, o.max_iterations, st);
  st.relative_residual = bb > 0 ? std::sqrt(st.relative_residual / bb) : 0.0;
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::int64_t k = 0; k < m; ++k) xv[c.vertex[k]] = c.x[k];
  return st;
}

}  // namespace st
