#include "mesh/repair_mesh.h"
namespace st {
Status RepairMesh(Mesh& mesh, const std::string&, const RepairOptions&, RepairReport* report) {
  if (report) {
    report->source_vertex.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) report->source_vertex[i] = static_cast<std::uint32_t>(i);
  }
  return Status::Ok();
}
}  // namespace st
