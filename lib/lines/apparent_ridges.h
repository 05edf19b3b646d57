#pragma once
// Apparent ridges (Judd, Durand, Adelson 2007, §4 "Finding apparent ridges"; thesis §4.2):
// lines where the view-dependent curvature q1 has a maximum along its direction t1 and
// passes a threshold. One pass over the triangles, conventions of the rtsc program
// (draw_face_app_ridges), so that thresholds and strengths are comparable with it:
//
// - gradient vector g_i = Dt1q1_i · t1_i at each corner (view_dependent_curvature.h);
// - an edge (a, b) has a zero crossing when g_a·g_b <= 0, and it crosses a MAXIMUM when at
//   least one of the two gradients points along the edge towards the other corner
//   (g_a·(p_b − p_a) > 0 or g_b·(p_a − p_b) > 0), as rtsc's "correct flavor" test;
// - the crossing sits at p = (1−λ) p_a + λ p_b with λ = |Dt1q1_a| / (|Dt1q1_a| + |Dt1q1_b|),
//   and q1, the threshold likewise interpolated; computed with a < b (vertex index) so that
//   the two triangles of an edge produce bit-identical points;
// - two crossings make one segment, three make three segments to the triangle's centroid;
// - threshold: T = threshold / feature_size² (q1 is a squared curvature, so T is 1/length²);
//   strength at an end s = 1 − T/q1 where q1 > T, else 0 (rtsc's faded lines); a segment is
//   kept when at least one end has s > 0;
// - triangles whose three corners have n·w <= 0 are skipped (back-facing).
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
  bool cull_backfacing = true;  // skip triangles with n·w <= 0 at all three corners
  bool test_maximum = true;     // keep only crossings of a maximum (rtsc's do_test)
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
