// Harmonic perceived depth: PCG with an aggregation-multigrid V-cycle (issue 13).
// See harmonic_depth.h for the model and the solver.
#include "depth/harmonic_depth.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace st {
namespace {

// Coarse levels are small: a parallel region there costs more than the loop.
constexpr int kParallelRows = 128;

// One grid level of the operator A = Σ_edges w (e_i − e_j)(e_i − e_j)ᵀ + Σ_i g_i e_i e_iᵀ:
// a weighted graph Laplacian with a "ground" weight for the Dirichlet neighbours.
struct Level {
  int w = 0, h = 0;
  std::vector<double> wr, wd, g, diag;  // edge to the right / below, ground, diagonal
  std::vector<double> x, b, r;
  std::size_t n() const { return std::size_t(w) * h; }
  void Finish() {
    diag.assign(n(), 0.0);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
      for (int xx = 0; xx < w; ++xx) {
        const std::size_t i = std::size_t(y) * w + xx;
        double d = g[i] + wr[i] + wd[i];
        if (xx > 0) d += wr[i - 1];
        if (y > 0) d += wd[i - w];
        diag[i] = d;
      }
    x.assign(n(), 0.0);
    b.assign(n(), 0.0);
    r.assign(n(), 0.0);
  }
  // (A v)_i at an active cell.
  double Apply(const std::vector<double>& v, int xx, int y) const {
    const std::size_t i = std::size_t(y) * w + xx;
    double s = diag[i] * v[i];
    if (xx + 1 < w) s -= wr[i] * v[i + 1];
    if (xx > 0) s -= wr[i - 1] * v[i - 1];
    if (y + 1 < h) s -= wd[i] * v[i + w];
    if (y > 0) s -= wd[i - w] * v[i - w];
    return s;
  }
};

// 2×2 aggregation with Galerkin (piecewise-constant) coarse operator: edges inside a block
// vanish, edges between blocks add up, ground weights add up.
Level Coarsen(const Level& f) {
  Level c;
  c.w = (f.w + 1) / 2;
  c.h = (f.h + 1) / 2;
  c.wr.assign(c.n(), 0.0);
  c.wd.assign(c.n(), 0.0);
  c.g.assign(c.n(), 0.0);
#pragma omp parallel for schedule(static)
  for (int Y = 0; Y < c.h; ++Y)
    for (int X = 0; X < c.w; ++X) {
      const std::size_t I = std::size_t(Y) * c.w + X;
      double g = 0, wr = 0, wd = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int x = 2 * X + dx, y = 2 * Y + dy;
          if (x >= f.w || y >= f.h) continue;
          const std::size_t i = std::size_t(y) * f.w + x;
          g += f.g[i];
          if (dx == 1 || x == f.w - 1) wr += (x + 1 < f.w) ? f.wr[i] : 0.0;
          if (dy == 1 || y == f.h - 1) wd += (y + 1 < f.h) ? f.wd[i] : 0.0;
        }
      c.g[I] = g;
      c.wr[I] = X + 1 < c.w ? wr : 0.0;
      c.wd[I] = Y + 1 < c.h ? wd : 0.0;
    }
  c.Finish();
  return c;
}

// Red-black Gauss–Seidel sweep of one colour on A x = b.
void Sweep(Level& L, int colour) {
#pragma omp parallel for schedule(static) if (L.h >= kParallelRows)
  for (int y = 0; y < L.h; ++y)
    for (int x = (y + colour) & 1; x < L.w; x += 2) {
      const std::size_t i = std::size_t(y) * L.w + x;
      if (!(L.diag[i] > 0)) continue;
      double s = L.b[i];
      if (x + 1 < L.w) s += L.wr[i] * L.x[i + 1];
      if (x > 0) s += L.wr[i - 1] * L.x[i - 1];
      if (y + 1 < L.h) s += L.wd[i] * L.x[i + L.w];
      if (y > 0) s += L.wd[i - L.w] * L.x[i - L.w];
      L.x[i] = s / L.diag[i];
    }
}

// Symmetric V-cycle from x = 0 on levels[l] (its b already set).
void VCycle(std::vector<Level>& levels, std::size_t l) {
  Level& L = levels[l];
  std::fill(L.x.begin(), L.x.end(), 0.0);
  if (l + 1 == levels.size()) {
    for (int k = 0; k < 20; ++k) {  // coarsest: symmetric sweeps, ~exact on a few cells
      Sweep(L, 0);
      Sweep(L, 1);
      Sweep(L, 1);
      Sweep(L, 0);
    }
    return;
  }
  Sweep(L, 0);
  Sweep(L, 1);
  Level& C = levels[l + 1];
#pragma omp parallel for schedule(static) if (L.h >= kParallelRows)
  for (int y = 0; y < L.h; ++y)
    for (int x = 0; x < L.w; ++x) {
      const std::size_t i = std::size_t(y) * L.w + x;
      L.r[i] = L.diag[i] > 0 ? L.b[i] - L.Apply(L.x, x, y) : 0.0;
    }
#pragma omp parallel for schedule(static) if (C.h >= kParallelRows)
  for (int Y = 0; Y < C.h; ++Y)
    for (int X = 0; X < C.w; ++X) {
      double s = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int x = 2 * X + dx, y = 2 * Y + dy;
          if (x < L.w && y < L.h) s += L.r[std::size_t(y) * L.w + x];
        }
      C.b[std::size_t(Y) * C.w + X] = s;
    }
  VCycle(levels, l + 1);
