// `stereotoon inspect FILE [--json]`: statistics of a mesh as read (interfaces.md).
#include <nlohmann/json.hpp>

#include "cli.h"
#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"

namespace st::cli {
namespace {

struct InspectSettings {
  std::string input;
  bool json = false;
};

int RunInspect(const InspectSettings& s, const Io& io) {
  Result<Mesh> mesh = ReadMesh(s.input);
  if (!mesh.ok()) return io.Fail(mesh.status());
  MeshStats st = ComputeMeshStats(*mesh);
  io.out << "vertices: " << st.vertices << "\ntriangles: " << st.triangles << "\n";
  return 0;
}

Registrar reg("inspect", "statistics of a mesh (OBJ/PLY/OFF/STL) or of a baked .glb/.drc", 10,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<InspectSettings>();
                sub.add_option("FILE", s->input, "mesh or baked file")->required();
                sub.add_flag("--json", s->json, "machine-readable output on stdout");
                AddCommonOptions(sub, common, false);
                return [s](const Io& io) { return RunInspect(*s, io); };
              });

}  // namespace
}  // namespace st::cli
