// Harmonic perceived depth: PCG with an aggregation-multigrid V-cycle (issue 13).
// See harmonic_depth.h for the model and the solver.
#include "depth/harmonic_depth.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <omp.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace st {
namespace {

// Small grids (coarse levels, the depth objective's reduced renders) run serially: there a
// parallel region costs more than the loop, and under load (other processes on the cores)
// OpenMP's barriers dominate — a 128² refinement took 15 s wall with spinning threads and
// 0.5 s with passive ones. Results do not depend on it (per-row partials either way).
constexpr std::size_t kParallelCells = std::size_t(1) << 16;

// One grid level of the operator A = Σ_edges w (e_i − e_j)(e_i − e_j)ᵀ + Σ_i g_i e_i e_iᵀ:
// a weighted graph Laplacian with a "ground" weight for the Dirichlet neighbours.
// Stored in float: the weights are small integers (exact in float; Galerkin sums of unit
// weights stay below 2^24), and the V-cycle is only the preconditioner, so its float
// rounding changes the preconditioner slightly, not the solution (the outer CG runs in
// double, in its flexible form, which tolerates such a preconditioner). Half the memory
// traffic of double: the solver is bandwidth-bound.
struct Level {
  int w = 0, h = 0;
  std::vector<float> wr, wd, g, diag;  // edge to the right / below, ground, diagonal
  std::vector<float> inv;              // 1 / diag at active cells, 0 elsewhere
  std::vector<float> x, b;
  // Per row, the span [lo, hi) holding every active cell (diag > 0): the passes skip the
  // background around the object (a compact index that keeps the 5-point structure).
  std::vector<int> lo, hi;
  std::size_t n() const { return std::size_t(w) * h; }
  void Finish() {
    // Every cell and row written below; x and b cleared outside the spans (they stay 0 there:
    // the sweeps read them with zero weights). Inside the spans every pass writes them
    // before it reads them (the first colour from x = 0, b from the residual or the
    // restriction), so what a previous solve left there is never seen.
    diag.resize(n());
    inv.resize(n());
    lo.resize(h);
    hi.resize(h);
    x.resize(n());
    b.resize(n());
#pragma omp parallel for schedule(static) if (n() >= kParallelCells)
    for (int y = 0; y < h; ++y) {
      int first = w, last = -1;
      for (int xx = 0; xx < w; ++xx) {
        const std::size_t i = std::size_t(y) * w + xx;
        float d = g[i] + wr[i] + wd[i];
        if (xx > 0) d += wr[i - 1];
        if (y > 0) d += wd[i - w];
        diag[i] = d;
        inv[i] = d > 0 ? 1.f / d : 0.f;
        if (d > 0) first = std::min(first, xx), last = xx;
      }
      lo[y] = last >= 0 ? first : 0;
      hi[y] = last + 1;
      for (float* v : {x.data() + std::size_t(y) * w, b.data() + std::size_t(y) * w}) {
        std::fill(v, v + lo[y], 0.f);
        std::fill(v + hi[y], v + w, 0.f);
      }
    }
  }
  // (A v)_i at an active cell, in v's precision.
  template <typename T>
  T Apply(const std::vector<T>& v, int xx, int y) const {
    const std::size_t i = std::size_t(y) * w + xx;
    if (y > 0 && y + 1 < h) return ApplyInterior(v.data(), i);
    T s = diag[i] * v[i];
    if (xx + 1 < w) s -= wr[i] * v[i + 1];
    if (xx > 0) s -= wr[i - 1] * v[i - 1];
    if (y + 1 < h) s -= wd[i] * v[i + w];
    if (y > 0) s -= wd[i - w] * v[i - w];
    return s;
  }
  // The same on a row with rows above and below: no bounds checks. The weight to a cell
  // beyond the row's end is 0 (wr = 0 in the last column), and the cell read there is the
  // next or previous row's, so the product is 0 as the checked form's missing term.
  template <typename T>
  T ApplyInterior(const T* v, std::size_t i) const {
    return diag[i] * v[i] - wr[i] * v[i + 1] - wr[i - 1] * v[i - 1] - wd[i] * v[i + w] -
           wd[i - w] * v[i - w];
  }
#if defined(__SSE2__)
  // ApplyInterior of cells i … i + 3 (float), the same operations in the same order per lane.
  __m128 ApplyInterior4(const float* v, std::size_t i) const {
    __m128 s = _mm_mul_ps(_mm_loadu_ps(diag.data() + i), _mm_loadu_ps(v + i));
    s = _mm_sub_ps(s, _mm_mul_ps(_mm_loadu_ps(wr.data() + i), _mm_loadu_ps(v + i + 1)));
    s = _mm_sub_ps(s, _mm_mul_ps(_mm_loadu_ps(wr.data() + i - 1), _mm_loadu_ps(v + i - 1)));
    s = _mm_sub_ps(s, _mm_mul_ps(_mm_loadu_ps(wd.data() + i), _mm_loadu_ps(v + i + w)));
    return _mm_sub_ps(s, _mm_mul_ps(_mm_loadu_ps(wd.data() + i - w), _mm_loadu_ps(v + i - w)));
  }
#endif
};

constexpr std::size_t kMaxLevels = 16;

// Piecewise-constant interpolation makes the coarse correction too small (its energy is that
// of a staircase, not of the smooth error it stands for); scaling it up is the classic
// remedy for plain aggregation multigrid (Braess 1995 used about 1.8; "over-correction").
// 1.5 halved the CG iterations at 1024² (19 → 10; 2.0: 13) and keeps the V-cycle symmetric
// (one scalar on every level), so it is still a valid CG preconditioner.
constexpr float kOverCorrection = 1.5f;

}  // namespace

// Every array of a solve, kept between calls (see the header).
struct HarmonicWorkspace::Impl {
  // Object runs of the rows (FindFreePixels): per row its first run, then per run its
  // columns [x0, x1), whether it holds a feature, its union-find parent and flags.
  std::vector<std::uint32_t> row_run, run_x0, run_x1, parent, box_lo, box_hi;
  std::vector<std::uint8_t> run_feature, has_feature, run_free;
  std::vector<std::int64_t> row_free, row_featureless;
  std::vector<std::uint8_t> is_free, co, cf;
  std::vector<Level> levels;
  std::vector<double> rhs, rows, rows2, rows3;
  std::vector<double> x;        // the solution
  std::vector<float> e, p, Ap;  // a refinement step's PCG vectors (r is level 0's b)
  std::vector<float> cd, cfall, cwarm;
  HarmonicDepth crop;  // the solve on the bounding box
};

HarmonicWorkspace::HarmonicWorkspace() : impl(std::make_unique<Impl>()) {}
HarmonicWorkspace::~HarmonicWorkspace() = default;
HarmonicWorkspace::HarmonicWorkspace(HarmonicWorkspace&&) noexcept = default;
HarmonicWorkspace& HarmonicWorkspace::operator=(HarmonicWorkspace&&) noexcept = default;