#pragma omp parallel for schedule(static) if (L.h >= kParallelRows)
  for (int y = 0; y < L.h; ++y)
    for (int x = 0; x < L.w; ++x) {
      const std::size_t i = std::size_t(y) * L.w + x;
      if (L.diag[i] > 0) L.x[i] += C.x[std::size_t(y / 2) * C.w + x / 2];
    }
  Sweep(L, 1);
  Sweep(L, 0);
}

// Deterministic dot product over active cells: per-row partials, summed in row order.
double Dot(const Level& L, const std::vector<double>& a, const std::vector<double>& b,
           std::vector<double>& rows) {
#pragma omp parallel for schedule(static)
  for (int y = 0; y < L.h; ++y) {
    double s = 0;
    const std::size_t base = std::size_t(y) * L.w;
    for (int x = 0; x < L.w; ++x) s += a[base + x] * b[base + x];
    rows[y] = s;
  }
  double s = 0;
  for (int y = 0; y < L.h; ++y) s += rows[y];
  return s;
}

std::uint32_t Find(std::vector<std::uint32_t>& p, std::uint32_t a) {
  while (p[a] != a) {
    p[a] = p[p[a]];
    a = p[a];
  }
  return a;
}

// The solve on one (cropped) image. `fallback`: the nearest-feature depth per pixel (start
// value and the value of featureless regions); `warm_start` replaces it as start value.
// Fills perceived/error and the solver statistics, not the MSE.
HarmonicDepth Solve(int width, int height, std::span<const float> depth,
                    std::span<const std::uint8_t> object, std::span<const std::uint8_t> feature,
                    std::span<const float> fallback, const HarmonicOptions& o,
                    std::span<const float> warm_start) {
  const std::size_t n = std::size_t(width) * height;
  assert(depth.size() == n && object.size() == n && feature.size() == n);
  assert(fallback.size() == n);
  assert(warm_start.empty() || warm_start.size() == n);
  HarmonicDepth out;
  out.perceived.assign(n, 0.f);
  out.error.assign(n, 0.f);
  if (n == 0) return out;

  // 4-connected object regions and whether they hold a feature (union-find, roots lowest).
  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      if (!object[i]) continue;
      auto unite = [&](std::size_t j) {
        std::uint32_t a = Find(parent, i), b = Find(parent, j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      };
      if (x > 0 && object[i - 1]) unite(i - 1);
      if (y > 0 && object[i - width]) unite(i - width);
    }
  std::vector<std::uint8_t> has_feature(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (object[i] && feature[i]) has_feature[Find(parent, i)] = 1;
  std::vector<std::uint8_t> is_free(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!object[i] || feature[i]) continue;
    if (has_feature[Find(parent, i)]) {
      is_free[i] = 1;
      ++out.free_pixels;
    } else {
      ++out.featureless_pixels;
    }
  }

  // Finest level: unit edges between free pixels, ground = Dirichlet neighbours.
  std::vector<Level> levels;
  levels.reserve(16);  // F stays valid while coarse levels are appended
  levels.emplace_back();
  Level& F = levels[0];
  F.w = width;
  F.h = height;
  F.wr.assign(n, 0.0);
  F.wd.assign(n, 0.0);
  F.g.assign(n, 0.0);
  std::vector<double> rhs(n, 0.0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      if (!is_free[i]) continue;
      if (x + 1 < width && is_free[i + 1]) F.wr[i] = 1;
      if (y + 1 < height && is_free[i + width]) F.wd[i] = 1;
      double g = 0, b = 0;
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
  if (o.multigrid)
    while (levels.size() < 16 && (levels.back().w > 4 || levels.back().h > 4))
      levels.push_back(Coarsen(levels.back()));

  // PCG on the free pixels (inactive cells stay 0 in every vector).
  std::vector<double> x(n, 0.0), r(n, 0.0), z(n, 0.0), p(n, 0.0), Ap(n, 0.0), rows(height);
  for (std::size_t i = 0; i < n; ++i)
    if (is_free[i]) x[i] = !warm_start.empty() ? warm_start[i] : fallback[i];
  auto apply = [&](const std::vector<double>& v, std::vector<double>& res) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y)
      for (int xx = 0; xx < width; ++xx) {
        const std::size_t i = std::size_t(y) * width + xx;
        res[i] = is_free[i] ? F.Apply(v, xx, y) : 0.0;
      }
  };
  auto precondition = [&](const std::vector<double>& res, std::vector<double>& zz) {
    if (o.multigrid) {
      std::copy(res.begin(), res.end(), F.b.begin());
      VCycle(levels, 0);
      std::copy(F.x.begin(), F.x.end(), zz.begin());
    } else {
      for (std::size_t i = 0; i < n; ++i) zz[i] = is_free[i] ? res[i] / F.diag[i] : 0.0;
    }
  };
  apply(x, Ap);
  for (std::size_t i = 0; i < n; ++i) r[i] = is_free[i] ? rhs[i] - Ap[i] : 0.0;
  const double bnorm = std::sqrt(Dot(F, rhs, rhs, rows));
  double rnorm = std::sqrt(Dot(F, r, r, rows));
  const double goal = o.tolerance * (bnorm > 0 ? bnorm : 1.0);
  if (out.free_pixels > 0 && rnorm > goal) {
    precondition(r, z);
    p = z;
    double rz = Dot(F, r, z, rows);
    for (int it = 1; it <= o.max_iterations; ++it) {
      apply(p, Ap);
      const double pAp = Dot(F, p, Ap, rows);
      if (!(pAp > 0)) break;
      const double alpha = rz / pAp;
#pragma omp parallel for schedule(static)
      for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * Ap[i];
      }
      out.iterations = it;
      rnorm = std::sqrt(Dot(F, r, r, rows));
      if (rnorm <= goal) break;
      precondition(r, z);
      const double rz_new = Dot(F, r, z, rows);
      const double beta = rz_new / rz;
      rz = rz_new;
#pragma omp parallel for schedule(static)
      for (std::int64_t i = 0; i < std::int64_t(n); ++i) p[i] = z[i] + beta * p[i];
    }
  }
  out.relative_residual = bnorm > 0 ? rnorm / bnorm : rnorm;

  // Perceived depth and its error.
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y)
    for (int xx = 0; xx < width; ++xx) {
      const std::size_t i = std::size_t(y) * width + xx;
      if (!object[i]) continue;
      float u = depth[i];
      if (is_free[i]) {
        u = static_cast<float>(x[i]);
      } else if (!feature[i]) {
        u = fallback[i];
      }
      out.perceived[i] = u;
      out.error[i] = u - depth[i];
    }
  return out;
}

}  // namespace

