#include "mesh/load_mesh.h"

namespace st {

Result<LoadedMesh> LoadMesh(const std::filesystem::path& path, const LoadOptions& options) {
  LoadedMesh out;
  Result<Mesh> mesh = ReadMesh(path, options.read, &out.read_info);
  if (!mesh.ok()) return mesh.status();
  out.mesh = std::move(*mesh);
  out.input_vertices = out.mesh.positions.size();
  out.input_stats = ComputeMeshStats(out.mesh);
  Status s = RepairMesh(out.mesh, path.string(), options.repair, &out.repair);
  if (!s.ok()) return s;
  return out;
}

}  // namespace st
