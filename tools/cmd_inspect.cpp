// `stereotoon inspect FILE [--json]`: statistics of a mesh as read, before any repair
// (interfaces.md "inspect --json of a mesh"), or of a baked .glb/.drc (lib/bake, told by
// the first bytes; docs/format.md "inspect").
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bake/inspect_baked.h"
#include "bake/read_baked.h"
#include "cli.h"
#include "core/atomic_file.h"
#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"

namespace st::cli {
namespace {

struct InspectSettings {
  std::string input;
  bool json = false;
};

nlohmann::ordered_json StatsJson(const MeshStats& s, const ReadInfo& info) {
  nlohmann::ordered_json j;
  j["format"] = MeshFormatName(info.format);
  j["vertices"] = s.vertices;
  j["vertices_used"] = s.vertices_used;
  j["unreferenced_vertices"] = s.unreferenced_vertices;
  j["triangles"] = s.triangles;
  j["components"] = s.components;
  j["boundary_edges"] = s.boundary_edges;
  j["boundary_loops"] = s.boundary_loops;
  j["nonmanifold_edges"] = s.nonmanifold_edges;
  j["nonmanifold_vertices"] = s.nonmanifold_vertices;
  j["degenerate_triangles"] = s.degenerate_triangles;
  j["duplicate_triangles"] = s.duplicate_triangles;
  j["closed"] = s.closed;
  j["oriented"] = s.oriented;
  j["genus"] = s.genus ? nlohmann::ordered_json(*s.genus) : nlohmann::ordered_json(nullptr);
  j["bbox"] = {{s.bbox.min.x(), s.bbox.min.y(), s.bbox.min.z()},
               {s.bbox.max.x(), s.bbox.max.y(), s.bbox.max.z()}};
  j["polygons_triangulated"] = info.polygons_triangulated;
  j["normals_from_file"] = info.normals_from_file;
  j["notes"] = info.notes;
  return j;
}

// A baked .glb/.drc (told by its first bytes): the bake stage's reader and summary.
int InspectBakedFile(const InspectSettings& s, const std::string& bytes, const Io& io) {
  BakedFileInfo info;
  Result<BakedAsset> asset = ReadBaked(bytes, s.input, &info);
  if (!asset.ok()) return io.Fail(asset.status());
  const nlohmann::ordered_json j = InspectBaked(*asset, info);
  if (s.json)
    io.out << j.dump(2) << "\n";
  else
    io.out << InspectBakedText(j, s.input);
  return 0;
}

int RunInspect(const InspectSettings& s, const Io& io) {
  if (MeshFormatFromPath(s.input) == MeshFormat::kUnknown) {
    Result<std::string> bytes = ReadFileBytes(s.input);
    if (bytes.ok() && LooksLikeBakedFile(*bytes)) return InspectBakedFile(s, *bytes, io);
    const std::string ext = std::filesystem::path(s.input).extension().string();
    if (bytes.ok() && (ext == ".glb" || ext == ".drc"))
      return io.Fail(InvalidInput(s.input + ": not a baked file (no glTF/DRACO magic)"));
  }
  ReadInfo info;
  Result<Mesh> mesh = ReadMesh(s.input, {}, &info);
  if (!mesh.ok()) return io.Fail(mesh.status());
  const MeshStats st = ComputeMeshStats(*mesh);
  const nlohmann::ordered_json j = StatsJson(st, info);
  if (s.json) {
    io.out << j.dump(2) << "\n";
    return 0;
  }
  io.out << s.input << "\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "notes") continue;
    io.out << "  " << std::left << std::setw(24) << (it.key() + ":") << it.value().dump() << "\n";
  }
  for (const auto& n : info.notes) io.out << "  note: " << n << "\n";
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
