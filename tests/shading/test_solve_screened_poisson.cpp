// The offsets' linear solve (lib/shading/solve_screened_poisson.h) against an independent
// reference: Eigen's sparse Cholesky on the same assembled matrix, with data weights, cut
// edges and pinned vertices — to solver precision when asked, and within half a quantum of
// the 10-bit storage with the default stopping rule; a small free set (a band) among many
// fixed rows; the iteration count does not grow with the mesh (what makes the solve linear
// in n); warm starts; thread invariance; the vertex graph.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>

#include "core/parallel.h"
#include "shading/build_vertex_graph.h"
#include "shading/solve_screened_poisson.h"
#include "support/shapes.h"

namespace st {
namespace {

struct System {
  VertexGraph graph;
  std::vector<double> edge, data, target;
  std::vector<std::uint8_t> held;
  ScreenedPoissonProblem Problem() const {
    return {&graph, edge, data, target, held};
  }
};

// Deterministic pseudo-random weights: every third vertex without data, a band of cut edges,
// a few held vertices.
System MakeSystem(const Mesh& m, double lambda) {
  System s;
  s.graph = BuildVertexGraph(m);
  const std::size_t n = m.positions.size();
  s.data.resize(n);
  s.target.resize(n);
  s.held.assign(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    s.data[v] = v % 3 == 0 ? 0.0 : 1.0;
    s.target[v] = std::sin(3 * m.positions[v].x()) + (m.positions[v].y() > 0.3 ? 0.5 : 0.0);
    s.held[v] = v % 97 == 5;
  }
  s.edge.resize(s.graph.nbr.size());
  for (std::size_t v = 0; v < n; ++v)
    for (std::uint32_t k = s.graph.begin[v]; k < s.graph.begin[v + 1]; ++k) {
      const std::size_t u = s.graph.nbr[k];
      const bool cut = (m.positions[v].z() > 0.5) != (m.positions[u].z() > 0.5);
      s.edge[k] = cut ? 0.0 : lambda;
    }
  return s;
}

// Sparse-Cholesky reference: held vertices eliminated (their value moved to the right-hand
// side), the rest assembled as (W + L) and factorized.
std::vector<double> Reference(const System& s) {
  const std::size_t n = s.graph.vertex_count();
  std::vector<double> diag(n, 0.0), value(n, 0.0);
  std::vector<std::uint8_t> fixed(n);
  for (std::size_t v = 0; v < n; ++v) {
    diag[v] = s.data[v];
    for (std::uint32_t k = s.graph.begin[v]; k < s.graph.begin[v + 1]; ++k) diag[v] += s.edge[k];
    fixed[v] = s.held[v] || !(diag[v] > 0);
    value[v] = s.held[v] && diag[v] > 0 ? s.target[v] : 0.0;
  }
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd b(n);
  for (std::size_t v = 0; v < n; ++v) {
    b[v] = fixed[v] ? value[v] : s.data[v] * s.target[v];
    trip.emplace_back(v, v, fixed[v] ? 1.0 : diag[v]);
    if (fixed[v]) continue;
    for (std::uint32_t k = s.graph.begin[v]; k < s.graph.begin[v + 1]; ++k) {
      const std::size_t u = s.graph.nbr[k];
      if (fixed[u])
        b[v] += s.edge[k] * value[u];
      else
        trip.emplace_back(v, u, -s.edge[k]);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd x = ldlt.solve(b);
  return std::vector<double>(x.data(), x.data() + n);
}

TEST(VertexGraph, IcosphereHasTheIcosahedronsValences) {
  const Mesh m = test::Icosphere(1.0, 2);
  const VertexGraph g = BuildVertexGraph(m);
  ASSERT_EQ(g.vertex_count(), m.positions.size());
  // Euler: E = 3F/2, so Σ degree = 2E = 3F; 12 vertices of valence 5, the rest 6.
  EXPECT_EQ(g.nbr.size(), 3 * m.triangles.size());
  int five = 0;
  for (std::size_t v = 0; v < g.vertex_count(); ++v) {
    const std::uint32_t deg = g.begin[v + 1] - g.begin[v];
    five += deg == 5;
    EXPECT_TRUE(deg == 5 || deg == 6);
    for (std::uint32_t k = g.begin[v]; k + 1 < g.begin[v + 1]; ++k) EXPECT_LT(g.nbr[k], g.nbr[k + 1]);
  }
  EXPECT_EQ(five, 12);
}

TEST(SolveScreenedPoisson, MatchesSparseCholesky) {
  const Mesh m = test::Icosphere(1.0, 4);
  const System s = MakeSystem(m, 9.0);
  std::vector<double> x;
  ConjugateGradientOptions o;
  o.quantum_fraction = 1e-9;  // far below the storage quantum: to solver precision
  const ConjugateGradientStats st = SolveScreenedPoisson(s.Problem(), o, &x);
  EXPECT_LE(st.max_correction, 1e-9 * st.quantum);
  const std::vector<double> ref = Reference(s);
  double err = 0, mag = 0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    err = std::max(err, std::abs(x[v] - ref[v]));
    mag = std::max(mag, std::abs(ref[v]));
    if (s.held[v]) {
      EXPECT_EQ(x[v], s.target[v]);
    }
  }
  EXPECT_GT(mag, 0.1);
  EXPECT_LT(err, 1e-7 * mag);
}

// The default stopping rule: within half a quantum of 10 bits over the solution's range
// (what the bake stores) of the direct solve, at a fraction of the iterations to precision.
TEST(SolveScreenedPoisson, DefaultStopIsWithinHalfAStorageQuantum) {
  for (double lambda : {1.0, 9.0, 36.0}) {
    const System s = MakeSystem(test::Icosphere(1.0, 5), lambda);
    const std::vector<double> ref = Reference(s);
    std::vector<double> x, tight;
    const ConjugateGradientStats st = SolveScreenedPoisson(s.Problem(), {}, &x);
    ConjugateGradientOptions o;
    o.quantum_fraction = 1e-9;
    const int precise = SolveScreenedPoisson(s.Problem(), o, &tight).iterations;
    double lo = INFINITY, hi = -INFINITY, err = 0;
    for (std::size_t v = 0; v < x.size(); ++v) {
      lo = std::min(lo, ref[v]);
      hi = std::max(hi, ref[v]);
      err = std::max(err, std::abs(x[v] - ref[v]));
    }
    const double q = SolutionQuantum(lo, hi, 10);  // what the bake's 10 bits resolve
    ASSERT_GT(q, 0);
    EXPECT_LE(st.quantum, 1.0001 * SolutionQuantum(-1.0, 1.5, 10));  // inputs' range
    EXPECT_LT(err, 0.5 * q) << "lambda " << lambda;
    EXPECT_LT(st.iterations, precise) << "lambda " << lambda;
  }
}

// A band of free rows between held ones (the offsets' blend of a cut border): only the
// band is solved, and it matches the direct solve of the whole system.
TEST(SolveScreenedPoisson, SmallFreeSetAmongFixedRows) {
  const Mesh m = test::Icosphere(1.0, 5);
  System s = MakeSystem(m, 1.0);
  std::size_t free_rows = 0;
  for (std::size_t v = 0; v < s.held.size(); ++v) {
    s.held[v] = std::abs(m.positions[v].z()) > 0.05;
    s.data[v] = 0;
    free_rows += !s.held[v];
  }
  std::vector<double> x;
  ConjugateGradientOptions o;
  o.quantum_fraction = 1e-9;
  const ConjugateGradientStats st = SolveScreenedPoisson(s.Problem(), o, &x);
  EXPECT_EQ(st.free_rows, free_rows);
  EXPECT_LT(free_rows, s.held.size() / 10);
  const std::vector<double> ref = Reference(s);
  for (std::size_t v = 0; v < x.size(); ++v) EXPECT_NEAR(x[v], ref[v], 1e-7) << v;
}

TEST(SolveScreenedPoisson, QuantumOfTheStorage) {
  EXPECT_DOUBLE_EQ(SolutionQuantum(-0.5, 0.5, 10), 1.0 / 1023);
  EXPECT_EQ(SolutionQuantum(0.3, 0.3, 10), 0.0);
  // Everything the free rows mix is one value: the solution is that value, no iterations.
  const System base = MakeSystem(test::Icosphere(1.0, 3), 9.0);
  System s = base;
  for (double& t : s.target) t = 0.25;
  std::vector<double> x;
  const ConjugateGradientStats st = SolveScreenedPoisson(s.Problem(), {}, &x);
  EXPECT_EQ(st.iterations, 0);
  for (double v : x) EXPECT_EQ(v, 0.25);
}

TEST(SolveScreenedPoisson, IterationsDoNotGrowWithTheMesh) {
  // Same smoothing radius in edges on meshes 16× apart in size: the iteration count (the
  // whole cost beyond O(n) per iteration) stays about the same.
  ConjugateGradientOptions o;
  std::vector<double> x;
  const System small = MakeSystem(test::Icosphere(1.0, 4), 9.0);
  const int a = SolveScreenedPoisson(small.Problem(), o, &x).iterations;
  x.clear();
  const System big = MakeSystem(test::Icosphere(1.0, 6), 9.0);
  const int b = SolveScreenedPoisson(big.Problem(), o, &x).iterations;
  EXPECT_GT(a, 5);
  EXPECT_LT(b, 1.6 * a) << "small " << a << ", big " << b;
}

TEST(SolveScreenedPoisson, WarmStartFromTheSolutionNeedsNoIterations) {
  const System s = MakeSystem(test::Icosphere(1.0, 4), 9.0);
  std::vector<double> x;
  ConjugateGradientOptions o;
  SolveScreenedPoisson(s.Problem(), o, &x);
  const std::vector<double> first = x;
  const ConjugateGradientStats again = SolveScreenedPoisson(s.Problem(), o, &x);
  EXPECT_EQ(again.iterations, 0);
  EXPECT_EQ(x, first);
}

TEST(SolveScreenedPoisson, SameBitsForAnyThreadCount) {
  // 40,962 vertices: above the solver's parallel threshold (32,768 free rows).
  const System s = MakeSystem(test::Icosphere(1.0, 6), 9.0);
  ConjugateGradientOptions o;
  std::vector<double> a, b;
  SetThreadCount(1);
  SolveScreenedPoisson(s.Problem(), o, &a);
  SetThreadCount(2);
  SolveScreenedPoisson(s.Problem(), o, &b);
  SetThreadCount(0);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace st

namespace st {
namespace {

// A workspace reused over solves (the offsets' refinement rounds): with the structure id
// unchanged only the right-hand side is rebuilt, so new targets and new fixed neighbours'
// values must reach the solution exactly as in a cold solve (same bits, same iterations),
// and a new id (a changed held set) must re-assemble. The direct solve is the reference that
// a stale right-hand side or a stale structure could not match.
TEST(SolveScreenedPoisson, ReusedWorkspaceGivesTheColdSolvesBits) {
  const Mesh m = test::Icosphere(1.0, 4);
  System s = MakeSystem(m, 9.0);
  ScreenedPoissonWorkspace ws;
  ConjugateGradientOptions o;
  o.quantum_fraction = 1e-9;
  std::vector<double> warm, cold;
  const std::uint64_t ids[] = {7, 7, 7, 8};
  for (int round = 0; round < 4; ++round) {
    for (std::size_t v = 0; v < s.target.size(); ++v)
      s.target[v] += 0.1 * round * std::cos(double(v + round));
    if (round == 3)
      for (std::size_t v = 0; v < s.held.size(); ++v) s.held[v] = v % 89 == 3;  // new structure
    ScreenedPoissonProblem p = s.Problem();
    p.structure = ids[round];
    cold = warm;  // the same warm start for both
    const ConjugateGradientStats a = SolveScreenedPoisson(p, o, &warm, &ws);
    const ConjugateGradientStats b = SolveScreenedPoisson(s.Problem(), o, &cold);
    EXPECT_EQ(a.iterations, b.iterations) << "round " << round;
    EXPECT_EQ(warm, cold) << "round " << round;
    const std::vector<double> ref = Reference(s);
    double err = 0;
    for (std::size_t v = 0; v < ref.size(); ++v) err = std::max(err, std::abs(warm[v] - ref[v]));
    EXPECT_LT(err, 1e-6) << "round " << round;
  }
}

}  // namespace
}  // namespace st

namespace st {
namespace {

// The aggregation preconditioner (Preconditioner::kAggregation) solves the same system: to
// solver precision against the direct solve, within half a storage quantum with the default
// stop, in fewer iterations than Jacobi where the offsets need it (a harmonic fill: a cap of
// rows without data weight, whose smooth error Jacobi removes slowly), with the same bits for
// any thread count and for a reused workspace (its levels are rebuilt when the structure
// changes).
TEST(SolveScreenedPoisson, AggregationPreconditionerMatchesTheDirectSolve) {
  const Mesh m = test::Icosphere(1.0, 6);  // 40,962 vertices: several levels, parallel loops
  System s = MakeSystem(m, 9.0);
  for (std::size_t v = 0; v < s.data.size(); ++v)
    if (m.positions[v].z() < -0.3) s.data[v] = 0;  // the unseen side: harmonic fill
  const std::vector<double> ref = Reference(s);
  double lo = INFINITY, hi = -INFINITY, mag = 0;
  for (double v : ref) lo = std::min(lo, v), hi = std::max(hi, v), mag = std::max(mag, std::abs(v));
  ConjugateGradientOptions jacobi, agg;
  jacobi.preconditioner = Preconditioner::kJacobi;
  agg.preconditioner = Preconditioner::kAggregation;
  ConjugateGradientOptions precise = agg;
  precise.quantum_fraction = 1e-9;
  std::vector<double> x, y, z;
  const ConjugateGradientStats a = SolveScreenedPoisson(s.Problem(), precise, &x);
  double err = 0;
  for (std::size_t v = 0; v < x.size(); ++v) err = std::max(err, std::abs(x[v] - ref[v]));
  EXPECT_LT(err, 1e-7 * mag);
  EXPECT_LE(a.max_correction, 1e-9 * a.quantum);
  const ConjugateGradientStats b = SolveScreenedPoisson(s.Problem(), agg, &y);
  const ConjugateGradientStats c = SolveScreenedPoisson(s.Problem(), jacobi, &z);
  err = 0;
  for (std::size_t v = 0; v < y.size(); ++v) err = std::max(err, std::abs(y[v] - ref[v]));
  EXPECT_LT(err, 0.5 * SolutionQuantum(lo, hi, 10));
  EXPECT_LT(2 * b.iterations, c.iterations) << "aggregation " << b.iterations << ", jacobi " << c.iterations;
  // Thread counts, and a workspace reused across a change of structure.
  std::vector<double> one, two;
  SetThreadCount(1);
  SolveScreenedPoisson(s.Problem(), agg, &one);
  SetThreadCount(2);
  SolveScreenedPoisson(s.Problem(), agg, &two);
  SetThreadCount(0);
  EXPECT_EQ(one, two);
  ScreenedPoissonWorkspace ws;
  for (std::uint64_t id : {3, 3, 4}) {
    if (id == 4)
      for (std::size_t v = 0; v < s.held.size(); ++v) s.held[v] = v % 89 == 3;
    ScreenedPoissonProblem p = s.Problem();
    p.structure = id;
    std::vector<double> warm(s.target.size(), 0.0), cold = warm;
    SolveScreenedPoisson(p, agg, &warm, &ws);
    SolveScreenedPoisson(s.Problem(), agg, &cold);
    EXPECT_EQ(warm, cold) << "structure " << id;
  }
}

}  // namespace
}  // namespace st
