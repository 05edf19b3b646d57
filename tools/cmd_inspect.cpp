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
#include "gltf/inspect_gltf.h"
#include "gltf/read_enriched_gltf.h"
#include "gltf/read_gltf.h"
#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "mesh/weld_vertices.h"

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

// Key: value lines of a JSON object (nested values on one line), then its notes.
void PrintText(const nlohmann::ordered_json& j, const std::string& input, const Io& io) {
  io.out << input << "\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "notes") continue;
    io.out << "  " << std::left << std::setw(24) << (it.key() + ":") << it.value().dump() << "\n";
  }
  if (j.contains("notes"))
    for (const auto& n : j["notes"]) io.out << "  note: " << n.get<std::string>() << "\n";
}

// A glTF document (not one of our baked files): its contents and the welded scene mesh.
int InspectGltfFile(const InspectSettings& s, const Io& io) {
  Result<LoadedInput> in = LoadInput(s.input);
  if (!in.ok()) return io.Fail(in.status());
  nlohmann::ordered_json j = InspectGltf(*in);
  // Our enriched output: also the bake summary of what it carries.
  Result<std::string> bytes = ReadFileBytes(s.input);
  if (bytes.ok() && LooksLikeEnrichedGltf(*bytes)) {
    Result<BakedAsset> asset = ReadEnrichedGltf(*bytes, s.input, std::filesystem::path(s.input).parent_path());
    if (!asset.ok()) return io.Fail(asset.status());
    BakedFileInfo info;
    info.file_bytes = bytes->size();
    j["stereotoon"] = InspectBaked(*asset, info);
  }
  if (s.json)
    io.out << j.dump(2) << "\n";
  else
    PrintText(j, s.input, io);
  return 0;
}

int RunInspect(const InspectSettings& s, const Io& io) {
  if (IsGltfPath(s.input)) {
    // Our own baked files (and what cannot be parsed at all) go to the bake reader; any other
    // glTF document is inspected as a document.
    Result<std::string> bytes = ReadFileBytes(s.input);
    if (!bytes.ok()) return io.Fail(bytes.status());
    const bool text = std::filesystem::path(s.input).extension() != ".glb" &&
                      std::filesystem::path(s.input).extension() != ".GLB";
    if (text || LooksLikeGltfDocument(*bytes)) return InspectGltfFile(s, io);
  }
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
  nlohmann::ordered_json j = StatsJson(st, info);
  // After welding coinciding positions (weld_vertices.h), as the analysis sees the surface.
  const WeldResult weld = WeldVertices(*mesh, WeldOptions{}, info.positions_distinct);
  const MeshStats ws = weld.copies_joined ? ComputeMeshStats(*mesh) : st;
  j["welded"] = {{"copies_joined", weld.copies_joined},
                 {"components", ws.components},
                 {"boundary_edges", ws.boundary_edges},
                 {"boundary_loops", ws.boundary_loops},
                 {"nonmanifold_edges", ws.nonmanifold_edges},
                 {"closed", ws.closed}};
  if (s.json)
    io.out << j.dump(2) << "\n";
  else
    PrintText(j, s.input, io);
  return 0;
}

Registrar reg_inspect("inspect", "statistics of a mesh (OBJ/PLY/OFF/STL), a glTF document or a baked .glb/.drc", 10,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<InspectSettings>();
                sub.add_option("FILE", s->input, "mesh or baked file")->required();
                sub.add_flag("--json", s->json, "machine-readable output on stdout");
                AddCommonOptions(sub, common, true);  // the statistics and the weld run in parallel
                return [s](const Io& io) { return RunInspect(*s, io); };
              });

}  // namespace
}  // namespace st::cli