namespace {

// 2×2 aggregation with Galerkin (piecewise-constant) coarse operator: edges inside a block
// vanish, edges between blocks add up, ground weights add up.
void Coarsen(const Level& f, Level& c) {
  c.w = (f.w + 1) / 2;
  c.h = (f.h + 1) / 2;
  c.wr.resize(c.n());  // every cell written below
  c.wd.resize(c.n());
  c.g.resize(c.n());
#pragma omp parallel for schedule(static) if (c.n() >= kParallelCells)
  for (int Y = 0; Y < c.h; ++Y) {
    int X = 0;
    if (Y + 1 < c.h) {
      // Blocks with a coarse cell to the right and below: all four fine cells exist, and the
      // sums below are the general loop's (its first term added to 0, the weights ≥ 0).
      const std::size_t row = std::size_t(2 * Y) * f.w;
      const float *g0 = f.g.data() + row, *g1 = g0 + f.w;
      const float *r0 = f.wr.data() + row, *r1 = r0 + f.w, *d1 = f.wd.data() + row + f.w;
      float *cg = c.g.data() + std::size_t(Y) * c.w, *cr = c.wr.data() + std::size_t(Y) * c.w,
            *cd = c.wd.data() + std::size_t(Y) * c.w;
      for (; X + 1 < c.w; ++X) {
        cg[X] = g0[2 * X] + g0[2 * X + 1] + g1[2 * X] + g1[2 * X + 1];
        cr[X] = r0[2 * X + 1] + r1[2 * X + 1];
        cd[X] = d1[2 * X] + d1[2 * X + 1];
      }
    }
    for (; X < c.w; ++X) {
      const std::size_t I = std::size_t(Y) * c.w + X;
      float g = 0, wr = 0, wd = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int x = 2 * X + dx, y = 2 * Y + dy;
          if (x >= f.w || y >= f.h) continue;
          const std::size_t i = std::size_t(y) * f.w + x;
          g += f.g[i];
          if (dx == 1 || x == f.w - 1) wr += (x + 1 < f.w) ? f.wr[i] : 0.f;
          if (dy == 1 || y == f.h - 1) wd += (y + 1 < f.h) ? f.wd[i] : 0.f;
        }
      c.g[I] = g;
      c.wr[I] = X + 1 < c.w ? wr : 0.f;
      c.wd[I] = Y + 1 < c.h ? wd : 0.f;
    }
  }
  c.Finish();
}

// Row sums of r·x over each row's span, in x order: the preconditioned residual's dot,
// fused into the V-cycle's last sweep (the row is final once its last colour is done).
struct RowDot {
  const std::vector<float>* r = nullptr;
  std::vector<double>* rows = nullptr;
};

// A dot product's partial sums over a row span in kLanes fixed lanes (lane = offset from the
// span's start mod kLanes; a scalar tail in lane 0), combined pairwise: a fixed order of float
// additions for any thread count, which the compiler vectorizes (one chain per lane).
constexpr int kLanes = 8;
struct Lanes {
  float v[kLanes] = {};
  double Total() const {
    return double((v[0] + v[4]) + (v[1] + v[5])) + double((v[2] + v[6]) + (v[3] + v[7]));
  }
};

#if defined(__SSE2__)
// Lanes as two SSE accumulators (lanes 0–3 and 4–7) for loops over kLanes cells at a time:
// lane j adds the products of cells i + j, as the scalar form does (the compiler kept that
// form scalar). Stored back before the scalar tail adds to lane 0.
struct LaneSums {
  __m128 lo = _mm_setzero_ps(), hi = _mm_setzero_ps();
  void Add(__m128 a, __m128 b) {
    lo = _mm_add_ps(lo, a);
    hi = _mm_add_ps(hi, b);
  }
  void Store(Lanes& t) const {
    _mm_storeu_ps(t.v, lo);
    _mm_storeu_ps(t.v + 4, hi);
  }
};
#endif

#if defined(__SSE2__)
// A sweep updates every second cell of a row: four of them (i, i + 2, i + 4, i + 6) per SSE
// vector, their operands taken from two unaligned loads of eight floats each (Even: lanes
// 0, 2, 4, 6; Odd: 1, 3, 5, 7). Each lane computes what the scalar loop computes for its cell,
// the same float operations in the same order (no FMA without -mfma), so the same bits; the
// four results are stored one by one (the other colour's cells are never written).
inline __m128 Even(const float* p) {
  return _mm_shuffle_ps(_mm_loadu_ps(p), _mm_loadu_ps(p + 4), _MM_SHUFFLE(2, 0, 2, 0));
}
inline __m128 Odd(const float* p) {
  return _mm_shuffle_ps(_mm_loadu_ps(p), _mm_loadu_ps(p + 4), _MM_SHUFFLE(3, 1, 3, 1));
}
// [before₃, v₀, v₁, v₂].
inline __m128 ShiftInLast(__m128 before, __m128 v) {
  const __m128 t = _mm_shuffle_ps(before, v, _MM_SHUFFLE(0, 0, 3, 3));  // b3 b3 v0 v0
  return _mm_shuffle_ps(t, v, _MM_SHUFFLE(2, 1, 2, 0));                  // b3 v0 v1 v2
}
inline void StoreEven(float* p, __m128 v) {
  alignas(16) float t[4];
  _mm_store_ps(t, v);
  p[0] = t[0], p[2] = t[1], p[4] = t[2], p[6] = t[3];
}
#endif

// One row of a red-black Gauss–Seidel sweep of one colour on A x = b (the row's span): each
// x_i from its four neighbours (its own old value is never read).
inline void RelaxRow(Level& L, int y, int colour) {
  const int x0 = L.lo[y] + ((y + L.lo[y] + colour) & 1);
  if (y > 0 && y + 1 < L.h) {
    // Interior row: branch-free (inactive cells have b = 0, zero weights and inv = 0).
    float* X = L.x.data();
    const float *B = L.b.data(), *R = L.wr.data(), *D = L.wd.data(), *I = L.inv.data();
    const std::size_t w = L.w;
    std::size_t i = std::size_t(y) * w + x0;
    const std::size_t e = std::size_t(y) * w + L.hi[y];
#if defined(__SSE2__)
    // Four cells while the loads (up to i + 7, and i + 7 below) stay inside the row's span.
    // The left neighbours are the right ones shifted by a lane (the first from the vector
    // before): a load over the cells just stored would wait for those stores.
    __m128 right_before = _mm_set1_ps(X[i - 1]);
    for (; i + 8 <= e; i += 8) {
      const __m128 right = Odd(X + i);
      const __m128 left = ShiftInLast(right_before, right);
      right_before = right;
      __m128 s = _mm_add_ps(Even(B + i), _mm_mul_ps(Even(R + i), right));
      s = _mm_add_ps(s, _mm_mul_ps(Odd(R + i - 2), left));
      s = _mm_add_ps(s, _mm_mul_ps(Even(D + i), Even(X + i + w)));
      s = _mm_add_ps(s, _mm_mul_ps(Even(D + i - w), Even(X + i - w)));
      StoreEven(X + i, _mm_mul_ps(s, Even(I + i)));
    }
#endif
    for (; i < e; i += 2)
      X[i] =
          (B[i] + R[i] * X[i + 1] + R[i - 1] * X[i - 1] + D[i] * X[i + w] + D[i - w] * X[i - w]) *
          I[i];
  } else {
    for (int x = x0; x < L.hi[y]; x += 2) {
      const std::size_t i = std::size_t(y) * L.w + x;
      float s = L.b[i];
      if (x + 1 < L.w) s += L.wr[i] * L.x[i + 1];
      if (x > 0) s += L.wr[i - 1] * L.x[i - 1];
      if (y + 1 < L.h) s += L.wd[i] * L.x[i + L.w];
      if (y > 0) s += L.wd[i - L.w] * L.x[i - L.w];
      L.x[i] = s * L.inv[i];
    }
  }
}

