#pragma once
// The one way every command gets a mesh to process: read (read_mesh.h), validate, weld the
// seams (weld_vertices.h), then check and repair (repair_mesh.h). Vertices
// 0..input_vertices-1 are the file's vertex records in file order (welded copies stay, but
// no triangle uses them: weld.representative says which vertex carries their results);
// vertices appended by the repair follow (source_vertex maps them).

#include <filesystem>

#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "mesh/repair_mesh.h"
#include "mesh/weld_vertices.h"

namespace st {

struct LoadOptions {
  ReadOptions read;
  WeldOptions weld;
  RepairOptions repair;
};

struct LoadedMesh {
  Mesh mesh;                 // repaired, ready for processing
  std::size_t input_vertices = 0;
  MeshStats input_stats;     // of the file as read, before welding and repair
  WeldResult weld;           // representative of every input vertex
  MeshStats welded_stats;    // after welding, before repair
  ReadInfo read_info;
  RepairReport repair;
};

Result<LoadedMesh> LoadMesh(const std::filesystem::path& path, const LoadOptions& options = {});

// The steps after reading, for readers outside this stage (glTF scenes, lib/gltf): takes a
// mesh as read and welds, measures and repairs it.
Result<LoadedMesh> PrepareLoadedMesh(Mesh mesh, ReadInfo read_info, const std::string& name,
                                     const LoadOptions& options);

}  // namespace st
