// libFuzzer target: the Ply reader, then statistics and repair of whatever it accepts
// (issue 11; docs/robustness.md). Nothing may crash, leak, hang or trip UBSan.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "mesh/repair_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  st::ReadOptions budget;
  budget.max_vertices = 1u << 20;  // keep the fuzzer inside its memory limit
  budget.max_faces = 1u << 21;
  st::Result<st::Mesh> mesh = st::ReadMeshFromMemory(
      std::string_view(reinterpret_cast<const char*>(data), size), st::MeshFormat::kPly,
      "fuzz.ply", budget);
  if (!mesh.ok()) return 0;
  (void)st::ComputeMeshStats(*mesh);
  st::RepairReport report;
  (void)st::RepairMesh(*mesh, "fuzz.ply", {}, &report);
  return 0;
}