// The first colour of a V-cycle's pre-smoothing, from x = 0: the neighbours are 0, so the
// cell is b_i·inv_i, written as the general sweep evaluates it (b + 0·x + … rounds b + 0, which
// differs from b only for −0), without reading the neighbours or clearing x first (the
// other colour is overwritten before anything reads it; cells outside the spans stay 0).
inline void RelaxRowFromZero(Level& L, int y, int colour) {
  const int x0 = L.lo[y] + ((y + L.lo[y] + colour) & 1);
  const bool any_neighbour = L.w > 1 || L.h > 1;
  float* X = L.x.data();
  const float *B = L.b.data(), *I = L.inv.data();
  std::size_t i = std::size_t(y) * L.w + x0;
  const std::size_t e = std::size_t(y) * L.w + L.hi[y];
#if defined(__SSE2__)
  if (any_neighbour) {
    const __m128 zero = _mm_setzero_ps();
    for (; i + 8 <= e; i += 8)
      StoreEven(X + i, _mm_mul_ps(_mm_add_ps(Even(B + i), zero), Even(I + i)));
  }
#endif
  for (; i < e; i += 2) X[i] = (any_neighbour ? B[i] + 0.f : B[i]) * I[i];
}

// The post-smoothing's first colour (black) right after the coarse correction x += k·P C.x
// (P: piecewise-constant interpolation), without that pass: black reads only red cells, and
// red is overwritten by the second colour without being read, so the corrected red values are
// needed only here, where they are formed as the pass formed them (fl(x + fl(k·c)), the same
// float), and the corrected black values never. Cells outside a row's span (the pass left
// them alone) have zero weight to every neighbour, so reading them corrected changes at most
// the sign of a zero product, never a sum.
inline void RelaxRowCorrected(Level& L, const Level& C, int y) {
  const int x0 = L.lo[y] + ((y + L.lo[y] + 1) & 1);
  const float k = kOverCorrection;
  float* X = L.x.data();
  const float *B = L.b.data(), *R = L.wr.data(), *D = L.wd.data(), *I = L.inv.data();
  const std::size_t w = L.w;
  const int cw = C.w;
  const float* c_row = C.x.data() + std::size_t(y / 2) * cw;
  if (y > 0 && y + 1 < L.h) {
    // Interior row: branch-free as RelaxRow. The left and right neighbours' coarse cells are
    // cx − 1 and cx (even x) or cx and cx + 1 (odd x); at the image's first and last column
    // the neighbour beyond the row's end has weight 0, and its coarse index is clamped.
    const float* c_up = C.x.data() + std::size_t((y - 1) / 2) * cw;
    const float* c_down = C.x.data() + std::size_t((y + 1) / 2) * cw;
    const int odd = x0 & 1;
    auto cell = [&](int xx, int cl, int cr) {
      const std::size_t i = std::size_t(y) * w + xx;
      const int cx = xx >> 1;
      X[i] = (B[i] + R[i] * (X[i + 1] + k * c_row[cr]) + R[i - 1] * (X[i - 1] + k * c_row[cl]) +
              D[i] * (X[i + w] + k * c_down[cx]) + D[i - w] * (X[i - w] + k * c_up[cx])) *
             I[i];
    };
    int xa = x0, xb = L.hi[y];
    if (xa == 0 && xa < xb) cell(0, 0, 0), xa += 2;
    if (xb == int(w) && ((xb - 1 - x0) & 1) == 0 && xb - 1 >= xa)
      cell(xb - 1, (xb - 2) >> 1, std::min(xb >> 1, cw - 1)), xb -= 1;
    int xx = xa;
#if defined(__SSE2__)
    // Four cells as RelaxRow's vectors; their coarse cells cx … cx + 3 are consecutive.
    if (xx + 8 <= xb) {
      const __m128 kk = _mm_set1_ps(k);
      __m128 right_before = _mm_set1_ps(X[std::size_t(y) * w + xx - 1]);
      for (; xx + 8 <= xb; xx += 8) {
        const std::size_t i = std::size_t(y) * w + xx;
        const int cx = xx >> 1;
        const __m128 right = Odd(X + i);
        const __m128 left = ShiftInLast(right_before, right);
        right_before = right;
        const __m128 cr = _mm_loadu_ps(c_row + cx + odd), cl = _mm_loadu_ps(c_row + cx - 1 + odd);
        const __m128 cd = _mm_loadu_ps(c_down + cx), cu = _mm_loadu_ps(c_up + cx);
        __m128 s = _mm_add_ps(Even(B + i), _mm_mul_ps(Even(R + i), _mm_add_ps(right, _mm_mul_ps(kk, cr))));
        s = _mm_add_ps(s, _mm_mul_ps(Odd(R + i - 2), _mm_add_ps(left, _mm_mul_ps(kk, cl))));
        s = _mm_add_ps(s, _mm_mul_ps(Even(D + i), _mm_add_ps(Even(X + i + w), _mm_mul_ps(kk, cd))));
        s = _mm_add_ps(s,
                       _mm_mul_ps(Even(D + i - w), _mm_add_ps(Even(X + i - w), _mm_mul_ps(kk, cu))));
        StoreEven(X + i, _mm_mul_ps(s, Even(I + i)));
      }
    }
#endif
    for (; xx < xb; xx += 2) {
      const int cx = xx >> 1;
      cell(xx, cx - 1 + odd, cx + odd);
    }
    return;
  }
  // First or last row: the checked form, with the correction only where the pass made one.
  auto corrected = [&](int xx, int yy) {
    const std::size_t i = std::size_t(yy) * w + xx;
    if (xx < L.lo[yy] || xx >= L.hi[yy]) return X[i];
    return X[i] + k * C.x[std::size_t(yy / 2) * cw + xx / 2];
  };
  for (int xx = x0; xx < L.hi[y]; xx += 2) {
    const std::size_t i = std::size_t(y) * w + xx;
    float s = B[i];
    if (xx + 1 < L.w) s += R[i] * corrected(xx + 1, y);
    if (xx > 0) s += R[i - 1] * corrected(xx - 1, y);
    if (y + 1 < L.h) s += D[i] * corrected(xx, y + 1);
    if (y > 0) s += D[i - w] * corrected(xx, y - 1);
    X[i] = s * I[i];
  }
}

