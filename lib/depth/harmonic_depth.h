#pragma once
// Harmonic perceived depth (issue 13; a model beside the thesis' nearest-feature rule of
// §4.4): the perceived depth u is a membrane stretched between the disparity edges, i.e. it
// solves the 4-neighbour Laplace equation over the object pixels with u = depth at the
// feature pixels (Dirichlet) and no flux to background pixels (the stencil only couples object
// pixels). Object pixels whose 4-connected object region holds no feature pixel have no
// boundary condition; they keep the nearest-feature value (depth_error.h).
//
// Solver: conjugate gradients on the free pixels, preconditioned with one symmetric V-cycle
// of an aggregation multigrid (2×2 blocks, Galerkin coarse operators with piecewise-constant
// interpolation, red-black Gauss–Seidel: red→black before, black→red after the coarse
// correction, so the preconditioner is symmetric; its levels are stored in float; the CG
// uses the flexible Polak–Ribière β, which tolerates the float rounding). Mixed precision
// (iterative refinement, session 10): the solution and its true residual are kept in double,
// each correction is solved by the PCG in float until the residual has shrunk by 1e-4 (or to
// the goal), then added and the true residual formed again; one step at the default
// tolerance. Grids below 65536 cells run serially. Started from `warm_start` when given
// (e.g. the previous light's solution inside an optimizer), else from the nearest-feature
// values. Stops when the true residual ‖b − A u‖₂ <= tolerance · ‖b‖₂ (b: the Dirichlet
// right-hand side; `relative_residual` reports it). Every reduction is a per-row partial in
// fixed lanes combined in row order: identical results for any thread count.
//
// Layout as gbuffer.h (row-major, row 0 top); depth in world units.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "depth/depth_error.h"

namespace st {

struct HarmonicOptions {
  double tolerance = 1e-5;  // relative residual (depth_mse needs ~3 digits)
  int max_iterations = 500;
  bool multigrid = true;  // false: Jacobi preconditioner (for comparison)
};

struct HarmonicDepth {
  std::vector<float> perceived;        // 0 outside the object
  std::vector<float> error;            // perceived − actual; 0 outside the object
  std::size_t free_pixels = 0;         // unknowns of the solve
  std::size_t featureless_pixels = 0;  // object pixels in regions without features
  int iterations = 0;            // PCG iterations (all refinement steps)
  double relative_residual = 0;  // of the true residual ‖b − A u‖ / ‖b‖
  double mse = 0;             // mean error² over object pixels
  double normalized_mse = 0;  // mse / depth range² (the bake report's depth_mse_harmonic)
};

// `nearest`: ComputeDepthError of the same inputs (its `nearest` labels and depth range).
// Preconditions: all spans width·height; feature pixels are object pixels.
HarmonicDepth ComputeHarmonicDepth(int width, int height, std::span<const float> depth,
                                   std::span<const std::uint8_t> object,
                                   std::span<const std::uint8_t> feature,
                                   const DepthErrorField& nearest,
                                   const HarmonicOptions& options = {},
                                   std::span<const float> warm_start = {});

// Scratch memory of the solver (every array of a solve, ~50 bytes per bounding-box pixel),
// kept between calls: at 1024² a solve into fresh memory spent about half its time in page
// faults and zeroing (docs/depth.md). Callers that solve many images (an optimizer, the
// pipeline's keyframes) keep one per thread; results do not depend on what it held before.
struct HarmonicWorkspace {
  HarmonicWorkspace();
  ~HarmonicWorkspace();
  HarmonicWorkspace(HarmonicWorkspace&&) noexcept;
  HarmonicWorkspace& operator=(HarmonicWorkspace&&) noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

// The same into `out`, reusing its vectors and the workspace's storage (no allocation when
// sizes repeat). `warm_start` must not alias out.perceived.
void ComputeHarmonicDepth(int width, int height, std::span<const float> depth,
                          std::span<const std::uint8_t> object,
                          std::span<const std::uint8_t> feature, const DepthErrorField& nearest,
                          const HarmonicOptions& options, std::span<const float> warm_start,
                          HarmonicWorkspace& workspace, HarmonicDepth& out);

}  // namespace st