HarmonicDepth ComputeHarmonicDepth(int width, int height, std::span<const float> depth,
                                   std::span<const std::uint8_t> object,
                                   std::span<const std::uint8_t> feature,
                                   const DepthErrorField& nearest, const HarmonicOptions& o,
                                   std::span<const float> warm_start) {
  const std::size_t n = std::size_t(width) * height;
  assert(depth.size() == n && object.size() == n && feature.size() == n);
  assert(nearest.nearest.size() == n);
  assert(warm_start.empty() || warm_start.size() == n);
  // Solve on the bounding box of the object only: background pixels carry no unknowns, and
  // every pass of the solver runs over its whole grid (the object often covers a fifth of
  // the image). Cropping changes no value: background never couples.
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (object[std::size_t(y) * width + x]) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  HarmonicDepth out;
  out.perceived.assign(n, 0.f);
  out.error.assign(n, 0.f);
  if (x1 < 0) return out;
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  const std::size_t cn = std::size_t(cw) * ch;
  std::vector<float> cd(cn), cfall(cn), cwarm(warm_start.empty() ? 0 : cn);
  std::vector<std::uint8_t> co(cn), cf(cn);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const std::size_t i = std::size_t(y + y0) * width + (x + x0), j = std::size_t(y) * cw + x;
      cd[j] = depth[i];
      co[j] = object[i];
      cf[j] = feature[i];
      const std::int32_t q = nearest.nearest[i];
      cfall[j] = q >= 0 ? depth[q] : depth[i];
      if (!warm_start.empty()) cwarm[j] = warm_start[i];
    }
  HarmonicDepth c = Solve(cw, ch, cd, co, cf, cfall, o, cwarm);
  out.free_pixels = c.free_pixels;
  out.featureless_pixels = c.featureless_pixels;
  out.iterations = c.iterations;
  out.relative_residual = c.relative_residual;
  // Back to the full image; sums per row in row order.
  std::vector<double> row_sum(ch, 0.0);
  for (int y = 0; y < ch; ++y) {
    double s = 0;
    for (int x = 0; x < cw; ++x) {
      const std::size_t i = std::size_t(y + y0) * width + (x + x0), j = std::size_t(y) * cw + x;
      out.perceived[i] = c.perceived[j];
      out.error[i] = c.error[j];
      s += double(c.error[j]) * c.error[j];
    }
    row_sum[y] = s;
  }
  double sum = 0;
  for (double s : row_sum) sum += s;
  if (nearest.object_pixels > 0) {
    out.mse = sum / double(nearest.object_pixels);
    const double range = nearest.depth_max - nearest.depth_min;
    out.normalized_mse = range > 0 ? out.mse / (range * range) : 0.0;
  }
  return out;
}

}  // namespace st