inline void RowDotOf(const Level& L, int y, RowDot dot) {
  Lanes t;
  const float *r = dot.r->data(), *x = L.x.data();
  std::size_t i = std::size_t(y) * L.w + L.lo[y];
  const std::size_t e = std::size_t(y) * L.w + L.hi[y];
#if defined(__SSE2__)
  LaneSums sums;
  for (; i + kLanes <= e; i += kLanes)
    sums.Add(_mm_mul_ps(_mm_loadu_ps(r + i), _mm_loadu_ps(x + i)),
             _mm_mul_ps(_mm_loadu_ps(r + i + 4), _mm_loadu_ps(x + i + 4)));
  sums.Store(t);
#else
  for (; i + kLanes <= e; i += kLanes)
    for (int j = 0; j < kLanes; ++j) t.v[j] += r[i + j] * x[i + j];
#endif
  for (; i < e; ++i) t.v[0] += r[i] * x[i];
  (*dot.rows)[y] = t.Total();
}

// Two passes over rows 0..h−1 fused into one: lag(y) needs lead(y−1..y+1) done and must run
// before lead(y+2) (it reads what lead writes, and lead never reads what lag writes on rows
// it has not passed). Each thread takes a block of rows, runs lead on all of it and lag one
// row behind on its inner rows; after a barrier, lag on each block's first and last row.
// The same values as two full passes (each row's lag sees exactly the lead rows around it),
// so results do not depend on the thread count; one pass keeps the rows in cache.
template <typename Lead, typename Lag>
void LaggedRows(int h, bool par, Lead&& lead, Lag&& lag) {
#pragma omp parallel if (par)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const int a = int(std::int64_t(h) * t / nt), b = int(std::int64_t(h) * (t + 1) / nt);
    for (int y = a; y < b; ++y) {
      lead(y);
      if (y - 1 > a) lag(y - 1);
    }
#pragma omp barrier
    if (a < b) lag(a);
    if (b - 1 > a) lag(b - 1);
  }
}

// Residual and restriction fused for coarse row Y (the sum of the fine residuals of each 2×2
// block, the transpose of piecewise-constant interpolation): the fine residual is never
// stored. Reads the fine rows 2Y − 1 … 2Y + 2.
void RestrictRow(const Level& L, Level& C, int Y) {
  int X = C.lo[Y];
  if (Y >= 1 && 2 * Y + 2 < L.h) {
    // Both child rows interior, both child columns inside (2X + 1 < w): no checks (an inactive
    // cell's residual is exactly 0). Each block's four fine residuals summed in the order
    // (r_i + r_i+1) + r_j + r_j+1.
    const int X_end = std::min(C.hi[Y], L.w / 2);
    const float* v = L.x.data();
    const float* b = L.b.data();
    float* out = C.b.data() + std::size_t(Y) * C.w;
    const std::size_t row0 = std::size_t(2 * Y) * L.w, row1 = row0 + L.w;
    auto block = [&](std::size_t i, std::size_t j) {
      return b[i] - L.ApplyInterior(v, i) + (b[i + 1] - L.ApplyInterior(v, i + 1)) +
             (b[j] - L.ApplyInterior(v, j)) + (b[j + 1] - L.ApplyInterior(v, j + 1));
    };
#if defined(__SSE2__)
    // Four blocks at a time: the fine residuals of eight cells per child row, then the
    // blocks' pairs gathered (even and odd lanes) and summed in the scalar order.
    auto residual4 = [&](std::size_t i) {
      return _mm_sub_ps(_mm_loadu_ps(b + i), L.ApplyInterior4(v, i));
    };
    for (; X + 4 <= X_end; X += 4) {
      const std::size_t i = row0 + 2 * X, j = row1 + 2 * X;
      const __m128 a0 = residual4(i), a1 = residual4(i + 4);
      const __m128 c0 = residual4(j), c1 = residual4(j + 4);
      const __m128 even_a = _mm_shuffle_ps(a0, a1, _MM_SHUFFLE(2, 0, 2, 0));
      const __m128 odd_a = _mm_shuffle_ps(a0, a1, _MM_SHUFFLE(3, 1, 3, 1));
      const __m128 even_c = _mm_shuffle_ps(c0, c1, _MM_SHUFFLE(2, 0, 2, 0));
      const __m128 odd_c = _mm_shuffle_ps(c0, c1, _MM_SHUFFLE(3, 1, 3, 1));
      _mm_storeu_ps(out + X, _mm_add_ps(_mm_add_ps(_mm_add_ps(even_a, odd_a), even_c), odd_c));
    }
#endif
    for (; X < X_end; ++X) out[X] = block(row0 + 2 * X, row1 + 2 * X);
  }
  for (; X < C.hi[Y]; ++X) {
    float s = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const int x = 2 * X + dx, y = 2 * Y + dy;
        if (x >= L.w || y >= L.h) continue;
        const std::size_t i = std::size_t(y) * L.w + x;
        if (L.diag[i] > 0) s += L.b[i] - L.Apply(L.x, x, y);
      }
    C.b[std::size_t(Y) * C.w + X] = s;
  }
}

// The V-cycle's way down on level L, in one pass over its rows: red from x = 0, black one row
// behind (as LaggedRows), and the restriction of each coarse row as soon as the fine rows it
// reads are final. Per thread block of fine rows [a, b): black is final inline on [a + 1,
// b − 2], so the coarse rows it owns (2Y in [a, b)) that read only those rows are restricted
// inline, the others after the blocks' edge rows (two barriers). Every value is computed
// from the same inputs as by three separate passes: results do not depend on the threads.
void SmoothAndRestrict(Level& L, Level& C, bool par) {
  const int h = L.h;
  auto first = [](int Y) { return std::max(0, 2 * Y - 1); };  // fine rows coarse row Y reads
  auto last = [h](int Y) { return std::min(h - 1, 2 * Y + 2); };
#pragma omp parallel if (par)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const int a = int(std::int64_t(h) * t / nt), b = int(std::int64_t(h) * (t + 1) / nt);
    const int ya = (a + 1) / 2, yb = (b + 1) / 2;  // owned coarse rows [ya, yb)
    int y0 = ya, y1 = ya;  // restricted inline: [y0, y1)
    while (y0 < yb && first(y0) < a + 1) ++y0;
    y1 = y0;
    for (int y = a; y < b; ++y) {
      RelaxRowFromZero(L, y, 0);
      if (y - 1 > a) RelaxRow(L, y - 1, 1);
      // Fine rows up to y − 1 are final here (black inline up to y − 1 ≤ b − 2).
      while (y1 < yb && last(y1) <= y - 1 && last(y1) <= b - 2) RestrictRow(L, C, y1++);
    }
#pragma omp barrier
    if (a < b) RelaxRow(L, a, 1);
    if (b - 1 > a) RelaxRow(L, b - 1, 1);
#pragma omp barrier
    for (int Y = ya; Y < y0; ++Y) RestrictRow(L, C, Y);
    for (int Y = std::max(y0, y1); Y < yb; ++Y) RestrictRow(L, C, Y);
  }
}

