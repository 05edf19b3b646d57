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
// Matrix-free conjugate gradients with a Jacobi preconditioner, warm-started from the
// caller's x: one iteration is O(edges), and the iteration count is set by the ratio of the
// largest edge weight to the smallest data weight (the smoothing radius in edges), not by
// the vertex count, so the solve is linear in the mesh size for a fixed radius (measured in
// docs/benchmarks.md). Replaces a sparse Cholesky factorization, which grew ≈ n^2.1.
//
// Deterministic for any thread count: each row is gathered by one iteration, and dot
// products are summed over fixed 4096-entry blocks in block order.

#include <cstdint>
#include <span>
#include <vector>

#include "shading/build_vertex_graph.h"

namespace st {

struct ScreenedPoissonProblem {
  const VertexGraph* graph = nullptr;
  std::span<const double> edge_weight;   // one per graph.nbr entry, symmetric (λ_ij = λ_ji)
  std::span<const double> data_weight;   // w, one per vertex
  std::span<const double> target;        // t, one per vertex
  std::span<const std::uint8_t> held;    // 1 = x is its target exactly; empty = none
};

struct ConjugateGradientOptions {
  double tolerance = 1e-6;  // stop when ‖r‖₂ ≤ tolerance · ‖W t‖₂
  int max_iterations = 1000;
};

struct ConjugateGradientStats {
  int iterations = 0;
  double relative_residual = 0;
};

// `x`: the warm start on entry (resized to the vertex count and zero-filled when its size
// differs), the solution on return. Preconditions: spans sized as documented above.
ConjugateGradientStats SolveScreenedPoisson(const ScreenedPoissonProblem& problem,
                                            const ConjugateGradientOptions& options,
                                            std::vector<double>* x);

}  // namespace st
