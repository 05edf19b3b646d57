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
// - `Dt1q1` = d q1 / ds along t1, divided by |n·w| (rtsc's "projected" distance), units
//   1/length³. Unlike rtsc (finite differences over the one-ring) it is the exact first-order
//   derivative from the curvature derivative tensor dcurv (Rusinkiewicz 2004): dS from C_ijk,
//   dn = S·t, parallel-transported frame, and the change of the view vector with position.
//   See docs/lines.md for the derivation.
//
// Units: world units of the mesh. Results are bit-identical for any thread count.

#include <Eigen/Core>
#include <vector>

#include "curvature/curvature.h"
#include "mesh/mesh.h"

namespace st {

struct ViewDependentCurvature {
  std::vector<double> ndotv;        // n·w (> 0 front-facing)
  std::vector<double> q1;           // (max view-dependent curvature)², >= 0
  std::vector<Eigen::Vector3d> t1;  // unit world-space tangent, direction of q1
  std::vector<double> Dt1q1;        // derivative of q1 along t1 (see above)
};

// Preconditions: `curv` computed on `mesh` (same vertex count). Vertices at the eye get zeros.
ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const Eigen::Vector3d& eye);

// rtsc's feature size: min(0.01 / p10, 0.05 · r), p10 = the 10th percentile of |k1|, |k2|
// over min(V, 500) vertices drawn with rtsc's LCG (randq = 1664525·randq + 1013904223 from 0,
// index = randq mod V); r = the bounding-sphere radius (here: the largest distance of a
// referenced vertex from the bounding-box center, an upper bound of the minimal sphere that
// rtsc's Miniball finds; docs/lines.md). Length units. Returns 0.05·r when p10 == 0.
double DefaultFeatureSize(const Mesh& mesh, const CurvatureField& curv);

// Largest distance of a referenced vertex from the bounding-box center (see above).
double BoundingSphereRadius(const Mesh& mesh);

}  // namespace st