// Symmetric V-cycle from x = 0 on levels[l] (its b already set); levels[0..count) are used.
// `dot`: the row dots of the result (level l's last sweep).
void VCycle(std::vector<Level>& levels, std::size_t l, std::size_t count, RowDot dot = {}) {
  Level& L = levels[l];
  const bool par = L.n() >= kParallelCells;
  if (l + 1 == count) {
    // Coarsest (at most 4×4 cells, serial): 20 symmetric sweeps red, black, black, red,
    // ~exact; the very first from x = 0.
    const int colours[4] = {0, 1, 1, 0};
    for (int k = 0; k < 20; ++k)
      for (int j = 0; j < 4; ++j)
        for (int y = 0; y < L.h; ++y) {
          if (k == 0 && j == 0)
            RelaxRowFromZero(L, y, 0);
          else
            RelaxRow(L, y, colours[j]);
        }
    if (dot.rows)
      for (int y = 0; y < L.h; ++y) RowDotOf(L, y, dot);
    return;
  }
  // Pre-smoothing red (from x = 0) then black, and the residual's restriction, one pass.
  Level& C = levels[l + 1];
  SmoothAndRestrict(L, C, par);
  VCycle(levels, l + 1, count);
  // Post-smoothing black (with the coarse correction folded in) then red (with the row
  // dots), one pass.
  LaggedRows(L.h, par, [&](int y) { RelaxRowCorrected(L, C, y); }, [&](int y) {
    RelaxRow(L, y, 0);
    if (dot.rows) RowDotOf(L, y, dot);
  });
}

std::uint32_t Find(std::vector<std::uint32_t>& p, std::uint32_t a) {
  while (p[a] != a) {
    p[a] = p[p[a]];
    a = p[a];
  }
  return a;
}

// The free pixels (is_free = 1): object pixels, not features, whose 4-connected object region
// holds a feature pixel; counts them and the object pixels of regions without features.
// Regions are found on runs (a row's maximal spans of object pixels): two runs of adjacent
// rows sharing a column are 4-connected. The per-pixel passes (runs, the flags) run in
// parallel over rows; only the union-find over runs (a few per row) is serial. Depends on the
// connectivity only, so any order gives the same flags.
void FindFreePixels(int width, int height, std::span<const std::uint8_t> object,
                    std::span<const std::uint8_t> feature, HarmonicWorkspace::Impl& ws,
                    HarmonicDepth& out) {
  const std::size_t n = std::size_t(width) * height;
  const bool par = n >= kParallelCells;
  std::vector<std::uint32_t>& row_run = ws.row_run;
  row_run.resize(std::size_t(height) + 1);
  row_run[0] = 0;
#pragma omp parallel for schedule(static) if (par)
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* o = object.data() + std::size_t(y) * width;
    std::uint32_t runs = 0;
    for (int x = 0; x < width; ++x) runs += o[x] && (x == 0 || !o[x - 1]);
    row_run[y + 1] = runs;
  }
  for (int y = 0; y < height; ++y) row_run[y + 1] += row_run[y];
  const std::size_t runs = row_run[height];
  ws.run_x0.resize(runs);
  ws.run_x1.resize(runs);
  ws.run_feature.resize(runs);
#pragma omp parallel for schedule(static) if (par)
  for (int y = 0; y < height; ++y) {
    const std::size_t base = std::size_t(y) * width;
    std::uint32_t r = row_run[y];
    for (int x = 0; x < width;) {
      if (!object[base + x]) {
        ++x;
        continue;
      }
      const int x0 = x;
      std::uint8_t f = 0;
      for (; x < width && object[base + x]; ++x) f |= feature[base + x];
      ws.run_x0[r] = x0;
      ws.run_x1[r] = x;
      ws.run_feature[r] = f != 0;
      ++r;
    }
  }
  // Union-find over runs (roots lowest): each row's runs against the row above's, merged
  // by column.
  std::vector<std::uint32_t>& parent = ws.parent;
  parent.resize(runs);
  for (std::size_t r = 0; r < runs; ++r) parent[r] = static_cast<std::uint32_t>(r);
  for (int y = 1; y < height; ++y) {
    std::uint32_t a = row_run[y - 1], b = row_run[y];
    const std::uint32_t ae = row_run[y], be = row_run[y + 1];
    while (a < ae && b < be) {
      if (ws.run_x0[a] < ws.run_x1[b] && ws.run_x0[b] < ws.run_x1[a]) {
        const std::uint32_t ra = Find(parent, a), rb = Find(parent, b);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
      if (ws.run_x1[a] < ws.run_x1[b])
        ++a;
      else
        ++b;
    }
  }
  ws.has_feature.assign(runs, 0);
  for (std::size_t r = 0; r < runs; ++r)
    if (ws.run_feature[r]) ws.has_feature[Find(parent, static_cast<std::uint32_t>(r))] = 1;
  ws.run_free.resize(runs);
  for (std::size_t r = 0; r < runs; ++r)
    ws.run_free[r] = ws.has_feature[Find(parent, static_cast<std::uint32_t>(r))];
  // The flags and the counts (per row, summed in row order: exact integers).
  std::vector<std::uint8_t>& is_free = ws.is_free;
  is_free.resize(n);
  ws.row_free.resize(height);
  ws.row_featureless.resize(height);
#pragma omp parallel for schedule(static) if (par)
  for (int y = 0; y < height; ++y) {
    const std::size_t base = std::size_t(y) * width;
    std::fill_n(is_free.data() + base, width, std::uint8_t(0));
    std::int64_t nfree = 0, nless = 0;
    for (std::uint32_t r = row_run[y]; r < row_run[y + 1]; ++r) {
      const bool free_run = ws.run_free[r] != 0;
      for (std::uint32_t x = ws.run_x0[r]; x < ws.run_x1[r]; ++x) {
        const bool candidate = !feature[base + x];
        is_free[base + x] = candidate && free_run;
        nfree += candidate && free_run;
        nless += candidate && !free_run;
      }
    }
    ws.row_free[y] = nfree;
    ws.row_featureless[y] = nless;
  }
  for (int y = 0; y < height; ++y) {
    out.free_pixels += static_cast<std::size_t>(ws.row_free[y]);
    out.featureless_pixels += static_cast<std::size_t>(ws.row_featureless[y]);
  }
}

