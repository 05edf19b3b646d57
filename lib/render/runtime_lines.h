#pragma once
// The CPU side of `--lines runtime` (docs/rendering.md "Runtime apparent ridges"): what the
// GPU pass (shaders/ridges.vert, ridges.geom) needs besides the baked arrays, and the CPU
// reference the tests compare it with. Thesis §4.2; Judd, Durand, Adelson 2007 §4.
//
// The GPU pass draws the mesh as GL_TRIANGLES_ADJACENCY so that one geometry-shader
// invocation sees a triangle and its three neighbours: ridges need only the triangle, the
// contour test (lib/lines/contours.h) needs the neighbour's face normal.

#include <cstdint>
#include <vector>

#include "bake/baked_asset.h"
#include "curvature/curvature.h"
#include "mesh/mesh.h"

namespace st {

// Index buffer for GL_TRIANGLES_ADJACENCY: per triangle (a, b, c) the six indices
// a, n_ab, b, n_bc, c, n_ca, where n_xy is the apex of the other triangle on edge xy. An edge
// with no other triangle (boundary) or with more than one (non-manifold, which the contour
// stage ignores too) gets this triangle's own opposite corner, which the shader recognises
// as "no neighbour". Deterministic; O(T log T).
std::vector<std::uint32_t> TrianglesAdjacencyIndices(const std::vector<Tri>& triangles);

// The per-vertex fans for rtsc's finite-difference Dt1q1 on the GPU (shaders/ridges_dq1.vert):
// the corners of vertex v are pairs[2·offset[v] .. 2·offset[v+1]), each the two other
// vertices of its triangle (next, previous), in increasing triangle order
// (BuildVertexCorners, the order the CPU rule walks).
struct VertexFans {
  std::vector<std::uint32_t> offset;  // V + 1
  std::vector<std::uint32_t> pairs;   // 2 per corner
};
VertexFans BuildVertexFans(const std::vector<Tri>& triangles, std::size_t vertex_count);

// True when the asset has every curvature attribute the runtime ridges need (_CURVATURE,
// _PRINCIPAL_DIR, _CURVATURE_DERIV).
bool HasRuntimeCurvature(const BakedAsset& asset);

// The asset's mesh and curvature in the lib/mesh, lib/curvature types (double), for the CPU
// path (lib/lines) on exactly the data the GPU sees: normals, k1, k2, d1, d2 = n × d1, dcurv.
// area, K, K_smooth are left empty. Precondition: HasRuntimeCurvature(asset).
struct BakedGeometry {
  Mesh mesh;
  CurvatureField curvature;
};
BakedGeometry BakedMeshAndCurvature(const BakedAsset& asset);

// The ridge threshold T (1/length², compared with q1) for frames whose keyframe has no baked
// per-vertex threshold: rtsc's `threshold` (unitless; RidgeOptions' default 0.1) divided by
// the square of DefaultFeatureSize on the baked data, as the bake does for its uniform pass.
double UniformRidgeT(const BakedAsset& asset, double threshold = 0.1);

}  // namespace st
