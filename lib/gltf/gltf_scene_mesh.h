#pragma once
// The glTF stage's manual, part 3: the analysed object of a glTF scene (issue 21).
// Every analysed primitive (gltf_asset.h) of every mesh instance of the default scene, in
// world space, concatenated in instance order then primitive order, becomes one Mesh (the
// mesh stage's record, mesh.h): positions transformed by the node's world matrix, normals by
// its inverse transpose (renormalized), triangles flipped where the matrix mirrors. The
// ranges say which mesh vertices belong to which (instance, primitive), so results computed
// on the Mesh go back to each primitive in its own vertex order (ScatterToPrimitive).
// Mesh normals come from the file only when every analysed primitive has NORMAL.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/load_mesh.h"
#include "mesh/read_mesh.h"
#include "toon/surface_albedo.h"

namespace st {

struct ScenePrimitiveRange {
  int instance = -1;  // in GltfAsset::instances
  int mesh = -1, primitive = -1;
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::uint32_t first_triangle = 0, triangle_count = 0;
};

struct SceneMesh {
  Mesh mesh;
  std::vector<ScenePrimitiveRange> ranges;
};

// Code::kInvalidInput when the scene has no analysed triangles or its instanced totals are
// above the budget.
Result<SceneMesh> BuildSceneMesh(const GltfAsset& asset, const ReadOptions& limits = {});

// Any input the pipeline takes: a mesh file (load_mesh.h) or a glTF document, whose scene
// mesh is welded, measured and repaired the same way (PrepareLoadedMesh). `gltf` is null for
// mesh files.
// `albedo`: the model colour per triangle of loaded.mesh (gltf_albedo.h), null when the input
// has none (mesh files, untextured white glTF).
struct LoadedInput {
  LoadedMesh loaded;
  std::shared_ptr<const GltfAsset> gltf;
  std::vector<ScenePrimitiveRange> ranges;
  std::shared_ptr<const SurfaceAlbedo> albedo;
};
Result<LoadedInput> LoadInput(const std::filesystem::path& path, const LoadOptions& options = {});

// The range whose values a primitive carries in the output: its first instance in the
// scene (docs/gltf.md "Instances"), or null when no instance of the scene uses it.
const ScenePrimitiveRange* PrimaryRange(const std::vector<ScenePrimitiveRange>& ranges, int mesh,
                                        int primitive);

}  // namespace st