// The solve on one (cropped) image. `fallback`: the nearest-feature depth per pixel (start
// value and the value of featureless regions); `warm_start` replaces it as start value.
// Fills perceived/error and the solver statistics, not the MSE.
void Solve(int width, int height, std::span<const float> depth,
           std::span<const std::uint8_t> object, std::span<const std::uint8_t> feature,
           std::span<const float> fallback, const HarmonicOptions& o,
           std::span<const float> warm_start, HarmonicWorkspace::Impl& ws) {
  const std::size_t n = std::size_t(width) * height;
  assert(depth.size() == n && object.size() == n && feature.size() == n);
  assert(fallback.size() == n);
  assert(warm_start.empty() || warm_start.size() == n);
  HarmonicDepth& out = ws.crop;
  out.free_pixels = out.featureless_pixels = 0;
  out.iterations = 0;
  out.relative_residual = out.mse = out.normalized_mse = 0;
  out.perceived.resize(n);  // every pixel written at the end
  out.error.resize(n);
  if (n == 0) return;

  // 4-connected object regions and whether they hold a feature.
  FindFreePixels(width, height, object, feature, ws, out);
  const std::vector<std::uint8_t>& is_free = ws.is_free;

  // Finest level: unit edges between free pixels, ground = Dirichlet neighbours.
  std::vector<Level>& levels = ws.levels;
  if (levels.size() < kMaxLevels) levels.resize(kMaxLevels);  // never shrinks: F stays valid
  Level& F = levels[0];
  F.w = width;
  F.h = height;
  // Every cell written (0 off the free pixels): no clearing pass before.
  F.wr.resize(n);
  F.wd.resize(n);
  F.g.resize(n);
  std::vector<double>& rhs = ws.rhs;
  rhs.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelCells)
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      F.wr[i] = F.wd[i] = F.g[i] = 0.f;
      rhs[i] = 0.0;
      if (!is_free[i]) continue;
      if (x + 1 < width && is_free[i + 1]) F.wr[i] = 1;
      if (y + 1 < height && is_free[i + width]) F.wd[i] = 1;
      float g = 0;
      double b = 0;
      auto fixed = [&](std::size_t j) {
        if (object[j] && feature[j]) {
          g += 1;
          b += depth[j];
        }
      };
      if (x > 0) fixed(i - 1);
      if (x + 1 < width) fixed(i + 1);
      if (y > 0) fixed(i - width);
      if (y + 1 < height) fixed(i + width);
      F.g[i] = g;
      rhs[i] = b;
    }
  F.Finish();
  std::size_t count = 1;
  if (o.multigrid)
    while (count < kMaxLevels && (levels[count - 1].w > 4 || levels[count - 1].h > 4)) {
      Coarsen(levels[count - 1], levels[count]);
      ++count;
    }

  // Mixed precision (iterative refinement): the solution x and its residual b − A x in double,
  // the correction e of each refinement step (A e = r) by PCG in float — half the memory
  // traffic, twice the SIMD lanes — until r has shrunk by kStepReduction (well inside float
  // precision) or to the goal; then x += e and the true residual again. At the default
  // tolerance one step does; tighter tolerances take more (the tests ask for 1e-9).
  // Inside a step (inactive cells stay 0 in every vector; r is level 0's right-hand side F.b
  // itself, which the V-cycle reads and never writes): two passes per iteration besides the
  // V-cycle, each one parallel region that also yields its dot products as per-row partials
  // (Lanes, vectorized): (1) the previous iteration's e += αp, then p = z + βp, with (2) Ap
  // and p·Ap one row behind (LaggedRows); (3) r −= αAp, r·r and r·z_old; (4) r·z_new is fused
  // into the V-cycle's last sweep. z is the V-cycle's result F.x (no copy). The scalars (α,
  // β, the norms) are formed in double from the row partials.
  constexpr double kStepReduction = 1e-4;
  std::vector<double>& x = ws.x;
  std::vector<float>&e = ws.e, &r = F.b, &p = ws.p, &Ap = ws.Ap;
  std::vector<double>&rows = ws.rows, &rows2 = ws.rows2, &rows3 = ws.rows3;
  x.resize(n);
  for (std::vector<float>* v : {&e, &p, &Ap}) v->resize(n);
  rows.assign(height, 0.0);
  rows2.assign(height, 0.0);
  rows3.assign(height, 0.0);
  const bool par = n >= kParallelCells;
#pragma omp parallel for schedule(static) if (par)
  for (int y = 0; y < height; ++y) {
    const std::size_t b0 = std::size_t(y) * width;
    const float* start = (!warm_start.empty() ? warm_start.data() : fallback.data()) + b0;
    const std::uint8_t* fr = is_free.data() + b0;
    double* xr = x.data() + b0;
    float *er = e.data() + b0, *pr = p.data() + b0, *ar = Ap.data() + b0;
    for (int i = 0; i < width; ++i) {
      xr[i] = fr[i] ? double(start[i]) : 0.0;
      er[i] = pr[i] = ar[i] = 0.f;
    }
  }
  auto row_sum = [&](const std::vector<double>& partial) {
    double t = 0;
    for (int y = 0; y < height; ++y) t += partial[y];
    return t;
  };
  // z = M⁻¹ r into F.x (Jacobi: diagonal scaling) and the row sums of r·z into `dot_rows`.
  auto precondition = [&](std::vector<double>& dot_rows) {
    if (o.multigrid) {
      VCycle(levels, 0, count, RowDot{&r, &dot_rows});
    } else {
#pragma omp parallel for schedule(static) if (par)
      for (int y = 0; y < height; ++y) {
        double t = 0;
        for (int xx = F.lo[y]; xx < F.hi[y]; ++xx) {
          const std::size_t i = std::size_t(y) * width + xx;
          F.x[i] = is_free[i] ? r[i] / F.diag[i] : 0.f;
          t += double(r[i]) * F.x[i];
        }
        dot_rows[y] = t;
      }
    }
  };
  // The true residual of row y in double, stored in float as the next step's right-hand side
  // (cells outside the spans: 0 from Finish); ‖r‖² and ‖rhs‖² of the row into rows2 / rows.
  auto residual_row = [&](int y) {
    double bb = 0, rr = 0;
    const std::size_t b0 = std::size_t(y) * width;
    if (y > 0 && y + 1 < height) {
      // Interior rows without the checks: a cell that is not free has zero weights, rhs 0
      // and x 0, so its residual is 0 − (±0) = +0, as the checked form's 0.
      for (std::size_t i = b0 + F.lo[y], end = b0 + F.hi[y]; i < end; ++i) {
        const double ri = rhs[i] - F.ApplyInterior(x.data(), i);
        r[i] = static_cast<float>(ri);
        bb += rhs[i] * rhs[i];
        rr += ri * ri;
      }
    } else {
      for (int xx = F.lo[y]; xx < F.hi[y]; ++xx) {
        const std::size_t i = b0 + xx;
        const double ri = is_free[i] ? rhs[i] - F.Apply(x, xx, y) : 0.0;
        r[i] = static_cast<float>(ri);
        bb += rhs[i] * rhs[i];
        rr += ri * ri;
      }
    }
    rows[y] = bb;
    rows2[y] = rr;
  };
