#pragma once
// Screened Poisson smoothing on a mesh's vertex graph, the linear solve of the shading
// offsets (docs/shading.md "Solver"):
//
//     (W + L) x = W t,    (L x)_i = Σ_j λ_ij (x_i − x_j)
//
// W = diag(w) per-vertex data weights ≥ 0, λ_ij ≥ 0 symmetric edge weights (0 cuts an edge),
// t the per-vertex targets. Held vertices keep exactly their target (Dirichlet); a vertex
// with no data weight and no weighted edge is held at 0, so the system is always definite.
//
// Conjugate gradients on the free rows only, preconditioned by a coarse correction on the
// mesh graph (ConjugateGradientOptions::preconditioner; Jacobi for small systems): held rows, rows
// without any weight and zero-weight edges are dropped into a compact CSR system (vertex
// order kept; fixed neighbours move to the right-hand side), so a small free set (the cut
// borders' bands) costs only its size per iteration. Warm-started from the caller's x.
// One iteration is O(free edges), and the iteration count is set by the ratio of the
// largest edge weight to the smallest data weight (the smoothing radius in edges), not by
// the vertex count, so the solve is linear in the mesh size for a fixed radius (measured in
// docs/benchmarks.md "Offsets scaling"). Replaced a sparse Cholesky factorization (session
// 3), which grew ≈ n^2.1.
//
// Deterministic for any thread count: each row is gathered by one iteration, and dot
// products are summed over fixed 4096-row blocks in block order (maxima are exact).

#include <cstdint>
#include <span>
#include <vector>

#include "shading/build_vertex_graph.h"

