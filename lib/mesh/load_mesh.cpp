#include "mesh/load_mesh.h"

#include "core/large_blocks_on_huge_pages.h"

namespace st {

Result<LoadedMesh> PrepareLoadedMesh(Mesh mesh, ReadInfo read_info, const std::string& name,
                                     const LoadOptions& options) {
  const LargeBlocksOnHugePages huge_pages;  // core/large_blocks_on_huge_pages.h
  LoadedMesh out;
  out.mesh = std::move(mesh);
  out.read_info = std::move(read_info);
  out.input_vertices = out.mesh.positions.size();
  out.input_stats = ComputeMeshStats(out.mesh);
  // An exact weld of a mesh whose reader made its vertices by that weld (STL) joins none: the
  // identity without looking (read_mesh.h ReadInfo::positions_distinct).
  out.weld = WeldVertices(out.mesh, options.weld, out.read_info.positions_distinct);
  for (const std::string& n : out.weld.notes) out.read_info.notes.push_back(n);
  out.welded_stats = out.weld.copies_joined ? ComputeMeshStats(out.mesh) : out.input_stats;
  // The stats of the mesh as repaired: a clean closed mesh skips to the outward check.
  Status s = RepairMesh(out.mesh, name, options.repair, &out.repair, &out.welded_stats);
  if (!s.ok()) return s;
  return out;
}

Result<LoadedMesh> LoadMesh(const std::filesystem::path& path, const LoadOptions& options) {
  ReadInfo info;
  Result<Mesh> mesh = ReadMesh(path, options.read, &info);
  if (!mesh.ok()) return mesh.status();
  return PrepareLoadedMesh(std::move(*mesh), std::move(info), path.string(), options);
}

}  // namespace st