#pragma omp parallel for schedule(static) if (par)
  for (int y = 0; y < height; ++y) residual_row(y);
  const double bnorm = std::sqrt(row_sum(rows));
  double rnorm = std::sqrt(row_sum(rows2));
  const double goal = o.tolerance * (bnorm > 0 ? bnorm : 1.0);
  int used = 0;  // PCG iterations of all steps
  while (out.free_pixels > 0 && rnorm > goal && used < o.max_iterations) {
    const double step_goal = std::max(goal, kStepReduction * rnorm);
    int step_iterations = 0;
    double step_rnorm = rnorm;
    precondition(rows);  // z and r·z
    double rz = row_sum(rows);
    float beta = 0;
    bool first = true;  // p = z (a copy), later p = z + βp
    // e += αp is deferred to the next p update (before p is overwritten), which reads p
    // anyway; the last one with the step's x += e.
    float alpha_pending = 0;
    bool pending = false;
    while (used + step_iterations < o.max_iterations) {
      // (1) p = z + βp and (2) Ap with p·Ap, one pass (Ap's row lags p's by one).
      auto update_p = [&](int y) {
        const std::size_t b0 = std::size_t(y) * width + F.lo[y],
                          b1 = std::size_t(y) * width + F.hi[y];
        float *E = e.data(), *P = p.data();
        const float* Z = F.x.data();
        const float a = alpha_pending, bt = beta;
        if (first)
          for (std::size_t i = b0; i < b1; ++i) P[i] = Z[i];
        else if (pending)
          for (std::size_t i = b0; i < b1; ++i) {
            E[i] += a * P[i];
            P[i] = Z[i] + bt * P[i];
          }
        else
          for (std::size_t i = b0; i < b1; ++i) P[i] = Z[i] + bt * P[i];
      };
      auto apply_p = [&](int y) {
        Lanes t;
        const float* P = p.data();
        float* AP = Ap.data();
        std::size_t i = std::size_t(y) * width + F.lo[y];
        const std::size_t end = std::size_t(y) * width + F.hi[y];
        if (y > 0 && y + 1 < height) {
          // Interior row: branch-free (a non-free cell has zero weights and p = 0: Ap = 0).
#if defined(__SSE2__)
          LaneSums sums;
          for (; i + kLanes <= end; i += kLanes) {
            const __m128 a0 = F.ApplyInterior4(P, i), a1 = F.ApplyInterior4(P, i + 4);
            _mm_storeu_ps(AP + i, a0);
            _mm_storeu_ps(AP + i + 4, a1);
            sums.Add(_mm_mul_ps(_mm_loadu_ps(P + i), a0), _mm_mul_ps(_mm_loadu_ps(P + i + 4), a1));
          }
          sums.Store(t);
#else
          for (; i + kLanes <= end; i += kLanes)
            for (int j = 0; j < kLanes; ++j) {
              const float a = F.ApplyInterior(P, i + j);
              AP[i + j] = a;
              t.v[j] += P[i + j] * a;
            }
#endif
          for (; i < end; ++i) {
            const float a = F.ApplyInterior(P, i);
            AP[i] = a;
            t.v[0] += P[i] * a;
          }
        } else {
          for (int xx = F.lo[y]; xx < F.hi[y]; ++xx, ++i) {
            const float a = is_free[i] ? F.Apply(p, xx, y) : 0.f;
            AP[i] = a;
            t.v[0] += P[i] * a;
          }
        }
        rows[y] = t.Total();
      };
      LaggedRows(height, par, update_p, apply_p);
      first = false;
      pending = false;
      const double pAp = row_sum(rows);
      if (!(pAp > 0)) break;
      const float alpha = static_cast<float>(rz / pAp);
      alpha_pending = alpha;
      pending = true;
      // (3) r −= αAp (the V-cycle's right-hand side), r·r and r·z_old (e += αp: deferred).
#pragma omp parallel for schedule(static) if (par)
      for (int y = 0; y < height; ++y) {
        Lanes rr, rzo;
        float* R = r.data();
        const float *AP = Ap.data(), *Z = F.x.data();
        std::size_t i = std::size_t(y) * width + F.lo[y];
        const std::size_t end = std::size_t(y) * width + F.hi[y];
#if defined(__SSE2__)
        const __m128 va = _mm_set1_ps(alpha);
        LaneSums rr_sums, rz_sums;
        for (; i + kLanes <= end; i += kLanes) {
          const __m128 r0 = _mm_sub_ps(_mm_loadu_ps(R + i), _mm_mul_ps(va, _mm_loadu_ps(AP + i)));
          const __m128 r1 =
              _mm_sub_ps(_mm_loadu_ps(R + i + 4), _mm_mul_ps(va, _mm_loadu_ps(AP + i + 4)));
          _mm_storeu_ps(R + i, r0);
          _mm_storeu_ps(R + i + 4, r1);
          rr_sums.Add(_mm_mul_ps(r0, r0), _mm_mul_ps(r1, r1));
          rz_sums.Add(_mm_mul_ps(r0, _mm_loadu_ps(Z + i)), _mm_mul_ps(r1, _mm_loadu_ps(Z + i + 4)));
        }
        rr_sums.Store(rr);
        rz_sums.Store(rzo);
#else
        for (; i + kLanes <= end; i += kLanes)
          for (int j = 0; j < kLanes; ++j) {
            const float ri = R[i + j] - alpha * AP[i + j];
            R[i + j] = ri;
            rr.v[j] += ri * ri;
            rzo.v[j] += ri * Z[i + j];
          }
#endif
        for (; i < end; ++i) {
          const float ri = R[i] - alpha * AP[i];
          R[i] = ri;
          rr.v[0] += ri * ri;
          rzo.v[0] += ri * Z[i];
        }
        rows[y] = rr.Total();
        rows2[y] = rzo.Total();
      }
      ++step_iterations;
      step_rnorm = std::sqrt(row_sum(rows));
      if (step_rnorm <= step_goal) break;
      // Flexible (Polak–Ribière) β = r·(z_new − z_old) / (r_old·z_old): robust to the float
      // V-cycle's rounding, which makes the preconditioner very slightly non-constant.
      const double r_zold = row_sum(rows2);
      precondition(rows3);  // (4) z_new and r·z_new, fused into the last sweep
      const double rz_new = row_sum(rows3);
      beta = static_cast<float>((rz_new - r_zold) / rz);
      rz = rz_new;
    }
    used += step_iterations;
    if (step_iterations == 0) break;  // no progress possible (breakdown)
    // x += e (with the pending e += αp; e cleared for the next step), then the true
    // residual one row behind.
    LaggedRows(
        height, par,
        [&](int y) {
          for (std::size_t i = std::size_t(y) * width + F.lo[y],
                           end = std::size_t(y) * width + F.hi[y];
               i < end; ++i) {
            const float ei = pending ? e[i] + alpha_pending * p[i] : e[i];
            x[i] += ei;
            e[i] = 0.f;
          }
        },
        residual_row);
    rnorm = std::sqrt(row_sum(rows2));
  }
  out.iterations = used;
  out.relative_residual = bnorm > 0 ? rnorm / bnorm : rnorm;

  // Perceived depth and its error.
