#pragma once
// Loop subdivision (C. Loop, "Smooth Subdivision Surfaces Based on Triangles", MS thesis,
// Univ. of Utah, 1987), `--subdivide N`: the thesis subdivides its models before
// processing for sufficient resolution (§4.5.1). Our own implementation rather than
// OpenMesh's LoopT, to keep the vertex numbering contract below and to leave isolated
// vertices alone (docs/curvature.md, "Subdivision").
//
// Numbering (what the curvature CSV rows and later stages rely on):
// - vertices 0..V-1 of the result are the input's vertices, same order (moved by the
//   "even" rule); the new edge vertices follow, in order of first appearance when scanning
//   triangles in order and each triangle's edges (0,1), (1,2), (2,0);
// - input triangle t becomes triangles 4t..4t+3 (three corner triangles, then the middle
//   one), same orientation; triangle_source is inherited;
// - normals are dropped (positions moved): callers recompute them.
//
// Rules: interior vertex of valence n: (1 - nβ) v + β Σ neighbours with Loop's
// β = (5/8 - (3/8 + cos(2π/n)/4)²) / n; interior edge: 3/8 (a + b) + 1/8 (c + d).
// Boundary (edges in one triangle) as a cubic B-spline curve, so open meshes keep their
// rim (Hoppe et al. 1994 crease rules): boundary edge -> midpoint; vertex with exactly two
// boundary edges -> 3/4 v + 1/8 (b0 + b1); a vertex with more boundary edges or on an edge
// in three or more triangles (non-manifold, should have been repaired) stays where it is,
// and such edges take the midpoint. Unreferenced vertices stay where they are.

#include "mesh/mesh.h"

namespace st {

// `steps` >= 0 rounds of Loop subdivision; steps == 0 returns the mesh unchanged.
Mesh SubdivideLoop(const Mesh& mesh, int steps);

}  // namespace st