namespace st {

struct ScreenedPoissonProblem {
  const VertexGraph* graph = nullptr;
  std::span<const double> edge_weight;  // one per graph.nbr entry, symmetric (λ_ij = λ_ji)
  std::span<const double> data_weight;  // w, one per vertex
  std::span<const double> target;       // t, one per vertex
  std::span<const std::uint8_t> held;   // 1 = x is its target exactly; empty = none
  // The caller's name for (graph, edge_weight, data_weight, held) — what the compact
  // system's rows, entries and diagonal are made of. A solve with a workspace that last
  // assembled the same nonzero id reuses them and rebuilds only the right-hand side (from
  // the targets and the fixed neighbours' values): the caller promises those four are
  // unchanged. 0 = unknown, always assembled.
  std::uint64_t structure = 0;
};

// What SolveScreenedPoisson keeps between calls: the compact system and the CG vectors,
// so that repeated solves of one mesh allocate nothing after the first, and solves with
// an unchanged structure (ScreenedPoissonProblem::structure) skip its assembly. The same
// bits as solving without one. Members are the solver's; a caller only owns and reuses it.
struct ScreenedPoissonBlockSums {  // per-block partial sums a, b and a maximum c
  double a = 0, b = 0, c = 0;
};
// One coarse level of the aggregation preconditioner (ConjugateGradientOptions::
// preconditioner): the rows of the finer level grouped into aggregates, and the Galerkin
// system P^T A P of piecewise-constant prolongation P over them.
struct ScreenedPoissonLevel {
  std::vector<std::uint32_t> aggregate;                 // finer row → this level's row
  std::vector<std::uint32_t> member_begin, member;      // this level's row → finer rows
  std::vector<std::uint32_t> begin, col;                // off-diagonal entries (CSR)
  std::vector<double> weight, diag, inv_diag;           // A_ij = −weight; A_ii = diag
  std::vector<double> b, x, t;                          // V-cycle vectors
};
struct ScreenedPoissonWorkspace {
  std::uint64_t structure = 0;            // id the members below were assembled for
  std::vector<std::int32_t> index;        // per vertex: compact row, −1 fixed at 0, −2 held
  std::vector<std::uint32_t> vertex;      // compact row → vertex
  std::vector<std::uint32_t> fixed_vertex;  // the other vertices (index < 0), ascending
  std::vector<std::uint32_t> begin, col;  // CSR over compact rows
  std::vector<float> weight;              // λ_ij per entry; empty: all `uniform`
  float uniform = 0;
  // Per compact row, its weighted edges to fixed vertices (graph entry indices, graph order):
  // what the right-hand side gathers from the fixed neighbours' values.
  std::vector<std::uint32_t> fixed_begin, fixed_edge;
  std::vector<double> diag, b;     // w_i + Σ_j λ_ij; right-hand side
  std::vector<float> inv_diag;     // Jacobi preconditioner
  double lo = 0, hi = 0;           // range of the values the solution mixes
  std::vector<double> x, r, p, q;  // CG vectors over the compact rows
  std::vector<ScreenedPoissonBlockSums> partial, lo_hi;
  std::vector<ScreenedPoissonLevel> levels;  // coarse levels (kAggregation; built per assembly)
  std::vector<double> z;                     // preconditioned residual
};

// kJacobi: z = D⁻¹ r. kAggregation (session 9): a coarse correction on the mesh graph —
// the free rows grouped greedily into aggregates (a row and its free neighbours, Vaněk et
// al.), the Galerkin systems P^T A P of piecewise-constant P, coarsened again down to 256
// rows; z = ω D⁻¹ r + P M_c P^T r with M_c one damped-Jacobi V-cycle over the coarse levels
// (additive at the fine level: no extra product with the fine matrix). Built once per
// assembly (serial, so the same for any thread count). Used for systems of at least
// `aggregation_min_rows` free rows; the stopping rule is the same for both.
enum class Preconditioner { kJacobi, kAggregation };

struct ConjugateGradientOptions {
  // Stopping rule, tied to what the solution is for: the offsets are stored at
  // `quantum_bits` over their range (docs/format.md), so the solve stops when every free
  // row's Jacobi correction |r_i| / A_ii is at most quantum_fraction · q, with
  // q = (hi − lo) / (2^bits − 1) and [lo, hi] the range of the values the solution is a
  // weighted mean of (data rows' targets, fixed neighbours' values; the discrete maximum
  // principle keeps every free value inside it). The error left is e = A⁻¹ r. When every
  // free row has a data weight, A being a diagonally dominant M-matrix gives
  // ‖e‖∞ ≤ max_i(A_ii / w_i) · ‖D⁻¹ r‖∞, i.e. 1 + Σ_j λ_ij / w_i ≈ 55 corrections for
  // λ = 9, w = 1, valence 6: the default fraction 1/64 keeps e below one quantum there.
  // Rows without data weight (harmonic fill, blend bands) have no such bound; measured:
  // ≤ 0.2 q on the offsets of Spot ×2 (docs/benchmarks.md "Offsets scaling"), 0.02–0.15 q
  // against the direct solve in tests/shading/test_solve_screened_poisson.cpp, which holds
  // it below q / 2.
  int quantum_bits = 10;
  double quantum_fraction = 1.0 / 64;
  // Also stop when ‖r‖₂ ≤ tolerance · ‖b‖₂ (0 = only the rule above; ComputeOffsets passes
  // its solver_tolerance, 1e-4, which on the shared meshes is reached after the rule above).
  double tolerance = 0;
  int max_iterations = 1000;
  Preconditioner preconditioner = Preconditioner::kAggregation;
  std::int64_t aggregation_min_rows = 4096;  // smaller systems: Jacobi (the levels cost more)
};

struct ConjugateGradientStats {
  int iterations = 0;
  std::size_t free_rows = 0;     // unknowns of the compact system
  double quantum = 0;            // q of the stopping rule (0: nothing to mix)
  double max_correction = 0;     // max_i |r_i| / A_ii at the end
  double relative_residual = 0;  // ‖r‖₂ / ‖b‖₂ at the end (b of the compact system)
};

// q = (hi − lo) / (2^bits − 1): the step of `bits`-bit quantization over [lo, hi].
double SolutionQuantum(double lo, double hi, int bits);

// `x`: the warm start on entry (resized to the vertex count and zero-filled when its size
// differs), the solution on return. Preconditions: spans sized as documented above.
ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& problem,
                                            const ConjugateGradientOptions& options,
                                            std::vector<double>* x);
// The same with the caller's workspace (see ScreenedPoissonWorkspace): identical results.
ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& problem,
                                            const ConjugateGradientOptions& options,
                                            std::vector<double>* x,
                                            ScreenedPoissonWorkspace* workspace);

// Assembles the compact system of `problem` (its structure id must be ≠ 0) into `workspace`,
// as a solve with `options` would (with the preconditioner's levels): a later solve with
// that workspace (or a copy of it), the same id and options starts at its right-hand side.
// For a caller that prepares the first system once and solves it for several right-hand
// sides (compute_offsets.h OffsetSetup).
void AssembleScreenedPoisson(const ScreenedPoissonProblem& problem,
                             const ConjugateGradientOptions& options,
                             ScreenedPoissonWorkspace* workspace);

}  // namespace st