#pragma omp parallel for schedule(static) if (n >= kParallelCells)
  for (int y = 0; y < height; ++y)
    for (int xx = 0; xx < width; ++xx) {
      const std::size_t i = std::size_t(y) * width + xx;
      if (!object[i]) {
        out.perceived[i] = out.error[i] = 0.f;
        continue;
      }
      float u = depth[i];
      if (is_free[i]) {
        u = static_cast<float>(x[i]);
      } else if (!feature[i]) {
        u = fallback[i];
      }
      out.perceived[i] = u;
      out.error[i] = u - depth[i];
    }
}

}  // namespace

void ComputeHarmonicDepth(int width, int height, std::span<const float> depth,
                          std::span<const std::uint8_t> object,
                          std::span<const std::uint8_t> feature, const DepthErrorField& nearest,
                          const HarmonicOptions& o, std::span<const float> warm_start,
                          HarmonicWorkspace& workspace, HarmonicDepth& out) {
  const std::size_t n = std::size_t(width) * height;
  assert(depth.size() == n && object.size() == n && feature.size() == n);
  assert(nearest.nearest.size() == n);
  assert(warm_start.empty() || warm_start.size() == n);
  HarmonicWorkspace::Impl& ws = *workspace.impl;
  // Solve on the bounding box of the object only: background pixels carry no unknowns, and
  // every pass of the solver runs over its whole grid (the object often covers a fifth of
  // the image). Cropping changes no value: background never couples.
  // The box from per-row extents (rows in parallel, combined in row order).
  std::vector<std::uint32_t>& row_lo = ws.box_lo;
  std::vector<std::uint32_t>& row_hi = ws.box_hi;
  row_lo.resize(height);
  row_hi.resize(height);
#pragma omp parallel for schedule(static) if (n >= kParallelCells)
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = object.data() + std::size_t(y) * width;
    int first = width, last = -1;
    for (int x = 0; x < width; ++x)
      if (row[x]) {
        first = std::min(first, x);
        last = x;
      }
    row_lo[y] = static_cast<std::uint32_t>(first);
    row_hi[y] = static_cast<std::uint32_t>(last + 1);
  }
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (int y = 0; y < height; ++y)
    if (row_hi[y] > 0) {
      x0 = std::min(x0, int(row_lo[y]));
      x1 = std::max(x1, int(row_hi[y]) - 1);
      y0 = std::min(y0, y);
      y1 = y;
    }
  out.free_pixels = out.featureless_pixels = 0;
  out.iterations = 0;
  out.relative_residual = out.mse = out.normalized_mse = 0;
  out.perceived.resize(n);  // every pixel written below (0 outside the box)
  out.error.resize(n);
  if (x1 < 0) {
    std::fill(out.perceived.begin(), out.perceived.end(), 0.f);
    std::fill(out.error.begin(), out.error.end(), 0.f);
    return;
  }
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  const std::size_t cn = std::size_t(cw) * ch;
  ws.cd.resize(cn);
  ws.cfall.resize(cn);
  ws.cwarm.resize(warm_start.empty() ? 0 : cn);
  ws.co.resize(cn);
  ws.cf.resize(cn);
#pragma omp parallel for schedule(static) if (cn >= kParallelCells)
  for (int y = 0; y < ch; ++y) {
    const std::size_t i0 = std::size_t(y + y0) * width + x0, j0 = std::size_t(y) * cw;
    std::copy_n(depth.data() + i0, cw, ws.cd.data() + j0);
    std::copy_n(object.data() + i0, cw, ws.co.data() + j0);
    std::copy_n(feature.data() + i0, cw, ws.cf.data() + j0);
    if (!warm_start.empty()) std::copy_n(warm_start.data() + i0, cw, ws.cwarm.data() + j0);
    const std::int32_t* q = nearest.nearest.data() + i0;
    for (int x = 0; x < cw; ++x) ws.cfall[j0 + x] = q[x] >= 0 ? depth[q[x]] : depth[i0 + x];
  }
  Solve(cw, ch, ws.cd, ws.co, ws.cf, ws.cfall, o, ws.cwarm, ws);
  const HarmonicDepth& c = ws.crop;
  out.free_pixels = c.free_pixels;
  out.featureless_pixels = c.featureless_pixels;
  out.iterations = c.iterations;
  out.relative_residual = c.relative_residual;
  // Back to the full image; sums per row in row order.
  std::vector<double>& row_sum = ws.rows;
  row_sum.assign(ch, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelCells)
  for (int yy = 0; yy < height; ++yy) {
    float* p = out.perceived.data() + std::size_t(yy) * width;
    float* e = out.error.data() + std::size_t(yy) * width;
    if (yy < y0 || yy > y1) {
      std::fill_n(p, width, 0.f);
      std::fill_n(e, width, 0.f);
      continue;
    }
    const int y = yy - y0;
    std::fill_n(p, x0, 0.f);
    std::fill_n(e, x0, 0.f);
    std::fill(p + x1 + 1, p + width, 0.f);
    std::fill(e + x1 + 1, e + width, 0.f);
    double s = 0;
    for (int x = 0; x < cw; ++x) {
      const std::size_t j = std::size_t(y) * cw + x;
      p[x + x0] = c.perceived[j];
      e[x + x0] = c.error[j];
      s += double(c.error[j]) * c.error[j];
    }
    row_sum[y] = s;
  }
  double sum = 0;
  for (int y = 0; y < ch; ++y) sum += row_sum[y];
  if (nearest.object_pixels > 0) {
    out.mse = sum / double(nearest.object_pixels);
    const double range = nearest.depth_max - nearest.depth_min;
    out.normalized_mse = range > 0 ? out.mse / (range * range) : 0.0;
  }
}

HarmonicDepth ComputeHarmonicDepth(int width, int height, std::span<const float> depth,
                                   std::span<const std::uint8_t> object,
                                   std::span<const std::uint8_t> feature,
                                   const DepthErrorField& nearest, const HarmonicOptions& o,
                                   std::span<const float> warm_start) {
  HarmonicWorkspace ws;
  HarmonicDepth out;
  ComputeHarmonicDepth(width, height, depth, object, feature, nearest, o, warm_start, ws, out);
  return out;
}

}  // namespace st
