#pragma once
// Apparent ridges (Judd, Durand, Adelson 2007, §4 "Finding apparent ridges"; thesis §4.2):
// lines where the view-dependent curvature q1 has a maximum along its direction t1 and
// passes a threshold. One pass over the triangles with the rules of rtsc 1.6
// (draw_face_app_ridges / draw_segment_app_ridge, the code the thesis' lines follow; the
// oracle data in ../shared/oracle/ holds its output), so that thresholds, strengths and the
// lines themselves are comparable with it:
//
// - gradient vector g_i = Dt1q1_i · t1_i at each corner (view_dependent_curvature.h), which
//   points the way q1 increases;
// - an edge (a, b) has a zero crossing when g_a·g_b <= 0; fewer than two: no line;
// - the crossing sits at p = (1−λ) p_a + λ p_b with λ = |Dt1q1_a| / (|Dt1q1_a| + |Dt1q1_b|),
//   and q1, the threshold likewise interpolated; computed with a < b (vertex index) so that
//   the two triangles of an edge produce bit-identical points (both Dt1q1 zero: λ = ½, and
//   the maximum test below drops the segment, where rtsc gets a NaN point);
// - two crossings make one segment, three make three segments to the triangle's centroid
//   (q1 there: the mean of the corners'), each judged on its own;
// - threshold: T = threshold / feature_size² (q1 is a squared curvature, so T is 1/length²);
//   strength at an end s = 1 − T/q1 where q1 > T, else 0 (rtsc's faded lines: its
//   (q1 − T) / (q1 − T + T)); a segment is kept when at least one end has s > 0;
// - maximum test (rtsc's "Trim AR", on by default; this is its APPARENT-ridge test, not the
//   principal-ridge test of its draw_face_ridges): with perp = n_face × (p0 − p1), the corner
//   between the segment's two edges must have g·perp < 0 and the other two corners g·perp > 0:
//   q1 increases towards the segment from both sides;
// - no back-face culling and no visibility test by default (rtsc: apparent ridges near
//   contours need faces that are just barely back-facing); 1/|n·w| uses |n·w|.
//
// Output order: by triangle index, then in the order above: deterministic and identical for
// any thread count.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "curvature/curvature.h"
#include "lines/view_dependent_curvature.h"
#include "mesh/mesh.h"

namespace st {

struct RidgeOptions {
  double threshold = 0.1;     // rtsc's ar_thresh, unitless (divided by feature_size²)
  double feature_size = 0.0;  // length; <= 0: DefaultFeatureSize(mesh, curv)
  // Per-vertex `threshold` values replacing the uniform one (the depth-adaptive threshold,
  // depth/adaptive_threshold.h); empty: uniform. Size must be the vertex count.
  std::vector<double> vertex_threshold;
  bool cull_backfacing = false;  // skip triangles with n·w <= 0 at all three corners (not rtsc)
  bool test_maximum = true;      // keep only maxima: rtsc's "Trim AR" test (see above)
  // How Dt1q1 is computed (view_dependent_curvature.h), for the convenience overload.
  Dt1q1Method derivative = Dt1q1Method::kFiniteDifference;
};

struct RidgeSegment {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  double s0 = 0, s1 = 0;  // faded strength in [0, 1)
  std::uint32_t triangle = 0;
};

struct ApparentRidges {
  std::vector<RidgeSegment> segments;
  double feature_size = 0;  // the one used
  double T = 0;             // threshold / feature_size² for the uniform threshold
};

// Preconditions: `vdc` from ComputeViewDependentCurvature on this mesh and curvature.
ApparentRidges FindApparentRidges(const Mesh& mesh, const CurvatureField& curv,
                                  const ViewDependentCurvature& vdc,
                                  const RidgeOptions& options = {});

// Convenience: curvature-dependent part reused, view-dependent part computed here.
ApparentRidges FindApparentRidges(const Mesh& mesh, const CurvatureField& curv,
                                  const Eigen::Vector3d& eye, const RidgeOptions& options = {});

}  // namespace st
