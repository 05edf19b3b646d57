#pragma once
// Mesh readers: OBJ, PLY (ascii, binary little/big endian; float or double), OFF, STL
// (ascii and binary). All our own code: every problem is reported with the file, the line
// (text) or element index (binary), what is wrong and what to do, and nothing is skipped
// silently (OpenMesh's reader drops `v nan` lines and shifts every later index).
//
// Rules common to all formats (docs/input.md):
// - vertex order of the file = vertex order of the mesh; no welding (STL, which has no
//   vertex records, is welded on exactly equal coordinates, first appearance first);
// - polygons with n > 3 corners are fan-triangulated from their first corner;
// - errors (Code::kInvalidInput): non-finite coordinate, index out of range (or 0 in OBJ),
//   face with fewer than 3 corners, no triangles at all, truncated binary data, a header
//   that is wrong or lies about counts, counts above the ReadOptions budget.

#include <filesystem>
#include <string>
#include <string_view>

#include "core/status.h"
#include "mesh/mesh.h"

namespace st {

enum class MeshFormat { kUnknown, kObj, kPly, kOff, kStl };

// From the extension (case-insensitive); kUnknown otherwise.
MeshFormat MeshFormatFromPath(const std::filesystem::path& path);
const char* MeshFormatName(MeshFormat f);

// The input budget: declared counts above these are refused before anything is allocated
// (issue 11; docs/robustness.md "Limits"). Every reader of untrusted files uses it: the four
// mesh readers here and the baked-file reader (bake/read_baked.h, which also bounds what the
// Draco decoder may allocate). The defaults keep a lying header of a few bytes from asking
// for gigabytes; the CLI sets the process-wide values once from `--max-triangles`.
struct ReadBudget {
  std::uint64_t max_vertices = 100'000'000;
  std::uint64_t max_faces = 200'000'000;  // triangles (after fan triangulation)
};
// Process-wide default budget, read by every default-constructed ReadOptions. Set it once at
// startup, before any reading (like SetThreadCount); not meant to change while reading.
void SetDefaultReadBudget(const ReadBudget& budget);
const ReadBudget& DefaultReadBudget();
// The budget for `--max-triangles N`: N triangles and 3N vertices (no triangle mesh needs
// more vertices than corners; unreferenced vertices beyond that are not worth reading).
ReadBudget BudgetForTriangles(std::uint64_t max_triangles);

struct ReadOptions {
  // Declared counts above these are refused before anything is allocated.
  std::uint64_t max_vertices = DefaultReadBudget().max_vertices;
  std::uint64_t max_faces = DefaultReadBudget().max_faces;
};

// What the reader did beyond copying, for the report and -v.
struct ReadInfo {
  MeshFormat format = MeshFormat::kUnknown;
  std::size_t polygons_triangulated = 0;  // faces with > 3 corners
  bool normals_from_file = false;
  // No two vertices at exactly the same position (== on each coordinate): the STL reader,
  // which makes its vertices by that weld, says so, and LoadMesh's exact weld then joins none
  // without looking (issue 20: the weld's hashes and tables for 184k vertices).
  bool positions_distinct = false;
  std::vector<std::string> notes;  // e.g. why file normals were not used
};

// What an OBJ says about texture coordinates and its material, for the glTF an OBJ becomes
// (gltf/gltf_from_obj.h), gathered by the same parse as the geometry so that the file is read
// once. Indices are 0-based; only the OBJ reader fills it (when given one), and only on
// success.
struct ObjTexCoords {
  std::vector<float> vt;  // u, v per `vt` record (a missing v is 0)
  std::vector<long long>
      vertex_vt;                    // per vertex record: the first vt a corner pairs it with, or -1
  bool consistent = true;           // no vertex paired with two vt of different (u, v)
  bool all_corners_have_vt = true;  // every face corner names a vt
  std::vector<std::string> mtllibs;  // every name after every `mtllib`, in file order
  std::string usemtl;                // the first `usemtl`'s name ("" when none)
};

// `name` is used in messages only (usually the path). `obj_uv`: for an OBJ, also its texture
// coordinates and material names (the file is read once).
Result<Mesh> ReadMesh(const std::filesystem::path& path, const ReadOptions& options = {},
                      ReadInfo* info = nullptr, ObjTexCoords* obj_uv = nullptr);
Result<Mesh> ReadMeshFromMemory(std::string_view bytes, MeshFormat format, const std::string& name,
                                const ReadOptions& options = {}, ReadInfo* info = nullptr,
                                ObjTexCoords* obj_uv = nullptr);

// Per-format entry points (same contract as ReadMeshFromMemory).
Result<Mesh> ReadObj(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info, ObjTexCoords* uv = nullptr);
Result<Mesh> ReadPly(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info);
Result<Mesh> ReadOff(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info);
Result<Mesh> ReadStl(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info);

}  // namespace st
