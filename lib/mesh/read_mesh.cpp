#include "mesh/read_mesh.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "core/atomic_file.h"

namespace st {

namespace {
ReadBudget& BudgetStorage() {
  static ReadBudget b;
  return b;
}
}  // namespace

void SetDefaultReadBudget(const ReadBudget& budget) {
  BudgetStorage() = budget;
}
const ReadBudget& DefaultReadBudget() {
  return BudgetStorage();
}

ReadBudget BudgetForTriangles(std::uint64_t max_triangles) {
  ReadBudget b;
  b.max_faces = max_triangles;
  // Saturating 3N: N may be anything the user typed.
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  b.max_vertices = max_triangles > kMax / 3 ? kMax : 3 * max_triangles;
  return b;
}

MeshFormat MeshFormatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  return MeshFormat::kUnknown;
}

const char* MeshFormatName(MeshFormat f) {
  switch (f) {
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kStl:
      return "stl";
    default:
      return "unknown";
  }
}

Result<Mesh> ReadMeshFromMemory(std::string_view bytes, MeshFormat format, const std::string& name,
                                const ReadOptions& options, ReadInfo* info, ObjTexCoords* obj_uv) {
  ReadInfo local;
  ReadInfo* inf = info ? info : &local;
  *inf = ReadInfo{};
  inf->format = format;
  if (bytes.empty()) return InvalidInput(name + ": file is empty: expected a mesh");
  switch (format) {
    case MeshFormat::kObj:
      return ReadObj(bytes, name, options, inf, obj_uv);
    case MeshFormat::kPly:
      return ReadPly(bytes, name, options, inf);
    case MeshFormat::kOff:
      return ReadOff(bytes, name, options, inf);
    case MeshFormat::kStl:
      return ReadStl(bytes, name, options, inf);
    default:
      return InvalidInput(name +
                          ": unknown mesh format: use a file ending in .obj, .ply, .off or .stl");
  }
}

Result<Mesh> ReadMesh(const std::filesystem::path& path, const ReadOptions& options,
                      ReadInfo* info, ObjTexCoords* obj_uv) {
  MeshFormat f = MeshFormatFromPath(path);
  if (f == MeshFormat::kUnknown) {
    return InvalidInput(path.string() +
                        ": unknown mesh format: use a file ending in .obj, .ply, .off or .stl");
  }
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ReadMeshFromMemory(*bytes, f, path.string(), options, info, obj_uv);
}

Bounds ComputeBounds(const Mesh& mesh) {
  Bounds b;
  std::vector<char> used(mesh.positions.size(), mesh.triangles.empty() ? 1 : 0);
  for (const Tri& t : mesh.triangles)
    for (auto v : t) used[v] = 1;
  bool first = true;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!used[i]) continue;
    if (first) {
      b.min = b.max = mesh.positions[i];
      first = false;
    } else {
      b.min = b.min.cwiseMin(mesh.positions[i]);
      b.max = b.max.cwiseMax(mesh.positions[i]);
    }
  }
  return b;
}

}  // namespace st
