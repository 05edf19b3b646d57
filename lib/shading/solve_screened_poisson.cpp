#include "shading/solve_screened_poisson.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace st {
namespace {

constexpr std::int64_t kBlock = 4096;
// Below this many vertices one thread does it all: a parallel region costs more than the
// work (and much more on a loaded machine).
constexpr std::int64_t kParallelMin = 32768;

// f(begin, end) → partial sum, over fixed blocks; the partials are added in block order, so
// the sum has the same bits for any thread count.
template <typename F>
double Blocks(std::int64_t n, std::vector<double>& partial, F f) {
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  partial.resize(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t b = 0; b < nb; ++b)
    partial[static_cast<std::size_t>(b)] = f(b * kBlock, std::min(n, (b + 1) * kBlock));
  double s = 0;
  for (double p : partial) s += p;
  return s;
}

// Two sums in one pass, the same way.
template <typename F>
std::pair<double, double> Blocks2(std::int64_t n, std::vector<double>& partial, F f) {
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  partial.resize(2 * static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t b = 0; b < nb; ++b) {
    const auto [u, v] = f(b * kBlock, std::min(n, (b + 1) * kBlock));
    partial[2 * static_cast<std::size_t>(b)] = u;
    partial[2 * static_cast<std::size_t>(b) + 1] = v;
  }
  double su = 0, sv = 0;
  for (std::int64_t b = 0; b < nb; ++b) {
    su += partial[2 * static_cast<std::size_t>(b)];
    sv += partial[2 * static_cast<std::size_t>(b) + 1];
  }
  return {su, sv};
}

}  // namespace

ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& P,
                                            const ConjugateGradientOptions& o,
                                            std::vector<double>* xp) {
  assert(P.graph != nullptr);
  const VertexGraph& g = *P.graph;
  const std::int64_t n = static_cast<std::int64_t>(g.vertex_count());
  assert(P.edge_weight.size() == g.nbr.size());
  assert(P.data_weight.size() == static_cast<std::size_t>(n));
  assert(P.target.size() == static_cast<std::size_t>(n));
  assert(P.held.empty() || P.held.size() == static_cast<std::size_t>(n));
  std::vector<double>& x = *xp;
  if (x.size() != static_cast<std::size_t>(n)) x.assign(static_cast<std::size_t>(n), 0.0);
  const std::size_t un = static_cast<std::size_t>(n);

  // Inverse diagonal; 0 marks a fixed row (held, or nothing holds it: then at 0). A fixed
  // row's column moves to the right-hand side, which keeps the system symmetric.
  std::vector<double> inv(un), b(un), r(un), z(un), p(un), q(un), partial;
  std::vector<float> w(g.nbr.size());
  auto inverse_diagonal = [&](std::int64_t i) {
    double d = P.data_weight[i];
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) d += P.edge_weight[k];
    if (!(d > 0)) {
      x[i] = 0;
      return 0.0;
    }
    if (!P.held.empty() && P.held[i]) {
      x[i] = P.target[i];
      return 0.0;
    }
    return 1.0 / d;
  };
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) inv[i] = inverse_diagonal(i);
  // Free rows: float edge weights toward free columns; b = W t + the fixed columns' share.
  auto spmv_row = [&](const std::vector<double>& v, std::int64_t i) {
    double s = v[i] / inv[i];
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) s -= w[k] * v[g.nbr[k]];
    return s;
  };
  const double bb = Blocks(n, partial, [&](std::int64_t lo, std::int64_t hi) {
    double s = 0;
    for (std::int64_t i = lo; i < hi; ++i) {
      b[i] = 0;
      if (inv[i] == 0) {
        for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) w[k] = 0.f;
        continue;
      }
      b[i] = P.data_weight[i] * P.target[i];
      for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) {
        const std::uint32_t j = g.nbr[k];
        w[k] = inv[j] > 0 ? static_cast<float>(P.edge_weight[k]) : 0.f;
        if (inv[j] == 0) b[i] += P.edge_weight[k] * x[j];
      }
      s += b[i] * b[i];
    }
    return s;
  });
  ConjugateGradientStats st;
  const double bnorm = std::sqrt(bb);
  if (!(bnorm > 0)) {
    for (std::int64_t i = 0; i < n; ++i)
      if (inv[i] > 0) x[i] = 0.0;
    return st;
  }
  auto [rz, rr] = Blocks2(n, partial, [&](std::int64_t lo, std::int64_t hi) {
    double s = 0, t = 0;
    for (std::int64_t i = lo; i < hi; ++i) {
      r[i] = inv[i] > 0 ? b[i] - spmv_row(x, i) : 0.0;
      z[i] = r[i] * inv[i];
      p[i] = z[i];
      s += r[i] * z[i];
      t += r[i] * r[i];
    }
    return std::pair<double, double>(s, t);
  });
  const double stop = o.tolerance * bnorm;
  while (std::sqrt(rr) > stop && st.iterations < o.max_iterations) {
    // q = A p and p·q in one pass.
    const double pq = Blocks(n, partial, [&](std::int64_t lo, std::int64_t hi) {
      double s = 0;
      for (std::int64_t i = lo; i < hi; ++i) {
        q[i] = inv[i] > 0 ? spmv_row(p, i) : 0.0;
        s += p[i] * q[i];
      }
      return s;
    });
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    // x, r, z updated and r·z, r·r summed in one pass.
    const auto [rz_next, rr_next] = Blocks2(n, partial, [&](std::int64_t lo, std::int64_t hi) {
      double s = 0, t = 0;
      for (std::int64_t i = lo; i < hi; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        z[i] = r[i] * inv[i];
        s += r[i] * z[i];
        t += r[i] * r[i];
      }
      return std::pair<double, double>(s, t);
    });
    rr = rr_next;
    const double beta = rz_next / rz;
    rz = rz_next;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::int64_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    ++st.iterations;
  }
  st.relative_residual = std::sqrt(rr) / bnorm;
  return st;
}

}  // namespace st
