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
//
// Normals: Mesh::normals when present (normalised); otherwise Max's weights (JGT 1999), and
// at boundary vertices the normal of a local quadratic height-field fit (docs/curvature.md).
// Areas (the weights of the per-vertex averages): trimesh2's corner areas by default
// (Rusinkiewicz 2004 §3 weights by the corner's Voronoi area; the obtuse-triangle rule of
// trimesh2's TriMesh_pointareas.cc, docs/curvature.md), or Meyer et al. 2003 mixed areas.
// Never NaN/inf: unreferenced vertices are
// all zeros; needle faces whose fit is ill-conditioned cast no vote; see `report`.
// Cost: ~0.5 µs per face single-threaded, ~270 B per face of scratch (docs/benchmarks.md).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace st {

// How a triangle's area is split among its three corners (docs/curvature.md, "Areas"). Both
// give the Voronoi split in a non-obtuse triangle and sum to the triangle's area; they differ
// in obtuse triangles.
enum class CornerAreas {
  // trimesh2 (Rusinkiewicz's own code, the oracle): each acute corner keeps the right
  // triangle cut off by the perpendicular bisector of its edge to the obtuse corner,
  // |e|² tan(angle) / 8; the obtuse corner gets the rest. Default.
  kTrimesh2,
  // Meyer, Desbrun, Schröder, Barr 2003 §3.3 "mixed area": half the area at the obtuse
  // corner, a quarter at the others (`--areas meyer`).
  kMeyer,
};

struct CurvatureOptions {
  int smooth_iterations = 1;  // passes of Voronoi-area-weighted one-ring averaging of K
  CornerAreas areas = CornerAreas::kTrimesh2;
};

// "trimesh2" / "meyer" (CLI and messages); ParseCornerAreas returns false on other text.
const char* CornerAreasName(CornerAreas a);
bool ParseCornerAreas(const std::string& text, CornerAreas& out);

struct CurvatureField {
  std::vector<Eigen::Vector3d> normal;  // unit vertex normal used for everything below
  std::vector<double> k1, k2;           // principal curvatures, |k1| >= |k2|
  std::vector<Eigen::Vector3d> d1, d2;  // principal directions, d2 = normal × d1
  std::vector<Eigen::Vector4d> dcurv;   // (C111, C112, C122, C222)
  std::vector<double> area;             // sum of the vertex's corner areas (options.areas)
  std::vector<double> K;                // k1 * k2
  std::vector<double> K_smooth;         // smoothed K
  // What the stage had to work around (docs/curvature.md, "Degenerate input"). Additive
  // to the lead's API: for -v and tests; the values above never hold NaN or inf.
  struct Report {
    std::size_t unreferenced_vertices = 0;  // in no triangle: every output zero
    std::size_t boundary_vertices = 0;      // on an edge with one triangle: one-sided estimate
    std::size_t faces_skipped = 0;          // ill-conditioned fit (needle): no curvature vote
    std::size_t vertices_without_fit = 0;   // referenced, but every face skipped: k = 0
    std::size_t values_sanitized = 0;       // non-finite results replaced by 0 (should be 0)
    bool normals_from_mesh = false;         // Mesh::normals used instead of computed ones
  } report;
};

CurvatureField ComputeCurvature(const Mesh& mesh, const CurvatureOptions& options = {});

}  // namespace st
