#include "mesh/read_mesh.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <limits>

#include "core/atomic_file.h"
#include "core/large_blocks_on_huge_pages.h"
#include "mesh/mesh_topology.h"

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
  const LargeBlocksOnHugePages huge_pages;  // the mesh arrays (core/large_blocks_on_huge_pages.h)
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

Result<Mesh> ReadMesh(const std::filesystem::path& path, const ReadOptions& options, ReadInfo* info,
                      ObjTexCoords* obj_uv) {
  MeshFormat f = MeshFormatFromPath(path);
  if (f == MeshFormat::kUnknown) {
    return InvalidInput(path.string() +
                        ": unknown mesh format: use a file ending in .obj, .ply, .off or .stl");
  }
  // The file's bytes: not zero-filled first, read by the threads block by block
  // (core/atomic_file.h), a large block (core/large_blocks_on_huge_pages.h).
  Result<FileBytes> bytes = [&] {
    const LargeBlocksOnHugePages huge_pages;
    return ReadFileInParallel(path);
  }();
  if (!bytes.ok()) return bytes.status();
  return ReadMeshFromMemory(bytes->view(), f, path.string(), options, info, obj_uv);
}

Bounds detail::MergeInOrder(const std::vector<PointBounds>& blocks) {
  Bounds b;
  bool first = true;
  for (const PointBounds& k : blocks) {
    if (!k.any) continue;
    if (first) {
      b = k.box;
      first = false;
    } else {
      b.min = b.min.cwiseMin(k.box.min);
      b.max = b.max.cwiseMax(k.box.max);
    }
  }
  return b;
}

namespace {
// The used vertices of [b, e) in index order.
detail::PointBounds BoundsOfRange(const Mesh& mesh, const std::vector<char>& used, std::int64_t b,
                                  std::int64_t e) {
  detail::PointBounds out;
  for (std::int64_t i = b; i < e; ++i)
    if (used[i]) out.Add(mesh.positions[i]);
  return out;
}
}  // namespace

// Min and max over each block of vertices (blocks fixed by the thread count, one per thread),
// merged in block order: the vertices are met in index order as by one pass, so which of two
// equal values (0.0 and -0.0) is kept does not depend on the thread count. (A non-finite
// coordinate, which no reader lets through, would make the order matter: then one pass.)
Bounds detail::BoundsOfUsed(const Mesh& mesh, const std::vector<char>& used, bool parallel) {
  const auto n = static_cast<std::int64_t>(mesh.positions.size());
  const std::int64_t blocks = parallel ? std::max(1, omp_get_max_threads()) : 1;
  std::vector<PointBounds> part(static_cast<std::size_t>(blocks));
  bool finite = true;
#pragma omp parallel for schedule(static, 1) if (parallel) reduction(&& : finite)
  for (std::int64_t k = 0; k < blocks; ++k) {
    part[k] = BoundsOfRange(mesh, used, n * k / blocks, n * (k + 1) / blocks);
    finite = finite && part[k].finite;
  }
  if (!finite) return BoundsOfRange(mesh, used, 0, n).box;
  return MergeInOrder(part);
}

// The referenced vertices marked in parallel (relaxed atomic stores of the same 1: no data
// race), then BoundsOfUsed.
Bounds ComputeBounds(const Mesh& mesh) {
  const bool parallel = mesh.triangles.size() >= 20000;
  std::vector<char> used(mesh.positions.size(), mesh.triangles.empty() ? 1 : 0);
  const auto nt = static_cast<std::int64_t>(mesh.triangles.size());
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t t = 0; t < nt; ++t)
    for (auto v : mesh.triangles[t])
      std::atomic_ref<char>(used[v]).store(1, std::memory_order_relaxed);
  return detail::BoundsOfUsed(mesh, used, parallel);
}

}  // namespace st
