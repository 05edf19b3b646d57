#pragma once
// Seam welding for the analysis (issue 21; docs/input.md "Seams"). Exporters split a vertex
// wherever any attribute changes (UV seams, hard-edge normals, colour borders), so the
// triangles on either side of a seam share positions but not vertex records: the surface
// falls apart into components with open boundaries, curvature and segments break at the
// seams and border lines are drawn along them. Welding joins vertex records that coincide in
// position, for the analysis only:
//
// - vertex records are never removed or renumbered (load_mesh.h: vertices 0..n-1 stay the
//   file's records). Every triangle corner is redirected to its group's representative, the
//   lowest vertex index of the group; the other copies become unreferenced;
// - results are computed on the representatives and scattered to every copy through
//   `representative` (equal across the seam by construction);
// - `tolerance` 0 (default): exact equality of the three coordinates (the case for files
//   written by exporters: copies carry bit-identical positions). `tolerance` > 0 joins
//   vertices within tolerance × the bounding-box diagonal of the referenced vertices
//   (chains join transitively: a group may span more than the tolerance);
// - normals (when the mesh has them): the representative gets the normalized sum of its
//   copies' normals, so a hard edge (copies with different normals) is analysed as a smooth
//   crease; a group whose normals cancel drops the file normals (computed instead), with a
//   note. The asset's own NORMAL attribute is never changed (docs/input.md "Hard edges").
// Deterministic: the groups depend on the positions only, not on thread count or order of
// evaluation.

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace st {

struct WeldOptions {
  bool enabled = true;
  double tolerance = 0.0;  // relative to the bounding-box diagonal; 0 = exact match
};

struct WeldResult {
  // For every vertex: the vertex that represents its group (itself when not welded).
  std::vector<std::uint32_t> representative;
  std::size_t groups_welded = 0;   // groups of two or more records
  std::size_t copies_joined = 0;   // records that now point to another one
  std::vector<std::string> notes;  // e.g. why file normals were dropped
};

// Welds `mesh` in place (triangles redirected, normals merged as above).
// `positions_distinct`: the caller knows that no two positions are equal (ReadInfo of
// read_mesh.h: the STL reader makes its vertices by the exact weld); an exact weld is then
// the identity, given without looking (`inspect` and LoadMesh of a binary STL: the hashes and
// tables of every vertex, ~10 M instructions a thread at 184k vertices).
WeldResult WeldVertices(Mesh& mesh, const WeldOptions& options, bool positions_distinct = false);

// The identity map of a mesh of n vertices (nothing welded).
WeldResult IdentityWeld(std::size_t n);

}  // namespace st
