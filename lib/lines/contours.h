#pragma once
// Contours and border lines from the mesh's edges (thesis §4.2.2, Fig. 4.12): an interior
// edge LR whose two triangles (apexes T and B) face opposite ways as seen from the center eye
// is a contour segment. Facing uses the face normal: front when n_f·(p − eye) < 0 for a
// corner p of the face (exact for planar faces; the sign test of the thesis). Boundary edges
// of open meshes (one triangle) are a separate class, border lines. Edges in three or more
// triangles (non-manifold; the repair removes them) are ignored. Contours are not clustered
// (§4.2.2: redundant segments along a zig-zag tessellation do not chain well).
//
// The edge list depends only on the mesh: build it once (MeshEdges) and reuse it for every
// view. Output order: edges by (min vertex, max vertex): deterministic.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace st {

struct MeshEdges {
  struct Interior {
    std::uint32_t v0, v1;  // v0 < v1
    std::uint32_t f0, f1;  // the two triangles, f0 < f1
  };
  struct Border {
    std::uint32_t v0, v1;  // v0 < v1
    std::uint32_t f;
  };
  std::vector<Interior> interior;
  std::vector<Border> border;
  std::size_t nonmanifold = 0;  // edges with three or more triangles, ignored
};

MeshEdges BuildMeshEdges(const Mesh& mesh);

struct EdgeSegment {
  std::uint32_t v0 = 0, v1 = 0;  // mesh vertices, v0 < v1; the segment is p[v0]–p[v1]
};

struct ContourLines {
  std::vector<EdgeSegment> contours;
  std::vector<EdgeSegment> borders;
};

// Contours seen from `eye` (world units) plus all border edges.
ContourLines FindContours(const Mesh& mesh, const MeshEdges& edges, const Eigen::Vector3d& eye);

}  // namespace st
