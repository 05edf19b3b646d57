#pragma once
// The one way every command gets a mesh to process: read (read_mesh.h), validate, then
// check and repair (repair_mesh.h). Vertices 0..input_vertices-1 are the file's vertex
// records in file order; vertices appended by the repair follow (source_vertex maps them).

#include <filesystem>

#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "mesh/repair_mesh.h"

namespace st {

struct LoadOptions {
  ReadOptions read;
  RepairOptions repair;
};

struct LoadedMesh {
  Mesh mesh;                 // repaired, ready for processing
  std::size_t input_vertices = 0;
  MeshStats input_stats;     // of the file as read, before repair
  ReadInfo read_info;
  RepairReport repair;
};

Result<LoadedMesh> LoadMesh(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace st
