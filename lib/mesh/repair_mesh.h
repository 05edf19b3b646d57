#pragma once
// Checks and repair that do not move geometry (foundation issue; docs/input.md):
// drop degenerate triangles (repeated corner or zero area), drop duplicate triangles (same
// corner set), split non-manifold edges and vertices by duplicating vertices, orient each
// component consistently (and outward for closed components). Input vertex indices never
// change: new vertices are appended after the input's, with `source_vertex` mapping back.

#include <string>
#include <vector>

#include "core/status.h"
#include "mesh/mesh.h"
#include "mesh/mesh_stats.h"

namespace st {

struct RepairOptions {
  bool strict = false;  // refuse (Code::kInvalidInput) instead of repairing
};

struct RepairReport {
  std::vector<std::string> repairs;  // one human-readable line per kind of repair
  std::size_t degenerate_removed = 0;
  std::size_t duplicates_removed = 0;
  std::size_t vertices_split = 0;    // new vertices appended
  std::size_t triangles_flipped = 0;
  // For every vertex of the repaired mesh: the input vertex it copies (identity for the
  // input's own vertices).
  std::vector<std::uint32_t> source_vertex;
};

// Repairs `mesh` in place. `name` is used in messages. `stats`, when given, must be
// ComputeMeshStats(mesh) of the mesh as passed: a mesh it shows clean (closed, oriented, no
// degenerate, duplicate or non-manifold elements) then skips straight to the outward check
// of its components (same result, a fraction of the time; LoadMesh does this).
Status RepairMesh(Mesh& mesh, const std::string& name, const RepairOptions& options,
                  RepairReport* report, const MeshStats* stats = nullptr);

}  // namespace st
