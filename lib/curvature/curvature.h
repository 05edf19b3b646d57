#pragma once
// Curvature stage (thesis §3.4, §4.5.1; Rusinkiewicz, "Estimating Curvatures and Their
// Derivatives on Triangle Meshes", 3DPVT 2004). Pure numerics, no GL.
// Conventions (interfaces.md, as trimesh2): curvature > 0 where convex with outward normals
// (unit sphere: +1, +1); |k1| >= |k2|; d2 = n × d1; dcurv = (C111, C112, C122, C222) in the
// (d1, d2) frame. Units: 1/length for k, 1/length² for dcurv, length² for area.
//
// Preconditions: a repaired mesh (load_mesh.h): no degenerate or duplicate triangles,
// edge- and vertex-manifold, consistently oriented. Open meshes are fine.
// Results are bit-identical for any thread count.

#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.h"

namespace st {

struct CurvatureOptions {
  int smooth_iterations = 1;  // passes of Voronoi-area-weighted one-ring averaging of K
};

struct CurvatureField {
  std::vector<Eigen::Vector3d> normal;  // unit vertex normal used for everything below
  std::vector<double> k1, k2;           // principal curvatures, |k1| >= |k2|
  std::vector<Eigen::Vector3d> d1, d2;  // principal directions, d2 = normal × d1
  std::vector<Eigen::Vector4d> dcurv;   // (C111, C112, C122, C222)
  std::vector<double> area;             // Voronoi (mixed) area
  std::vector<double> K;                // k1 * k2
  std::vector<double> K_smooth;         // smoothed K
};

CurvatureField ComputeCurvature(const Mesh& mesh, const CurvatureOptions& options = {});

}  // namespace st
