#pragma once
// View-dependent curvature for apparent ridges (Judd, Durand, Adelson, "Apparent Ridges for
// Line Drawing", SIGGRAPH 2007, §3-4; thesis §3.4, §4.2). Conventions follow the rtsc
// program (Rusinkiewicz et al.) so that thresholds are comparable with it:
//
// - Per vertex, the view vector w = (eye − p)/|eye − p| (a center eye, perspective: every
//   vertex has its own view vector; no projection matrix is involved).
// - The projected shape operator Q = S·P⁻¹ with S = diag(k1, k2) in the (d1, d2) frame and
//   P⁻¹ = I + (1/|n·w| − 1)·ŵŵᵀ, ŵ the unit tangent part of w (JDA07 eq. 2-3).
// - `q1` is the LARGEST EIGENVALUE OF QᵀQ, i.e. the SQUARE of the maximum view-dependent
//   curvature (as rtsc's compute_viewdep_curv; interfaces.md "Ridges CSV"). Units 1/length².
// - `t1` is its unit eigenvector, stored as a world-space tangent vector t1x·d1 + t1y·d2.
//   Its sign is arbitrary; the ridge test (apparent_ridges.h) uses Dt1q1·t1, which is not.
// - `Dt1q1` = the derivative of q1 along t1 divided by |n·w| (rtsc's "projected" distance),
//   units 1/length³. Two ways (ViewCurvatureOptions::derivative):
//   * kFiniteDifference (default, rtsc's compute_Dt1q1): for each triangle of the vertex
//     (increasing triangle index, trimesh2's adjacent-faces order) whose opposite edge the
//     line through the vertex along t1 crosses (edge weight in [0, 1)), the difference of
//     q1 at the crossing (linear along the edge) and at the vertex, divided by the signed
//     distance along t1 times |n·w|; the mean of the first two such estimates, the only one
//     when there is one, 0 when there is none (boundaries, degenerate fans).
//   * kAnalytic: the exact first-order derivative from the curvature derivative tensor
//     dcurv (Rusinkiewicz 2004): dS from C_ijk, dn = S·t, parallel-transported frame, and
//     the change of the view vector with position (docs/lines.md "Derivative of q1").
//     Smoother, but not what rtsc (or the oracle) draws; kept for comparison.
//
// Units: world units of the mesh. Results are bit-identical for any thread count.

#include <Eigen/Core>
#include <vector>

#include "curvature/curvature.h"
#include "mesh/mesh.h"
#include "mesh/mesh_adjacency.h"

namespace st {

struct ViewDependentCurvature {
  std::vector<double> ndotv;        // n·w (> 0 front-facing)
  std::vector<double> q1;           // (max view-dependent curvature)², >= 0
  std::vector<Eigen::Vector3d> t1;  // unit world-space tangent, direction of q1
  std::vector<double> Dt1q1;        // derivative of q1 along t1 (see above)
};

enum class Dt1q1Method { kFiniteDifference, kAnalytic };

struct ViewCurvatureOptions {
  Dt1q1Method derivative = Dt1q1Method::kFiniteDifference;
};

// Preconditions: `curv` computed on `mesh` (same vertex count); `corners` built from `mesh`
// (BuildVertexCorners; only read by kFiniteDifference; build it once per mesh and reuse it
// for every view). Vertices at the eye get zeros.
ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const VertexCorners& corners,
                                                     const Eigen::Vector3d& eye,
                                                     const ViewCurvatureOptions& options = {});
// Convenience: builds the adjacency itself.
ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const Eigen::Vector3d& eye,
                                                     const ViewCurvatureOptions& options = {});

// rtsc's feature size ("1% of the reciprocal of the 10-th percentile curvature"):
// min(0.01 / p10, 0.05 · R), p10 = element int(0.1·count) of |k1|, |k2| over min(V, 500)
// vertices drawn with rtsc's LCG (randq = 1664525·randq + 1013904223 from 0, index =
// randq mod V, unreferenced vertices included, as their zero curvature); R = the radius of
// the smallest sphere enclosing all vertices (MinimalEnclosingSphere). Length units.
// Returns 0.05·R when p10 == 0.
double DefaultFeatureSize(const Mesh& mesh, const CurvatureField& curv);

// Radius of the smallest sphere enclosing every vertex position (unreferenced ones too, as
// trimesh2's need_bsphere): Welzl's algorithm (1991) in its iterative move-to-front form
// over the points in a fixed pseudo-random order (deterministic); exact up to rounding.
double BoundingSphereRadius(const Mesh& mesh);

}  // namespace st
