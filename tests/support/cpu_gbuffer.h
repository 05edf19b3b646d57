#pragma once
// A small CPU ray caster for analytic scenes (tests and benchmarks only): builds the same
// GBuffer + Segmentation the GL path produces (lib/gbuffer/gbuffer.h,
// lib/segment/segmentation.h), but with exact positions and normals and without GL, so the
// light stage can be tested on surfaces whose answers are known.
//
// Scenes are spheres, optionally with smooth concave dents (the profile of
// tests/support/shapes.h DentedSphere: within `width` radians of the dent direction d the
// radius is R − depth·(1 − (angle/width)²)²).
//
// Segmentation is analytic, not Hoshen–Kopelman: every sphere body is one segment, every
// dent is split into its concave bowl (angle < width/√3, the inflection of the profile,
// K > 0 like the body) and its saddle ring (K < 0). `k_smooth` holds that sign as ±1/R²
// (a sign proxy, not a measured curvature). Segments smaller than `min_segment_pixels` are
// dropped (label −1), labels are renumbered in order of first appearance in the row-major
// scan, row 0 = top, as lib/segment does. `triangle` holds the sphere index (≥ 0).

#include <Eigen/Core>
#include <vector>

#include "gbuffer/gbuffer.h"
#include "segment/segmentation.h"

namespace st::test {

struct CpuDent {
  Eigen::Vector3d dir;  // unit direction from the sphere center
  double width;         // radians
  double depth;         // world units, < radius
};

struct CpuSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1.0;
  std::vector<CpuDent> dents;
};

struct CpuCamera {
  Eigen::Vector3d eye{0, 0, 3};
  Eigen::Vector3d target{0, 0, 0};
  Eigen::Vector3d up{0, 1, 0};
  double fov_y_deg = 40.0;
  int width = 256;
  int height = 256;
};

struct CpuScene {
  GBuffer gbuffer;
  Segmentation segmentation;
};

// Ray-casts `spheres` through the pixel centers of `camera`. Deterministic, parallel over rows.
CpuScene RayCastSpheres(const std::vector<CpuSphere>& spheres, const CpuCamera& camera,
                        int min_segment_pixels = 64);

// Convenience scenes used by the light tests and benchmark.
// One unit sphere at the origin.
CpuScene SphereScene(int size, const CpuCamera& camera = {});
// Unit sphere with one dent toward the upper right front (dir ∝ (0.35, 0.3, 1), width 0.45
// rad, depth 0.12): three segments, body, ring and bowl.
CpuScene DentedSphereScene(int size, const CpuCamera& camera = {});
// Three spheres of radii 0.5, 0.35, 0.3 side by side.
CpuScene ThreeSpheresScene(int size, const CpuCamera& camera = {});

}  // namespace st::test
